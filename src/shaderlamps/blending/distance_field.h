// Shortest distances in a framebuffer along paths that avoid obstacles (paper §4.3: from
// each pixel to the nearest pixel lit by this projector alone, without crossing depth
// discontinuities).
//
// Paths run between 8-neighbours; a step is allowed only if the graph says so. Distances
// are computed exactly on that graph with integer step costs 5 (axial) and 7 (diagonal) by
// Dial's bucket algorithm (O(pixels)), then divided by 5. On open ground this chamfer
// metric lies within [0.9899, 1.078] of the Euclidean distance (tested); around obstacles
// it is the same metric's geodesic.
#pragma once

#include <cstdint>
#include <vector>

namespace shaderlamps {

inline constexpr float kUnreachableDistance = 1.0e6f;

// One byte per pixel describes the graph: which axial steps leave the pixel and whether it
// is a source (distance 0). A diagonal step is allowed only if both of its L-shaped
// two-step detours are (a diagonal never slips through a corner).
enum ObstacleCell : uint8_t {
  kStepRight = 1,
  kStepLeft = 2,
  kStepDown = 4,
  kStepUp = 8,
  kSourceCell = 16,
};

// Scratch memory of the solver (its bucket queues); reusing one across calls avoids
// reallocating them.
struct ObstacleDistanceWorkspace {
  std::vector<uint32_t> buckets[8];
};

// Preconditions: `cells` and `distance` hold width * height values; steps are symmetric
// (pixel i steps right to j exactly when j steps left to i, likewise down/up) and never
// leave the image. Writes distances in pixels to `distance`, kUnreachableDistance where no
// path leads to a source.
void ComputeObstacleDistance(int width, int height, const uint8_t* cells, float* distance,
                             ObstacleDistanceWorkspace* workspace = nullptr);

// The cells of a region with blocked steps: `source[i]` marks the pixels at distance 0,
// `region[i]` the pixels paths may use (sources must be in it); `blocked_right[i]` /
// `blocked_down[i]` forbid the step from pixel i to its right / lower neighbour (and back).
// Outside the region: 0.
std::vector<uint8_t> MakeObstacleCells(int width, int height, const std::vector<uint8_t>& source,
                                       const std::vector<uint8_t>& region, const std::vector<uint8_t>& blocked_right,
                                       const std::vector<uint8_t>& blocked_down);

// The distances on the cells MakeObstacleCells makes (kUnreachableDistance outside the
// region).
std::vector<float> ComputeObstacleDistance(int width, int height, const std::vector<uint8_t>& source,
                                           const std::vector<uint8_t>& region,
                                           const std::vector<uint8_t>& blocked_right,
                                           const std::vector<uint8_t>& blocked_down);

}  // namespace shaderlamps
