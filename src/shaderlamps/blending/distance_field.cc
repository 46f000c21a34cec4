#include "shaderlamps/blending/distance_field.h"

#include <cstddef>
#include <limits>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

std::vector<float> ComputeObstacleDistance(int width, int height, const std::vector<uint8_t>& source,
                                           const std::vector<uint8_t>& region,
                                           const std::vector<uint8_t>& blocked_right,
                                           const std::vector<uint8_t>& blocked_down) {
  const size_t n = size_t(width) * height;
  SL_CHECK(source.size() == n && region.size() == n && blocked_right.size() == n && blocked_down.size() == n);
  constexpr uint32_t kInfinity = std::numeric_limits<uint32_t>::max();
  constexpr uint32_t kAxial = 5, kDiagonal = 7;
  std::vector<uint32_t> distance(n, kInfinity);
  // Dial's algorithm: a ring of kDiagonal + 1 buckets holds every tentative distance in
  // [current, current + kDiagonal].
  std::vector<std::vector<uint32_t>> buckets(kDiagonal + 1);
  size_t pending = 0;
  for (size_t i = 0; i < n; ++i) {
    if (source[i] && region[i]) {
      distance[i] = 0;
      buckets[0].push_back(static_cast<uint32_t>(i));
      ++pending;
    }
  }
  // Open axial steps of every pixel: bit 0 right, 1 left, 2 down, 3 up (the neighbour is in
  // the region and the step is not blocked).
  std::vector<uint8_t> open(n, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * width + x;
      if (!region[i]) continue;
      uint8_t bits = 0;
      if (x + 1 < width && region[i + 1] && !blocked_right[i]) bits |= 1;
      if (x > 0 && region[i - 1] && !blocked_right[i - 1]) bits |= 2;
      if (y + 1 < height && region[i + width] && !blocked_down[i]) bits |= 4;
      if (y > 0 && region[i - width] && !blocked_down[i - width]) bits |= 8;
      open[i] = bits;
    }
  }
  const ptrdiff_t w = width;
  for (uint32_t current = 0; pending > 0; ++current) {
    std::vector<uint32_t>& bucket = buckets[current % (kDiagonal + 1)];
    for (size_t k = 0; k < bucket.size(); ++k) {
      const uint32_t i = bucket[k];
      --pending;
      // Stale entries (the pixel was reached more cheaply since) are skipped.
      if (distance[i] != current) continue;
      auto relax = [&](size_t j, uint32_t cost) {
        const uint32_t d = current + cost;
        if (d < distance[j]) {
          distance[j] = d;
          buckets[d % (kDiagonal + 1)].push_back(static_cast<uint32_t>(j));
          ++pending;
        }
      };
      const uint8_t bits = open[i];
      if (bits & 1) relax(i + 1, kAxial);
      if (bits & 2) relax(i - 1, kAxial);
      if (bits & 4) relax(i + w, kAxial);
      if (bits & 8) relax(i - w, kAxial);
      // Diagonals: both L-shaped detours open (a diagonal never slips through a corner).
      if ((bits & 5) == 5 && (open[i + 1] & 4) && (open[i + w] & 1)) relax(i + w + 1, kDiagonal);
      if ((bits & 6) == 6 && (open[i - 1] & 4) && (open[i + w] & 2)) relax(i + w - 1, kDiagonal);
      if ((bits & 9) == 9 && (open[i + 1] & 8) && (open[i - w] & 1)) relax(i - w + 1, kDiagonal);
      if ((bits & 10) == 10 && (open[i - 1] & 8) && (open[i - w] & 2)) relax(i - w - 1, kDiagonal);
    }
    bucket.clear();
  }
  std::vector<float> result(n, kUnreachableDistance);
  for (size_t i = 0; i < n; ++i) {
    if (distance[i] != kInfinity) result[i] = float(distance[i]) / float(kAxial);
  }
  return result;
}

}  // namespace shaderlamps
