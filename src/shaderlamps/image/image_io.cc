#include "shaderlamps/image/image_io.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfTestFile.h>
#include <fmt/format.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

// ---- PNG -------------------------------------------------------------------------------
// libpng reports errors by longjmp. The functions that call setjmp hold only plain data so
// that nothing with a destructor is skipped; the C++ wrappers turn the message into an
// InputError afterwards.

struct PngErrorState {
  std::jmp_buf jump;
  char message[256] = {0};
};

void PngErrorFn(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  std::longjmp(state->jump, 1);
}

void PngWarningFn(png_structp, png_const_charp) {}

struct PngReadResult {
  int width = 0, height = 0, channels = 0, bit_depth = 0;
  unsigned char* pixels = nullptr;  // malloc'ed, big-endian for 16 bit
  char error[256] = {0};
};

// Reads a PNG into `result`; on failure result->error is set. want_16: 16 bits per channel.
// header_only: the file's own size, channels and bit depth, no pixels.
void ReadPngRaw(std::FILE* file, bool want_16, bool header_only, PngReadResult* result) {
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, PngErrorFn, PngWarningFn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  png_bytep* volatile rows = nullptr;
  if (png == nullptr || info == nullptr) {
    std::snprintf(result->error, sizeof(result->error), "out of memory");
    png_destroy_read_struct(&png, &info, nullptr);
    return;
  }
  if (setjmp(state.jump)) {
    std::snprintf(result->error, sizeof(result->error), "%s", state.message);
    std::free(rows);
    std::free(result->pixels);
    result->pixels = nullptr;
    png_destroy_read_struct(&png, &info, nullptr);
    return;
  }
  png_set_user_limits(png, kMaxImageSide, kMaxImageSide);
  png_init_io(png, file);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (header_only) {
    result->width = static_cast<int>(png_get_image_width(png, info));
    result->height = static_cast<int>(png_get_image_height(png, info));
    result->channels = png_get_channels(png, info);
    result->bit_depth = depth;
    png_destroy_read_struct(&png, &info, nullptr);
    return;
  }
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (want_16 && depth < 16) png_set_expand_16(png);
  if (!want_16 && depth == 16) png_set_strip_16(png);
  png_read_update_info(png, info);
  result->width = static_cast<int>(png_get_image_width(png, info));
  result->height = static_cast<int>(png_get_image_height(png, info));
  result->channels = png_get_channels(png, info);
  result->bit_depth = png_get_bit_depth(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  result->pixels = static_cast<unsigned char*>(std::malloc(row_bytes * result->height));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * result->height));
  if (result->pixels == nullptr || rows == nullptr) png_error(png, "out of memory");
  for (int y = 0; y < result->height; ++y) rows[y] = result->pixels + row_bytes * y;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  std::free(rows);
  png_destroy_read_struct(&png, &info, nullptr);
}

struct PngWriteRequest {
  int width, height, channels, bit_depth;
  const unsigned char* pixels;  // big-endian for 16 bit
};

