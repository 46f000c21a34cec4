#include "shaderlamps/blending/distance_field.h"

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
  // Whether the axial step from i to its neighbour (dx, dy) is open.
  auto axial_open = [&](int x, int y, int dx, int dy) {
    const int nx = x + dx, ny = y + dy;
    if (nx < 0 || ny < 0 || nx >= width || ny >= height) return false;
    const size_t i = size_t(y) * width + x, j = size_t(ny) * width + nx;
    if (!region[j]) return false;
    if (dx == 1) return !blocked_right[i];
    if (dx == -1) return !blocked_right[j];
    if (dy == 1) return !blocked_down[i];
    return !blocked_down[j];
  };
  std::vector<uint8_t> done(n, 0);
  for (uint32_t current = 0; pending > 0; ++current) {
    std::vector<uint32_t>& bucket = buckets[current % (kDiagonal + 1)];
    for (size_t k = 0; k < bucket.size(); ++k) {
      const uint32_t i = bucket[k];
      --pending;
      if (done[i] || distance[i] != current) continue;
      done[i] = 1;
      const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
      auto relax = [&](size_t j, uint32_t cost) {
        const uint32_t d = current + cost;
        if (d < distance[j]) {
          distance[j] = d;
          buckets[d % (kDiagonal + 1)].push_back(static_cast<uint32_t>(j));
          ++pending;
        }
      };
      const bool right = axial_open(x, y, 1, 0), left = axial_open(x, y, -1, 0);
      const bool down = axial_open(x, y, 0, 1), up = axial_open(x, y, 0, -1);
      if (right) relax(i + 1, kAxial);
      if (left) relax(i - 1, kAxial);
      if (down) relax(i + width, kAxial);
      if (up) relax(i - width, kAxial);
      // Diagonals: both L-shaped detours open (a diagonal never slips through a corner).
      auto diagonal = [&](int dx, int dy, bool first_x, bool first_y) {
        if (!first_x || !first_y) return;
        if (!axial_open(x + dx, y, 0, dy) || !axial_open(x, y + dy, dx, 0)) return;
        relax(size_t(y + dy) * width + (x + dx), kDiagonal);
      };
      diagonal(1, 1, right, down);
      diagonal(-1, 1, left, down);
      diagonal(1, -1, right, up);
      diagonal(-1, -1, left, up);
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
