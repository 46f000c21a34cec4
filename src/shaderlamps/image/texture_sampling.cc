#include "shaderlamps/image/texture_sampling.h"

#include <cmath>

namespace shaderlamps {

std::array<double, 3> SampleTextureBilinear(const ImageF& texture, double u, double v) {
  const int w = texture.width(), h = texture.height();
  const double x = u * w - 0.5, y = (1.0 - v) * h - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto wrap = [](long i, int n) { return int(((i % n) + n) % n); };
  const int x0 = wrap(long(fx), w), x1 = wrap(long(fx) + 1, w);
  const int y0 = wrap(long(fy), h), y1 = wrap(long(fy) + 1, h);
  std::array<double, 3> result;
  for (int c = 0; c < 3; ++c) {
    const int cc = texture.channels() < 3 ? 0 : c;  // gray, or gray + alpha: the gray
    const double top = texture.at(x0, y0, cc) * (1 - tx) + texture.at(x1, y0, cc) * tx;
    const double bottom = texture.at(x0, y1, cc) * (1 - tx) + texture.at(x1, y1, cc) * tx;
    result[c] = top * (1 - ty) + bottom * ty;
  }
  return result;
}

}  // namespace shaderlamps
