// Shortest distances in a framebuffer along paths that avoid obstacles (paper §4.3: from
// each pixel to the nearest pixel lit by this projector alone, without crossing depth
// discontinuities).
//
// Paths run between 8-neighbours; a step is allowed only if the graph says so. Distances
// are computed exactly on that graph with integer step costs 5 (axial) and 7 (diagonal),
// then divided by 5. On open ground this chamfer metric lies within [0.9899, 1.078] of the
// Euclidean distance (tested); around obstacles it is the same metric's geodesic.
//
// Two exact solvers, with equal results: raster sweeps (forward and backward row passes,
// each relaxing the steps into a pixel from the row before and from its side, repeated on
// the rows that may still change until none does; fast where paths turn back rarely, as
// around a projection's shadows) and Dial's bucket algorithm (O(pixels) whatever the
// obstacles). The sweeps hand over to Dial's algorithm when they have run too long.
#pragma once

#include <cstddef>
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

// Whether the diagonal step from a pixel (cells c) to its lower-right neighbour is open:
// c steps right and down, its right neighbour (cells `right`) down, its lower neighbour
// (`below`) right, i.e. both L-shaped detours are open and the 2 x 2 block lies on one
// piece of the graph. 1 or 0, in bit arithmetic on any unsigned type, so that row loops
// over it vectorise.
template <typename T>
constexpr T DownRightStep(T c, T right, T below) {
  static_assert(kStepRight == 1 && kStepDown == 4);
  return T(c & T(c >> 2) & T(right >> 2) & below & T(1));
}

// Scratch memory of the solvers (the padded cost and step images both work on, Dial's
// bucket queues, the sweeps' row spans and flags); reusing one across calls avoids
// reallocating them.
struct ObstacleDistanceWorkspace {
  std::vector<uint32_t> buckets[8];
  std::vector<uint32_t> cost;
  std::vector<uint8_t> axial_steps, steps, dirty_forward, dirty_backward;
  std::vector<int> span_begin, span_end;
};

struct ObstacleDistanceOptions {
  // The sweeps may process this many rows per image row with content before Dial's
  // algorithm takes over (from scratch); 0: Dial's algorithm only.
  int max_sweep_rows_per_row = 8;
};

struct ObstacleDistanceReport {
  int passes = 0;             // sweep passes run (forward and backward count one each)
  size_t rows_processed = 0;  // rows the sweeps processed, all passes together
  bool dial = false;          // whether Dial's algorithm gave the result
};

// Preconditions: `cells` and `distance` hold width * height values; steps are symmetric
// (pixel i steps right to j exactly when j steps left to i, likewise down/up) and never
// leave the image. Writes distances in pixels to `distance`, kUnreachableDistance where no
// path leads to a source.
void ComputeObstacleDistance(int width, int height, const uint8_t* cells, float* distance,
                             ObstacleDistanceWorkspace* workspace = nullptr,
                             const ObstacleDistanceOptions& options = {},
                             ObstacleDistanceReport* report = nullptr);

// The cells of a region with blocked steps: `source[i]` marks the pixels at distance 0,
// `region[i]` the pixels paths may use (sources must be in it); `blocked_right[i]` /
// `blocked_down[i]` forbid the step from pixel i to its right / lower neighbour (and back).
// Outside the region: 0.
std::vector<uint8_t> MakeObstacleCells(int width, int height, const std::vector<uint8_t>& source,
                                       const std::vector<uint8_t>& region,
                                       const std::vector<uint8_t>& blocked_right,
                                       const std::vector<uint8_t>& blocked_down);

// The distances on the cells MakeObstacleCells makes (kUnreachableDistance outside the
// region).
std::vector<float> ComputeObstacleDistance(
    int width, int height, const std::vector<uint8_t>& source, const std::vector<uint8_t>& region,
    const std::vector<uint8_t>& blocked_right, const std::vector<uint8_t>& blocked_down,
    const ObstacleDistanceOptions& options = {}, ObstacleDistanceReport* report = nullptr);

}  // namespace shaderlamps
