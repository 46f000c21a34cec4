#include "shaderlamps/image/image_io.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

std::string OutPath(const std::string& name) {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "image_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Png, RoundTrips8And16Bit) {
  for (int channels = 1; channels <= 4; ++channels) {
    Image8 image8(7, 5, channels);
    Image16 image16(7, 5, channels);
    for (size_t i = 0; i < image8.values().size(); ++i) {
      image8.values()[i] = static_cast<uint8_t>(i * 37);
      image16.values()[i] = static_cast<uint16_t>(i * 4099 + 1);
    }
    WritePng(OutPath("a8.png"), image8);
    WritePng(OutPath("a16.png"), image16);
    const Image8 back8 = ReadPng8(OutPath("a8.png"));
    const Image16 back16 = ReadPng16(OutPath("a16.png"));
    ASSERT_TRUE(back8.SameShape(image8));
    EXPECT_EQ(back8.values(), image8.values());
    ASSERT_TRUE(back16.SameShape(image16));
    EXPECT_EQ(back16.values(), image16.values());
    // Cross depth: 8-bit read as 16 scales by 257.
    const Image16 widened = ReadPng16(OutPath("a8.png"));
    EXPECT_EQ(widened.values()[3], image8.values()[3] * 257);
  }
}

// The header as the file's IHDR chunk holds it (PNG spec: width and height big-endian at
// bytes 16 and 20, bit depth at 24, colour type at 25), read here byte by byte.
TEST(Png, HeaderIsTheFilesOwn) {
  const int kChannelsOfColourType[7] = {1, 0, 3, 1, 2, 0, 4};
  for (int channels = 1; channels <= 4; ++channels) {
    WritePng(OutPath("h8.png"), Image8(300, 2, channels));
    WritePng(OutPath("h16.png"), Image16(5, 3000, channels));
    for (const char* name : {"h8.png", "h16.png"}) {
      std::ifstream file(OutPath(name), std::ios::binary);
      unsigned char ihdr[26] = {};
      file.read(reinterpret_cast<char*>(ihdr), sizeof(ihdr));
      ASSERT_TRUE(file) << name;
      const auto be32 = [&](int at) { return (ihdr[at] << 24) | (ihdr[at + 1] << 16) | (ihdr[at + 2] << 8) | ihdr[at + 3]; };
      const PngHeader header = ReadPngHeader(OutPath(name));
      EXPECT_EQ(header.width, be32(16)) << name;
      EXPECT_EQ(header.height, be32(20)) << name;
      EXPECT_EQ(header.bit_depth, ihdr[24]) << name;
      ASSERT_LT(ihdr[25], 7);
      EXPECT_EQ(header.channels, kChannelsOfColourType[ihdr[25]]) << name;
      EXPECT_EQ(header.channels, channels) << name;
    }
    EXPECT_EQ(ReadPngHeader(OutPath("h8.png")).bit_depth, 8);
    EXPECT_EQ(ReadPngHeader(OutPath("h16.png")).bit_depth, 16);
  }
}

TEST(Exr, RoundTripsFloats) {
  for (int channels : {1, 3, 4}) {
    ImageF image(9, 4, channels);
    for (size_t i = 0; i < image.values().size(); ++i) image.values()[i] = 0.001f * i - 0.3f;
    WriteExr(OutPath("a.exr"), image);
    const ImageF back = ReadExr(OutPath("a.exr"));
    ASSERT_TRUE(back.SameShape(image));
    EXPECT_EQ(back.values(), image.values());
    const ExrHeader header = ReadExrHeader(OutPath("a.exr"));  // what ReadExr read, without the pixels
    EXPECT_EQ(header.width, back.width());
    EXPECT_EQ(header.height, back.height());
    EXPECT_EQ(header.channels, back.channels());
  }
}

void ExpectReadFails(const std::string& path, const std::string& fragment) {
  try {
    if (path.ends_with(".exr")) ReadExr(path);
    else ReadPng8(path);
    FAIL() << "expected an InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(ImageReaders, BrokenFilesGiveClearErrors) {
  const std::string dir = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  ExpectReadFails(dir + "empty.png", "not a PNG");
  ExpectReadFails(dir + "wrong_magic.png", "not a PNG");
  ExpectReadFails(dir + "truncated.png", "invalid PNG");
  ExpectReadFails(dir + "absurd_size.png", "invalid PNG");
  ExpectReadFails(dir + "empty.exr", "not an OpenEXR");
  ExpectReadFails(dir + "truncated.exr", "invalid EXR");
  ExpectReadFails(dir + "missing.png", "cannot open");
  // A pipe is refused at once (the read would wait for a writer), a directory named.
  for (const char* name : {"pipe.png", "pipe.exr"}) {
    const std::string fifo = OutPath(name);
    std::filesystem::remove(fifo);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    ExpectReadFails(fifo, "is not a regular file (a pipe, device or socket)");
  }
  ExpectReadFails(dir, "is a directory");
  std::filesystem::create_directories(OutPath("directory.exr"));
  ExpectReadFails(OutPath("directory.exr"), "is a directory, expected an OpenEXR file");
  // The header reader: the same errors for what its header shows.
  for (const auto& [name, fragment] : {std::pair{"empty.png", "not a PNG"}, {"wrong_magic.png", "not a PNG"},
                                       {"absurd_size.png", "invalid PNG"}, {"missing.png", "cannot open"}}) {
    try {
      ReadPngHeader(dir + name);
      ADD_FAILURE() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(dir + name, 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace shaderlamps
