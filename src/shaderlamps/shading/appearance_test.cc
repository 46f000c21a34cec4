#include "shaderlamps/shading/appearance.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"

namespace shaderlamps {
namespace {

std::filesystem::path OutDir() {
  const auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "appearance";
  std::filesystem::create_directories(dir);
  return dir;
}

// A PNG texture is decoded from sRGB at its own bit depth: a 16-bit file keeps the codes
// between two 8-bit levels (a smooth gradient stays smooth), an 8-bit file gives its levels;
// alpha stays linear. The reference is the sRGB transfer function at each code value.
TEST(LoadTexture, DecodesPngAtItsOwnBitDepth) {
  Project project;
  project.base_dir = OutDir().string();
  Image16 codes16(4, 1, 2);  // gray + alpha
  const uint16_t gray[4] = {0, 1000, 32897, 65535};  // 32897 = 128 * 257 + 1: between 8-bit levels
  for (int x = 0; x < 4; ++x) {
    codes16.at(x, 0, 0) = gray[x];
    codes16.at(x, 0, 1) = uint16_t(65535 - gray[x]);
  }
  WritePng((OutDir() / "gray16.png").string(), codes16);
  const std::shared_ptr<const ImageF> texture16 = LoadTexture(project, "gray16.png");
  ASSERT_EQ(texture16->channels(), 2);
  for (int x = 0; x < 4; ++x) {
    EXPECT_NEAR(texture16->at(x, 0, 0), SrgbToLinear(gray[x] / 65535.0), 1e-7) << x;
    EXPECT_NEAR(texture16->at(x, 0, 1), (65535 - gray[x]) / 65535.0, 1e-7) << x;
  }
  EXPECT_GT(texture16->at(2, 0, 0), SrgbToLinear(128 / 255.0) + 1e-6) << "read at 8 bits";

  Image8 codes8(2, 1, 3);
  for (int c = 0; c < 3; ++c) {
    codes8.at(0, 0, c) = uint8_t(10 + c);
    codes8.at(1, 0, c) = uint8_t(200 + c);
  }
  WritePng((OutDir() / "rgb8.png").string(), codes8);
  const std::shared_ptr<const ImageF> texture8 = LoadTexture(project, "rgb8.png");
  ASSERT_EQ(texture8->channels(), 3);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(texture8->at(0, 0, c), SrgbToLinear((10 + c) / 255.0), 1e-7);
    EXPECT_NEAR(texture8->at(1, 0, c), SrgbToLinear((200 + c) / 255.0), 1e-7);
  }
}

// An EXR texture is read as it is (linear); a value no albedo can have is an error naming
// the file and the pixel.
TEST(LoadTexture, ExrValuesMustBeFiniteAndNonNegative) {
  Project project;
  project.base_dir = OutDir().string();
  ImageF texture(3, 2, 3);
  for (size_t i = 0; i < texture.values().size(); ++i) texture.values()[i] = 0.1f * float(i);
  WriteExr((OutDir() / "good.exr").string(), texture);
  const std::shared_ptr<const ImageF> read = LoadTexture(project, "good.exr");
  EXPECT_EQ(read->values(), texture.values());
  for (const float bad : {std::nanf(""), -0.5f, INFINITY, 1e6f}) {
    ImageF broken = texture;
    broken.at(2, 1, 1) = bad;
    const std::string path = (OutDir() / "bad.exr").string();
    WriteExr(path, broken);
    try {
      LoadTexture(project, "bad.exr");
      ADD_FAILURE() << "expected an InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": pixel (2, 1) channel 1 is " + fmt::format("{}", bad) +
                                           ", expected a finite texture value in [0, 65504]");
    }
  }
}

// A texture wider or taller than kMaxTextureSide is refused from its header, PNG and EXR
// alike, with the file and its size; one at the limit loads.
TEST(LoadTexture, RefusesTexturesLargerThanEveryGlHolds) {
  Project project;
  project.base_dir = OutDir().string();
  WritePng((OutDir() / "wide.png").string(), Image8(kMaxTextureSide + 1, 1, 3));
  WriteExr((OutDir() / "tall.exr").string(), ImageF(2, kMaxTextureSide + 1, 3));
  for (const auto& [name, size] : {std::pair<std::string, std::string>{"wide.png", fmt::format("{}x1", kMaxTextureSide + 1)},
                                   {"tall.exr", fmt::format("2x{}", kMaxTextureSide + 1)}}) {
    try {
      LoadTexture(project, name);
      ADD_FAILURE() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), (OutDir() / name).string() + ": is " + size +
                                           ", expected a texture of at most 16384 texels per side (what every OpenGL "
                                           "4.5 renderer holds): scale it down");
    }
  }
  WritePng((OutDir() / "at_limit.png").string(), Image8(kMaxTextureSide, 1, 3));
  EXPECT_EQ(LoadTexture(project, "at_limit.png")->width(), kMaxTextureSide);
}

}  // namespace
}  // namespace shaderlamps
