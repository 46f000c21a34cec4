#include "shaderlamps/blending/distance_field.h"

#include <cstddef>
#include <limits>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

void ComputeObstacleDistance(int width, int height, const uint8_t* cells, float* distance,
                             ObstacleDistanceWorkspace* workspace) {
  SL_CHECK(width >= 0 && height >= 0);
  ObstacleDistanceWorkspace local;
  ObstacleDistanceWorkspace& ws = workspace != nullptr ? *workspace : local;
  const size_t n = size_t(width) * height;
  const ptrdiff_t w = width;
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  constexpr uint32_t kAxial = 5, kDiagonal = 7, kRing = kDiagonal + 1;
  static_assert(sizeof(ws.buckets) / sizeof(ws.buckets[0]) == kRing);
  // Dial's algorithm on integer path costs, held exactly in `distance` (floats are exact up
  // to 2^24, far beyond 7 x the framebuffer's perimeter): a ring of kDiagonal + 1 buckets
  // holds every tentative cost in [current, current + kDiagonal].
  for (auto& bucket : ws.buckets) bucket.clear();
  // Only sources with a step to a non-source start the search: every other pixel is reached
  // first from one of those (a diagonal from an inner source costs more than the axial step
  // from the source beside it).
  size_t pending = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t c = cells[i];
    distance[i] = (c & kSourceCell) ? 0.f : kInfinity;
    if (!(c & kSourceCell)) continue;
    if (((c & kStepRight) && !(cells[i + 1] & kSourceCell)) || ((c & kStepLeft) && !(cells[i - 1] & kSourceCell)) ||
        ((c & kStepDown) && !(cells[i + w] & kSourceCell)) || ((c & kStepUp) && !(cells[i - w] & kSourceCell))) {
      ws.buckets[0].push_back(static_cast<uint32_t>(i));
      ++pending;
    }
  }
  for (uint32_t current = 0; pending > 0; ++current) {
    std::vector<uint32_t>& bucket = ws.buckets[current % kRing];
    const float current_f = float(current);
    for (size_t k = 0; k < bucket.size(); ++k) {
      const uint32_t i = bucket[k];
      --pending;
      // Stale entries (the pixel was reached more cheaply since) are skipped.
      if (distance[i] != current_f) continue;
      auto relax = [&](size_t j, uint32_t cost) {
        const float d = float(current + cost);
        if (d < distance[j]) {
          distance[j] = d;
          ws.buckets[(current + cost) % kRing].push_back(static_cast<uint32_t>(j));
          ++pending;
        }
      };
      const uint8_t bits = cells[i];
      if (bits & kStepRight) relax(i + 1, kAxial);
      if (bits & kStepLeft) relax(i - 1, kAxial);
      if (bits & kStepDown) relax(i + w, kAxial);
      if (bits & kStepUp) relax(i - w, kAxial);
      // Diagonals: both L-shaped detours open.
      if ((bits & (kStepRight | kStepDown)) == (kStepRight | kStepDown) && (cells[i + 1] & kStepDown) && (cells[i + w] & kStepRight)) {
        relax(i + w + 1, kDiagonal);
      }
      if ((bits & (kStepLeft | kStepDown)) == (kStepLeft | kStepDown) && (cells[i - 1] & kStepDown) && (cells[i + w] & kStepLeft)) {
        relax(i + w - 1, kDiagonal);
      }
      if ((bits & (kStepRight | kStepUp)) == (kStepRight | kStepUp) && (cells[i + 1] & kStepUp) && (cells[i - w] & kStepRight)) {
        relax(i - w + 1, kDiagonal);
      }
      if ((bits & (kStepLeft | kStepUp)) == (kStepLeft | kStepUp) && (cells[i - 1] & kStepUp) && (cells[i - w] & kStepLeft)) {
        relax(i - w - 1, kDiagonal);
      }
    }
    bucket.clear();
  }
  for (size_t i = 0; i < n; ++i) distance[i] = distance[i] == kInfinity ? kUnreachableDistance : distance[i] / float(kAxial);
}

std::vector<uint8_t> MakeObstacleCells(int width, int height, const std::vector<uint8_t>& source,
                                       const std::vector<uint8_t>& region, const std::vector<uint8_t>& blocked_right,
                                       const std::vector<uint8_t>& blocked_down) {
  const size_t n = size_t(width) * height;
  SL_CHECK(source.size() == n && region.size() == n && blocked_right.size() == n && blocked_down.size() == n);
  std::vector<uint8_t> cells(n, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * width + x;
      if (!region[i]) continue;
      uint8_t bits = source[i] ? kSourceCell : 0;
      if (x + 1 < width && region[i + 1] && !blocked_right[i]) bits |= kStepRight;
      if (x > 0 && region[i - 1] && !blocked_right[i - 1]) bits |= kStepLeft;
      if (y + 1 < height && region[i + width] && !blocked_down[i]) bits |= kStepDown;
      if (y > 0 && region[i - width] && !blocked_down[i - width]) bits |= kStepUp;
      cells[i] = bits;
    }
  }
  return cells;
}

std::vector<float> ComputeObstacleDistance(int width, int height, const std::vector<uint8_t>& source,
                                           const std::vector<uint8_t>& region,
                                           const std::vector<uint8_t>& blocked_right,
                                           const std::vector<uint8_t>& blocked_down) {
  const std::vector<uint8_t> cells = MakeObstacleCells(width, height, source, region, blocked_right, blocked_down);
  std::vector<float> distance(cells.size());
  ComputeObstacleDistance(width, height, cells.data(), distance.data());
  return distance;
}

}  // namespace shaderlamps
