#include "shaderlamps/image/colormap.h"

#include <algorithm>
#include <cmath>

namespace shaderlamps {

std::array<double, 3> RampColor(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const std::array<double, 3> a = {0.05, 0.05, 0.35}, b = {0.1, 0.6, 0.55}, c = {0.98, 0.9, 0.15};
  std::array<double, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = t < 0.5 ? a[k] + (b[k] - a[k]) * (2 * t) : b[k] + (c[k] - b[k]) * (2 * t - 1);
  return out;
}

Image8 ColorMap(const ImageF& values, double lo, double hi, const Image8* mask) {
  SL_CHECK_EQ(values.channels(), 1);
  Image8 out(values.width(), values.height(), 3, 0);
  for (int y = 0; y < values.height(); ++y) {
    for (int x = 0; x < values.width(); ++x) {
      if (mask != nullptr && !mask->at(x, y)) continue;
      const auto c = RampColor((values.at(x, y) - lo) / (hi - lo));
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = static_cast<uint8_t>(std::lround(c[k] * 255));
    }
  }
  return out;
}

}  // namespace shaderlamps