void WritePngRaw(std::FILE* file, const PngWriteRequest& request, char* error, size_t error_size) {
  PngErrorState state;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, PngErrorFn, PngWarningFn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    std::snprintf(error, error_size, "out of memory");
    png_destroy_write_struct(&png, &info);
    return;
  }
  if (setjmp(state.jump)) {
    std::snprintf(error, error_size, "%s", state.message);
    png_destroy_write_struct(&png, &info);
    return;
  }
  static const int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                    PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGBA};
  png_init_io(png, file);
  png_set_IHDR(png, info, request.width, request.height, request.bit_depth,
               kColorTypes[request.channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  const size_t row_bytes = static_cast<size_t>(request.width) * request.channels * (request.bit_depth / 8);
  for (int y = 0; y < request.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(request.pixels + row_bytes * y));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

struct FileCloser {
  void operator()(std::FILE* f) const { if (f) std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

PngReadResult ReadPngChecked(const std::string& path, bool want_16, bool header_only = false) {
  CheckRegularFile(path, "a PNG file");
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw FileError(path, fmt::format("cannot open: {}", std::strerror(errno)));
  unsigned char signature[8] = {0};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw FileError(path, "not a PNG file (wrong signature)");
  }
  std::rewind(file.get());
  PngReadResult result;
  ReadPngRaw(file.get(), want_16, header_only, &result);
  if (result.error[0] != '\0') throw FileError(path, fmt::format("invalid PNG: {}", result.error));
  return result;
}

template <typename T>
void WritePngImpl(const std::string& path, const Image<T>& image) {
  SL_CHECK(!image.empty());
  constexpr int kBitDepth = sizeof(T) * 8;
  std::vector<unsigned char> bytes;
  const unsigned char* pixels = reinterpret_cast<const unsigned char*>(image.data());
  if constexpr (kBitDepth == 16) {
    bytes.resize(image.values().size() * 2);
    for (size_t i = 0; i < image.values().size(); ++i) {
      bytes[2 * i] = static_cast<unsigned char>(image.values()[i] >> 8);
      bytes[2 * i + 1] = static_cast<unsigned char>(image.values()[i] & 0xff);
    }
    pixels = bytes.data();
  }
  WriteFileAtomicallyWith(path, [&](const std::string& temp_path) {
    FilePtr file(std::fopen(temp_path.c_str(), "wb"));
    if (!file) throw FileError(path, fmt::format("cannot create: {}", std::strerror(errno)));
    char error[256] = {0};
    WritePngRaw(file.get(), {image.width(), image.height(), image.channels(), kBitDepth, pixels},
                error, sizeof(error));
    if (error[0] != '\0') throw FileError(path, fmt::format("cannot write PNG: {}", error));
    if (std::fflush(file.get()) != 0) throw FileError(path, "cannot write PNG: disk full?");
  });
}

}  // namespace

Image8 ReadPng8(const std::string& path) {
  PngReadResult raw = ReadPngChecked(path, false);
  Image8 image(raw.width, raw.height, raw.channels);
  std::memcpy(image.data(), raw.pixels, image.values().size());
  std::free(raw.pixels);
  return image;
}

Image16 ReadPng16(const std::string& path) {
  PngReadResult raw = ReadPngChecked(path, true);
  Image16 image(raw.width, raw.height, raw.channels);
  for (size_t i = 0; i < image.values().size(); ++i) {
    image.values()[i] = static_cast<uint16_t>((raw.pixels[2 * i] << 8) | raw.pixels[2 * i + 1]);
  }
  std::free(raw.pixels);
  return image;
}

PngHeader ReadPngHeader(const std::string& path) {
  const PngReadResult raw = ReadPngChecked(path, false, true);
  return {raw.width, raw.height, raw.channels, raw.bit_depth};
}

void WritePng(const std::string& path, const Image8& image) { WritePngImpl(path, image); }
void WritePng(const std::string& path, const Image16& image) { WritePngImpl(path, image); }

// ---- EXR -------------------------------------------------------------------------------

namespace {
const char* const kExrChannelNames[4][4] = {
    {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
}

void WriteExr(const std::string& path, const ImageF& image) {
  SL_CHECK(!image.empty());
  WriteFileAtomicallyWith(path, [&](const std::string& temp_path) {
    try {
      Imf::Header header(image.width(), image.height());
      header.compression() = Imf::ZIP_COMPRESSION;
      Imf::FrameBuffer frame_buffer;
      const size_t x_stride = sizeof(float) * image.channels();
      const size_t y_stride = x_stride * image.width();
      char* base = const_cast<char*>(reinterpret_cast<const char*>(image.data()));
      for (int c = 0; c < image.channels(); ++c) {
        const char* name = kExrChannelNames[image.channels() - 1][c];
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        frame_buffer.insert(name, Imf::Slice(Imf::FLOAT, base + c * sizeof(float), x_stride, y_stride));
      }
      Imf::OutputFile file(temp_path.c_str(), header);
      file.setFrameBuffer(frame_buffer);
      file.writePixels(image.height());
    } catch (const std::exception& e) {
      throw FileError(path, fmt::format("cannot write EXR: {}", e.what()));
    }
  });
}

namespace {

// The channels ReadExr reads from a header's list, most first: R,G,B,A, then R,G,B, Y,A, Y.
std::vector<std::string> ExrChannelsToRead(const Imf::ChannelList& list) {
  for (int count : {4, 3, 2, 1}) {
    bool all = true;
    for (int c = 0; c < count; ++c) all = all && list.findChannel(kExrChannelNames[count - 1][c]);
    if (all) return std::vector<std::string>(kExrChannelNames[count - 1], kExrChannelNames[count - 1] + count);
  }
  return {};
}

// Opens `path` as an EXR and checks its header: a data window of at most kMaxImageSide per
// side and channels ReadExr reads. Then `read(file, window, channel names)`; OpenEXR's
// exceptions become FileError.
template <typename Read>
auto WithCheckedExr(const std::string& path, Read read) {
  CheckRegularFile(path, "an OpenEXR file");
  bool tiled = false;
  if (!Imf::isOpenExrFile(path.c_str(), tiled)) throw FileError(path, "not an OpenEXR file (wrong magic)");
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const int64_t width = int64_t(window.max.x) - window.min.x + 1;
    const int64_t height = int64_t(window.max.y) - window.min.y + 1;
    if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
      throw FileError(path, fmt::format("absurd image size {}x{}", width, height));
    }
    const std::vector<std::string> names = ExrChannelsToRead(file.header().channels());
    if (names.empty()) throw FileError(path, "EXR has no Y or R,G,B channels");
    return read(file, window, names);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw FileError(path, fmt::format("invalid EXR: {}", e.what()));
  }
}

}  // namespace

ImageF ReadExr(const std::string& path) {
  return WithCheckedExr(path, [](Imf::InputFile& file, const Imath::Box2i& window, const std::vector<std::string>& names) {
    ImageF image(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1, static_cast<int>(names.size()));
    Imf::FrameBuffer frame_buffer;
    const size_t x_stride = sizeof(float) * image.channels();
    const size_t y_stride = x_stride * image.width();
    char* base = reinterpret_cast<char*>(image.data()) -
                 (int64_t(window.min.x) * x_stride + int64_t(window.min.y) * y_stride);
    for (size_t c = 0; c < names.size(); ++c) {
      frame_buffer.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), x_stride, y_stride));
    }
    file.setFrameBuffer(frame_buffer);
    file.readPixels(window.min.y, window.max.y);
    return image;
  });
}

ExrHeader ReadExrHeader(const std::string& path) {
  return WithCheckedExr(path, [](Imf::InputFile&, const Imath::Box2i& window, const std::vector<std::string>& names) {
    return ExrHeader{window.max.x - window.min.x + 1, window.max.y - window.min.y + 1, static_cast<int>(names.size())};
  });
}

}  // namespace shaderlamps
