// Shortest distances in a framebuffer along paths that avoid obstacles (paper §4.3: from
// each pixel to the nearest pixel lit by this projector alone, without crossing depth
// discontinuities).
//
// Paths run between 8-neighbours; a step is allowed only if `passable(a, b)` says so.
// Distances are computed exactly on that graph with integer step costs 5 (axial) and 7
// (diagonal) by Dial's bucket algorithm (O(pixels)), then divided by 5. On open ground this
// chamfer metric lies within [0.9899, 1.078] of the Euclidean distance (tested); around
// obstacles it is the same metric's geodesic.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace shaderlamps {

inline constexpr float kUnreachableDistance = 1.0e6f;

// `source[i]` marks the pixels at distance 0; `region[i]` the pixels paths may use (sources
// must be in it). `blocked_right[i]` / `blocked_down[i]` forbid the step from pixel i to its
// right / lower neighbour (and back); a diagonal step is allowed only if both of its
// L-shaped two-step detours are. Returns distances in pixels, kUnreachableDistance where no
// path exists or outside the region.
std::vector<float> ComputeObstacleDistance(int width, int height, const std::vector<uint8_t>& source,
                                           const std::vector<uint8_t>& region,
                                           const std::vector<uint8_t>& blocked_right,
                                           const std::vector<uint8_t>& blocked_down);

}  // namespace shaderlamps
