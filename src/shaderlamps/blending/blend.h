// Blend weights across projectors (paper §4.3, DESIGN.md §1.5 and §6). Where several
// projectors light a surface point, each contributes a weight and the weights of the
// corresponding pixels sum to 1. The paper's method respects occlusion and depth
// discontinuities: for each projector pixel, d_p is the shortest framebuffer distance to a
// pixel lit by this projector alone (overlap count 1) along paths that never cross a depth
// discontinuity or leave the lit region (blending/distance_field.h), and
//   w_p = (1/d_p) / sum_{q lights x} (1/d_q),   1 where p lights alone, 0 where unlit.
// Baselines behind the same call: `hard` (the projector with the best cos(theta)/d^2 takes
// all), `edge` (distance to the projector's own image border, normalised: Raskar 1999,
// Szeliski 1997 feathering as Splash does), `angle` (proportional to cos theta_p, Debevec
// 1998). Everything works on Coverage data, with no GL.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/blending/coverage.h"
#include "shaderlamps/image/image.h"

namespace shaderlamps {

enum class BlendMethod { kPaper, kHard, kEdge, kAngle };

// "paper", "hard", "edge", "angle" <-> BlendMethod; std::nullopt for other names.
std::optional<BlendMethod> BlendMethodFromName(const std::string& name);
std::string BlendMethodName(BlendMethod method);
std::vector<BlendMethod> AllBlendMethods();

struct BlendProjector {
  PinholeCamera camera;
  Rigid3d proj_from_world;
  const Coverage* coverage = nullptr;
};

struct BlendWeightOptions {
  BlendMethod method = BlendMethod::kPaper;
  double theta_max_deg = 60.0;
  // A depth discontinuity between neighbouring pixels: their surface points are further
  // apart than this fraction of their depth, or they are on different objects.
  double discontinuity_ratio = 0.05;
  // Shadow-buffer test: a point is visible to projector q if its depth in q is within
  // `visibility_tolerance_px` pixel footprints (slope-scaled by 1/cos theta_q) of q's depth at
  // the pixel that holds its projection.
  double visibility_tolerance_px = 1.5;
  int num_threads = 0;
  std::string Check() const;
};

struct ProjectorBlend {
  ImageF weight;                        // 1 channel, [0, 1], 0 where unlit
  Image<uint8_t> overlap_count;         // number of projectors lighting this pixel's point
  // paper: d_p in pixels (kUnreachableDistance where no path leads to a pixel lit by p
  // alone); null for the baselines. Shared with the BlendEvaluator, which reads it.
  std::shared_ptr<ImageF> distance;
  Image<uint8_t> discontinuity;         // 1 where a depth discontinuity borders the pixel
};

struct BlendStats {
  // Largest |w(a) - w(b)| between 4-neighbour lit pixels not separated by a discontinuity,
  // over all projectors.
  double max_neighbour_change = 0;
  // Its 99th percentile over the pairs in or next to an overlap (count > 1), rounded up to a
  // multiple of 2^-12. The maximum is set where two single-projector regions meet across an
  // overlap a pixel or two wide (the minaret bases, the vase's rim): there every method must
  // jump.
  double p99_neighbour_change = 0;
  // Wall-clock time of the whole computation and of its steps (they add up to about
  // `seconds`): cross-projector visibility with the discontinuity graph, the distance fields
  // (paper only), the weight images with the smoothness figures above.
  double seconds = 0;
  double visibility_seconds = 0;
  double distance_seconds = 0;
  double weights_seconds = 0;
};

struct BlendResult {
  std::vector<ProjectorBlend> projectors;
  BlendStats stats;
};

class BlendWorkspace;

// The blend weight as a function of a surface point: which projectors light it (the
// shadow-buffer test against each projector's coverage depth, and theta_max) and the weight
// of each. Every pixel of every weight image is this function at the pixel's surface point,
// so the weights of the pixels that light one point come from one computation and sum to 1.
class BlendEvaluator {
 public:
  BlendEvaluator();
  ~BlendEvaluator();
  BlendEvaluator(BlendEvaluator&&) noexcept;
  BlendEvaluator& operator=(BlendEvaluator&&) noexcept;

  // Bit q set if projector q lights the point (world frame; normal is the physical normal).
  uint32_t LitBy(const Vec3d& point_in_world, const Vec3d& normal_in_world) const;
  // One weight per projector: 0 for those that do not light the point; the rest sum to 1.
  std::vector<double> WeightsAt(const Vec3d& point_in_world, const Vec3d& normal_in_world) const;

  struct Impl;

 private:
  explicit BlendEvaluator(std::unique_ptr<Impl> impl);
  friend void ComputeBlendWeightsInto(const std::vector<BlendProjector>&, const BlendWeightOptions&, BlendResult*,
                                      BlendEvaluator*, BlendWorkspace*);
  std::unique_ptr<Impl> impl_;
};

// Scratch memory of ComputeBlendWeights (per-pixel projector masks, per-row overlap spans,
// the distance field's graph and its solvers' memory, the tables of the bilinear d
// lookup). Passing the same workspace to repeated calls, as a runtime that
// re-blends after a projector moved does, reuses its buffers instead of allocating and
// page-faulting them again. Results do not depend on it. Not for concurrent calls.
class BlendWorkspace {
 public:
  BlendWorkspace();
  ~BlendWorkspace();
  BlendWorkspace(BlendWorkspace&&) noexcept;
  BlendWorkspace& operator=(BlendWorkspace&&) noexcept;

  struct Buffers;

 private:
  friend void ComputeBlendWeightsInto(const std::vector<BlendProjector>&, const BlendWeightOptions&, BlendResult*,
                                      BlendEvaluator*, BlendWorkspace*);
  std::unique_ptr<Buffers> buffers_;
};

// Preconditions: every coverage has its camera's resolution and holds, at each hit pixel,
// the point on the ray through the pixel centre at the stated depth (as Coverage defines
// it: the paper's method finds where another undistorted projector sees the pixel of an
// undistorted one from that depth, the weight function from the point); options.Check()
// is empty; at most 32 projectors. If `evaluator` is given, it receives the weight function
// (valid while the coverages live). `workspace` may be null (a temporary one is used).
BlendResult ComputeBlendWeights(const std::vector<BlendProjector>& projectors,
                                const BlendWeightOptions& options = {},
                                BlendEvaluator* evaluator = nullptr, BlendWorkspace* workspace = nullptr);

// The same into `result`, reusing the memory of its images where their sizes match (a
// distance image only where no copy of its pointer is held elsewhere). A runtime that
// re-blends with the previous result and one workspace allocates nothing (except the d
// lookup's tables while an evaluator from an earlier call still holds them).
void ComputeBlendWeightsInto(const std::vector<BlendProjector>& projectors, const BlendWeightOptions& options,
                             BlendResult* result, BlendEvaluator* evaluator = nullptr,
                             BlendWorkspace* workspace = nullptr);

// Writes weight<i>.exr (float) and weight<i>.png (16 bit) for each projector into `dir`,
// named after `names`.
void WriteWeightImages(const std::string& dir, const std::vector<std::string>& names,
                       const BlendResult& result);

}  // namespace shaderlamps
