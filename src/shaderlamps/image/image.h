// Image<T>: a dense, interleaved, row-major image. Row 0 is the top row and pixel (x, y)
// covers [x, x+1) x [y, y+1) in the pixel convention of docs/conventions.md. Values are
// whatever the producer says (linear light for float images unless named otherwise).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

template <typename T>
class Image {
 public:
  Image() = default;
  // Preconditions: width, height >= 0; channels in [1, 4].
  Image(int width, int height, int channels, T fill = T())
      : width_(width), height_(height), channels_(channels) {
    SL_CHECK_GE(width, 0);
    SL_CHECK_GE(height, 0);
    SL_CHECK_MSG(channels >= 1 && channels <= 4, "channels = {}, expected 1..4", channels);
    data_.assign(static_cast<size_t>(width) * height * channels, fill);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }
  size_t num_pixels() const { return static_cast<size_t>(width_) * height_; }
  bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool SameShape(const Image& other) const {
    return width_ == other.width_ && height_ == other.height_ && channels_ == other.channels_;
  }

  T& at(int x, int y, int c = 0) { return data_[Index(x, y, c)]; }
  const T& at(int x, int y, int c = 0) const { return data_[Index(x, y, c)]; }
  T* row(int y) { return data_.data() + static_cast<size_t>(y) * width_ * channels_; }
  const T* row(int y) const { return data_.data() + static_cast<size_t>(y) * width_ * channels_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

 private:
  size_t Index(int x, int y, int c) const {
    SL_CHECK_MSG(Contains(x, y) && c >= 0 && c < channels_,
                 "pixel ({}, {}, {}) outside {}x{}x{}", x, y, c, width_, height_, channels_);
    return (static_cast<size_t>(y) * width_ + x) * channels_ + c;
  }

  int width_ = 0;
  int height_ = 0;
  int channels_ = 0;
  std::vector<T> data_;
};

using ImageF = Image<float>;
using Image8 = Image<uint8_t>;
using Image16 = Image<uint16_t>;

}  // namespace shaderlamps
