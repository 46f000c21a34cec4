// Image files through the libraries made for them: PNG (8 and 16 bit) through libpng, EXR
// (32-bit float, channels Y / RGB / RGBA) through OpenEXR. Writers are atomic; readers
// throw InputError naming the file and what is wrong (truncated, wrong magic, absurd size).
#pragma once

#include <string>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

// Largest image the readers accept, per side (guards against absurd headers).
inline constexpr int kMaxImageSide = 32768;

// PNG: gray, gray+alpha, RGB, RGBA; palette and low bit depths are expanded.
Image8 ReadPng8(const std::string& path);    // 16-bit files are reduced to 8 bit
Image16 ReadPng16(const std::string& path);  // 8-bit files are scaled by 257
void WritePng(const std::string& path, const Image8& image);
void WritePng(const std::string& path, const Image16& image);

// What a PNG file stores, from its header alone (no pixels decoded): size, channels (1-4,
// before palette expansion: a palette file has 1) and bits per channel (1, 2, 4, 8 or 16).
struct PngHeader {
  int width = 0, height = 0, channels = 0, bit_depth = 0;
};
PngHeader ReadPngHeader(const std::string& path);

// EXR, 32-bit float. 1 channel is written as "Y", 3 as "R,G,B", 4 as "R,G,B,A".
ImageF ReadExr(const std::string& path);

// What ReadExr would return, from the header alone (no pixels decoded): the data window's
// size and the channels read (1 Y, 2 Y,A, 3 R,G,B or 4 R,G,B,A).
struct ExrHeader {
  int width = 0, height = 0, channels = 0;
};
ExrHeader ReadExrHeader(const std::string& path);
void WriteExr(const std::string& path, const ImageF& image);

}  // namespace shaderlamps
