#include "shaderlamps/image/texture_sampling.h"

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

// A 3 x 2 texture of distinct values, in rgb, as gray and as gray + alpha.
ImageF Texture(int channels) {
  ImageF image(3, 2, channels);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      const float gray = 0.1f + 0.15f * float(x + 3 * y);
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = (channels == 2 && c == 1) ? 0.5f - 0.2f * x : gray;
    }
  }
  return image;
}

// At texel centres the lookup is the texel; half way between two it is their mean; and the
// coordinates wrap (GL_REPEAT). v = 0 is the bottom row, so texel (x, y) is at
// u = (x + 0.5) / 3, v = 1 - (y + 0.5) / 2.
TEST(SampleTextureBilinear, TexelCentresMidpointsAndWrapping) {
  const ImageF rgb = Texture(3);
  const auto centre = SampleTextureBilinear(rgb, 1.5 / 3, 1 - 0.5 / 2);  // texel (1, 0)
  EXPECT_NEAR(centre[0], rgb.at(1, 0, 0), 1e-7);
  const auto between = SampleTextureBilinear(rgb, 2.0 / 3, 1 - 1.5 / 2);  // (1, 1) and (2, 1)
  EXPECT_NEAR(between[1], 0.5 * (rgb.at(1, 1, 1) + rgb.at(2, 1, 1)), 1e-7);
  const auto wrapped = SampleTextureBilinear(rgb, 1.5 / 3 + 2.0, 1 - 0.5 / 2 - 3.0);
  EXPECT_NEAR(wrapped[2], rgb.at(1, 0, 2), 1e-6);
  // u = 0 is half way between the last and the first column.
  const auto seam = SampleTextureBilinear(rgb, 0.0, 1 - 0.5 / 2);
  EXPECT_NEAR(seam[0], 0.5 * (rgb.at(2, 0, 0) + rgb.at(0, 0, 0)), 1e-7);
}

// A gray or gray + alpha texture gives its gray in all three channels (alpha is no albedo):
// the same as the rgb texture with gray in every channel.
TEST(SampleTextureBilinear, GrayAndGrayAlphaGiveTheirGrayInEveryChannel) {
  const ImageF rgb = Texture(3), gray = Texture(1), gray_alpha = Texture(2);
  for (double u : {0.0, 0.2, 0.61, 0.99}) {
    for (double v : {0.0, 0.3, 0.75}) {
      const auto expected = SampleTextureBilinear(rgb, u, v);
      const auto from_gray = SampleTextureBilinear(gray, u, v);
      const auto from_gray_alpha = SampleTextureBilinear(gray_alpha, u, v);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(from_gray[c], expected[c], 1e-7) << u << " " << v << " channel " << c;
        EXPECT_NEAR(from_gray_alpha[c], expected[c], 1e-7) << u << " " << v << " channel " << c;
      }
    }
  }
}

}  // namespace
}  // namespace shaderlamps
