#include "shaderlamps/image/metrics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

ImageF RandomImage(int w, int h, int c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  ImageF image(w, h, c);
  for (float& v : image.values()) v = u(rng);
  return image;
}

TEST(Psnr, MatchesClosedFormForConstantOffset) {
  ImageF a(16, 16, 3, 0.5f), b(16, 16, 3, 0.6f);
  // MSE = 0.01 -> PSNR = 20 dB.
  EXPECT_NEAR(Psnr(a, b), 20.0, 1e-4);
  EXPECT_TRUE(std::isinf(Psnr(a, a)));
}

TEST(Psnr, MaskSelectsPixels) {
  ImageF a(4, 1, 1, 0.f), b(4, 1, 1, 0.f);
  b.at(3, 0) = 1.f;  // error only outside the mask
  Image8 mask(4, 1, 1, 1);
  mask.at(3, 0) = 0;
  EXPECT_TRUE(std::isinf(Psnr(a, b, &mask)));
}

TEST(Ssim, IdenticalIsOneAndNoiseLowersIt) {
  const ImageF a = RandomImage(32, 24, 1, 1);
  EXPECT_NEAR(Ssim(a, a), 1.0, 1e-12);
  ImageF noisy = a;
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.f, 0.1f);
  for (float& v : noisy.values()) v += n(rng);
  const double s = Ssim(a, noisy);
  EXPECT_LT(s, 0.95);
  EXPECT_GT(s, 0.3);
}

TEST(Ssim, ConstantImagesFollowLuminanceTerm) {
  // For constant images var = cov = 0, so SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1).
  ImageF a(16, 16, 1, 0.4f), b(16, 16, 1, 0.5f);
  const double c1 = 1e-4;
  const double expected = (2 * 0.4 * 0.5 + c1) / (0.16 + 0.25 + c1);
  EXPECT_NEAR(Ssim(a, b), expected, 1e-6);
}

TEST(DeltaE2000Map, ZeroForEqualAndPositiveOtherwise) {
  ImageF a(3, 2, 3, 0.5f), b = a;
  EXPECT_EQ(DeltaE2000Map(a, b).values(), std::vector<float>(6, 0.f));
  b.at(1, 1, 0) = 0.6f;
  const ImageF map = DeltaE2000Map(a, b);
  EXPECT_GT(map.at(1, 1), 1.0f);
  EXPECT_EQ(map.at(0, 0), 0.f);
}

}  // namespace
}  // namespace shaderlamps
