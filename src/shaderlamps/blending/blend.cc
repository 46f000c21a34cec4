#include "shaderlamps/blending/blend.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <utility>

#include <fmt/format.h>

#include "shaderlamps/blending/distance_field.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/parallel.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/core/vectorize.h"
#include "shaderlamps/image/image_io.h"

namespace shaderlamps {
namespace {

// The row loops below are functions that GCC vectorises (core/vectorize.h); they agree
// with the scalar weight function (BlendEvaluator) to rounding.

// Bilinear weights of the four pixels around a continuous position (centres at +0.5);
// f(index, weight) is called for each neighbour inside the image. The position must be
// inside the image.
template <typename F>
inline void ForBilinearNeighbours(int width, int height, float px, float py, F&& f) {
  const float x = px - 0.5f, y = py - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const float tx = x - fx0, ty = y - fy0;
  const bool left = x0 >= 0, right = x0 + 1 < width, top = y0 >= 0, bottom = y0 + 1 < height;
  const size_t row0 = size_t(y0) * width, row1 = row0 + width;
  if (top && left) f(row0 + x0, (1 - tx) * (1 - ty));
  if (top && right) f(row0 + x0 + 1, tx * (1 - ty));
  if (bottom && left) f(row1 + x0, (1 - tx) * ty);
  if (bottom && right) f(row1 + x0 + 1, tx * ty);
}

// What projector q sees of a world point: its pixel, depth and cos theta there.
struct View {
  float px, py;
  float depth;
  float cos_theta;
};

// A projector's camera, pose and coverage unpacked for the inner loops, in float like the
// coverage data (no quaternions, no optionals).
struct FastProjector {
  // The pixel's homogeneous coordinates (x z, y z, z) of a world point: K [R | t] in rows
  // of four (the intrinsics folded in, in double, so that a projection costs 9 multiply-adds).
  float image_from_world[12];
  float centre[3];  // projector centre in the world
  float width, height;
  int w, h;
  const PinholeCamera* camera;     // for lens distortion
  const Rigid3d* proj_from_world;  // likewise
  bool distorted;
  float tolerance_scale;  // visibility_tolerance_px / fx
  const float* depth;
  // Paper only. The tables are (w + 2) x (h + 2), pixel (x, y) at (x + 1, y + 1) with a
  // border around, so that the four taps of a bilinear lookup need no clamping.
  const float* lit_depth = nullptr;  // depth where lit, +inf elsewhere and on the border (step 1 on)
  const float* distance = nullptr;   // d, w x h (step 2 on)
  const float* d_taps = nullptr;     // DistanceTable of d (step 3 on)

  FastProjector(const BlendProjector& p, double visibility_tolerance_px)
      : camera(&p.camera), proj_from_world(&p.proj_from_world), distorted(!p.camera.distortion.IsZero()) {
    Eigen::Matrix<double, 3, 4> proj;
    proj << p.proj_from_world.RotationMatrix(), p.proj_from_world.translation;
    const Eigen::Matrix<double, 3, 4> image = p.camera.K() * proj;
    for (int k = 0; k < 12; ++k) image_from_world[k] = float(image(k / 4, k % 4));
    const Vec3d c = p.proj_from_world.InverseOrigin();
    for (int k = 0; k < 3; ++k) centre[k] = float(c[k]);
    w = p.camera.width;
    h = p.camera.height;
    width = float(w);
    height = float(h);
    tolerance_scale = float(visibility_tolerance_px / p.camera.fx);
    depth = p.coverage->depth.data();
  }

  // The view of world point x (normal n) without any test: the arithmetic shared by ViewOf
  // and ProjectRun (branch-free, so that loops over it vectorise; results are meaningless
  // where Valid() fails). Lens distortion is applied by the callers.
  SL_INLINE View Project(const float* x, const float* n) const {
    const float* m = image_from_world;
    const float xz = m[0] * x[0] + m[1] * x[1] + m[2] * x[2] + m[3];
    const float yz = m[4] * x[0] + m[5] * x[1] + m[6] * x[2] + m[7];
    const float z = m[8] * x[0] + m[9] * x[1] + m[10] * x[2] + m[11];
    const float inv_z = 1.0f / z;
    const float dx = centre[0] - x[0], dy = centre[1] - x[1], dz = centre[2] - x[2];
    return View{xz * inv_z, yz * inv_z, z, (n[0] * dx + n[1] * dy + n[2] * dz) / std::sqrt(dx * dx + dy * dy + dz * dz)};
  }

  // The pixel of a distorted projector (camera model in double); false if none.
  bool DistortedPixel(const float* x, float* px, float* py) const {
    const std::optional<Vec2d> pixel = camera->Project(*proj_from_world * Vec3d(x[0], x[1], x[2]));
    if (!pixel) return false;
    *px = float(pixel->x());
    *py = float(pixel->y());
    return true;
  }

  // In front of the projector and inside its image.
  bool Valid(float px, float py, float depth) const {
    return (depth > 0) & (px >= 0) & (py >= 0) & (px < width) & (py < height);  // branch-free
  }

  // False if the point is behind the projector or outside its image.
  bool ViewOf(const Vec3f& x, const Vec3f& n, View* view) const {
    *view = Project(x.data(), n.data());
    if (distorted && !(view->depth > 0 && DistortedPixel(x.data(), &view->px, &view->py))) return false;
    return Valid(view->px, view->py, view->depth);
  }

  // The shadow-buffer tolerance: visibility_tolerance_px pixel footprints at the point,
  // slope-scaled by 1 / cos theta.
  SL_INLINE float Tolerance(const View& view) const { return tolerance_scale * view.depth / std::max(view.cos_theta, 0.1f); }

  // The shadow-buffer test: does this projector light the point, given its view (in the
  // image, within theta_max) and tolerance?
  bool Lights(const View& view, float tolerance) const {
    // The pixel whose square holds the projection decides: on the same surface, visible;
    // something nearer, in shadow. Where that pixel sees something farther or nothing
    // (depth +inf), the point lies at the edge of what q sees (a silhouette, the wall's
    // corner) and the bilinear neighbours vote, so a coverage edge does not make spurious
    // single-projector pixels.
    const Decision decision = Decide(depth[NearestPixel(view)] - view.depth, tolerance);
    return decision == kVisible || (decision == kVote && Vote(view, tolerance));
  }

  // The parts of Lights(), shared with the batched decisions of ProjectRun.
  enum Decision : uint8_t { kHidden = 0, kVisible = 1, kVote = 2 };
  size_t NearestPixel(const View& view) const { return size_t(int(view.py)) * w + int(view.px); }
  static Decision Decide(float difference, float tolerance) {
    return std::abs(difference) <= tolerance ? kVisible : difference < 0 ? kHidden : kVote;
  }
  bool Vote(const View& view, float tolerance) const {
    bool visible = false;
    ForBilinearNeighbours(w, h, view.px, view.py, [&](size_t j, float) {
      visible |= std::abs(depth[j] - view.depth) <= tolerance;
    });
    return visible;
  }

  // d at the point: bilinear over the lit pixels on the same surface (exact at pixel
  // centres). (px, py) must lie in the image.
  float DistanceAt(float px, float py, float point_depth, float tolerance) const {
    const Taps taps = TapsAt(w + 2, px, py);
    const float d = SurfaceBilinear(w + 2, d_taps, taps);
    return !IsFlagged(d) ? d : DepthTestedBilinear(w + 2, d_taps, lit_depth, taps, point_depth, tolerance);
  }

  // DistanceAt in two parts. Most lookups fall in a 2 x 2 block of pixels on one surface
  // (all four lit, the graph's steps between them open): there d is the plain bilinear mix,
  // SurfaceBilinear, branch-free so that loops over it vectorise, reading one table. Where
  // a discontinuity or the coverage's edge runs through the block (flagged in the table),
  // SurfaceBilinear's value is flagged too, and DepthTestedBilinear mixes only the taps
  // whose lit depth lies within the shadow-buffer tolerance of the point's (unlit pixels
  // and the border have +inf), renormalised; kUnreachableDistance if none does.
  struct Taps {
    // Table index of the top-left tap, pixel (x0, y0), x0, y0 >= -1; 32-bit: with a
    // 64-bit index GCC 12 does not vectorise the loops over SurfaceBilinear.
    uint32_t top;
    float left, right, upper, lower;  // bilinear weights of the two columns and the two rows
  };
  SL_INLINE static Taps TapsAt(int stride, float px, float py) {
    const float x = px - 0.5f, y = py - 0.5f;
    const float fx0 = std::floor(x), fy0 = std::floor(y);
    const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
    const float tx = x - fx0, ty = y - fy0;
    return Taps{uint32_t(y0 + 1) * uint32_t(stride) + uint32_t(x0 + 1), 1 - tx, tx, 1 - ty, ty};
  }
  SL_INLINE static float SurfaceBilinear(int stride, const float* d_taps, const Taps& t) {
    // Each row's two taps in one 64-bit load: half the loads, which GCC 12 emulates with
    // scalar ones (it emits no gather instructions for these loops).
    const uint64_t upper = LoadPair(d_taps + t.top), lower = LoadPair(d_taps + t.top + uint32_t(stride));
    const float e00 = Low(upper), d01 = Unflagged(High(upper)), d10 = Unflagged(Low(lower)), d11 = Unflagged(High(lower));
    const float d = t.upper * (t.left * Unflagged(e00) + t.right * d01) + t.lower * (t.left * d10 + t.right * d11);
    return CopyFlag(d, e00);
  }
  static float DepthTestedBilinear(int stride, const float* d_taps, const float* lit_depth, const Taps& t,
                                   float point_depth, float tolerance) {
    const size_t index[4] = {t.top, t.top + 1u, t.top + size_t(stride), t.top + size_t(stride) + 1u};
    const float weight[4] = {t.left * t.upper, t.right * t.upper, t.left * t.lower, t.right * t.lower};
    float sum = 0, total = 0;
    for (int k = 0; k < 4; ++k) {
      if (!(std::abs(lit_depth[index[k]] - point_depth) <= tolerance)) continue;
      sum += weight[k] * Unflagged(d_taps[index[k]]);
      total += weight[k];
    }
    return total > 0 ? sum / total : kUnreachableDistance;
  }
  // A pixel's d and the flag of the 2 x 2 block whose top-left it is (the sign bit, set
  // where the block does not lie on one surface) as one float of the table, and back.
  static float Flagged(float distance, bool one_surface) {
    return std::bit_cast<float>(std::bit_cast<uint32_t>(distance) | (one_surface ? 0u : 0x80000000u));
  }
  static float Unflagged(float entry) { return std::bit_cast<float>(std::bit_cast<uint32_t>(entry) & 0x7fffffffu); }
  SL_INLINE static uint64_t LoadPair(const float* entries) {
    uint64_t pair;
    std::memcpy(&pair, entries, sizeof(pair));
    return pair;
  }
  static float Low(uint64_t pair) { return std::bit_cast<float>(uint32_t(pair)); }
  static float High(uint64_t pair) { return std::bit_cast<float>(uint32_t(pair >> 32)); }
  static bool IsFlagged(float entry) { return std::bit_cast<int32_t>(entry) < 0; }
  // value (>= 0) with the flag of `entry`: bit operations, not selects, which GCC 12 would
  // merge with the caller's test of the flag into a branch that stops vectorisation.
  static float CopyFlag(float value, float entry) {
    return std::bit_cast<float>(std::bit_cast<uint32_t>(value) | (std::bit_cast<uint32_t>(entry) & 0x80000000u));
  }
};

// The table index of pixel (x, y) in a padded (w + 2) x (h + 2) table.
inline size_t PaddedIndex(int w, int x, int y) { return (size_t(y) + 1) * (size_t(w) + 2) + size_t(x) + 1; }

// Gives a padded table its size for a w x h image and `value` on its border (the inside is
// left as it is).
void PaddedBorder(int w, int h, float value, std::vector<float>* table) {
  const size_t stride = size_t(w) + 2;
  table->resize(stride * (size_t(h) + 2));
  float* t = table->data();
  std::fill(t, t + stride, value);
  std::fill(t + stride * (size_t(h) + 1), t + stride * (size_t(h) + 2), value);
  for (int y = 0; y < h; ++y) t[PaddedIndex(w, -1, y)] = t[PaddedIndex(w, w, y)] = value;
}

// The padded table of FastProjector::d_taps: pixel (x, y)'s d, flagged unless the 2 x 2
// block (x, y) .. (x + 1, y + 1) lies on one surface (the distance field's diagonal step
// down-right is open in the graph `cells`: DownRightStep); a flagged 0 on the
// border. d >= 0 everywhere, so the sign bit is free.
SL_VECTOR_CLONES
void DistanceTableRow(const uint8_t* __restrict cells, const uint8_t* __restrict cells_below,
                      const float* __restrict distance, int count, float* __restrict row) {
  for (int x = 0; x < count; ++x) {
    // In 32 bits, which vectorises beside the float loads.
    const uint32_t one_surface = DownRightStep<uint32_t>(cells[x], cells[x + 1], cells_below[x]);
    row[x] = FastProjector::Flagged(distance[x], one_surface != 0);
  }
}
void DistanceTable(int w, int h, const uint8_t* cells, const float* distance, std::vector<float>* table) {
  PaddedBorder(w, h, FastProjector::Flagged(0.f, false), table);
  for (int y = 0; y < h; ++y) {
    float* row = table->data() + PaddedIndex(w, 0, y);
    const size_t i = size_t(y) * w;
    if (y + 1 < h) {
      // The last pixel's cells[x + 1] is the next row's first: read, never decisive (no
      // step right leaves the image).
      DistanceTableRow(cells + i, cells + i + w, distance + i, w, row);
    } else {
      for (int x = 0; x < w; ++x) row[x] = FastProjector::Flagged(distance[i + x], false);  // no step down
    }
  }
}

// Bit counts of projector masks (std::popcount is a library call on baseline x86-64).
inline int CountProjectors(uint32_t mask) {
  int count = 0;
  for (; mask != 0; mask &= mask - 1) ++count;
  return count;
}
inline bool SeveralProjectors(uint32_t mask) { return (mask & (mask - 1)) != 0; }

// The paper's unnormalised weight 1/d (d >= 1e-3 px keeps it finite at a source's edge).
inline float PaperTerm(float distance) { return 1.0f / std::max(distance, 1e-3f); }

}  // namespace

std::optional<BlendMethod> BlendMethodFromName(const std::string& name) {
  if (name == "paper") return BlendMethod::kPaper;
  if (name == "hard") return BlendMethod::kHard;
  if (name == "edge") return BlendMethod::kEdge;
  if (name == "angle") return BlendMethod::kAngle;
  return std::nullopt;
}

std::string BlendMethodName(BlendMethod method) {
  switch (method) {
    case BlendMethod::kPaper: return "paper";
    case BlendMethod::kHard: return "hard";
    case BlendMethod::kEdge: return "edge";
    case BlendMethod::kAngle: return "angle";
  }
  return "?";
}

std::vector<BlendMethod> AllBlendMethods() {
  return {BlendMethod::kPaper, BlendMethod::kHard, BlendMethod::kEdge, BlendMethod::kAngle};
}

std::string BlendWeightOptions::Check() const {
  if (!(theta_max_deg > 0 && theta_max_deg < 90)) return "theta_max_deg must be in (0, 90)";
  if (!(discontinuity_ratio > 0)) return "discontinuity_ratio must be > 0";
  if (!(visibility_tolerance_px > 0)) return "visibility_tolerance_px must be > 0";
  return "";
}

// Everything the weight function needs, shared by the per-pixel images and by WeightsAt().
struct BlendEvaluator::Impl {
  std::vector<BlendProjector> projectors;
  std::vector<FastProjector> fast;
  BlendWeightOptions options;
  float cos_max = 0.5f;
  // Paper only, kept alive here: FastProjector::lit_depth and d_taps point into them
  // (distance into the result, read only during the call).
  std::vector<std::shared_ptr<const std::vector<float>>> tables;

  // Does q light the point? `view` receives q's view when it is in q's image.
  bool Lights(size_t q, const Vec3f& point, const Vec3f& normal, View* view) const {
    const FastProjector& f = fast[q];
    return f.ViewOf(point, normal, view) && view->cos_theta >= cos_max && f.Lights(*view, f.Tolerance(*view));
  }

  // The weight of every projector at a point, into weights[0 .. num). `known_mask`, if not
  // 0, is the set of projectors that light the point (computed already by the caller).
  void WeightsAt(const Vec3f& point, const Vec3f& normal, uint32_t known_mask, double* weights) const;
};

void BlendEvaluator::Impl::WeightsAt(const Vec3f& point, const Vec3f& normal, uint32_t known_mask,
                                     double* weights) const {
  const size_t num = projectors.size();
  View views[32];
  uint32_t mask = 0;
  for (size_t q = 0; q < num; ++q) {
    weights[q] = 0;
    if (known_mask != 0) {
      if ((known_mask & (1u << q)) && fast[q].ViewOf(point, normal, &views[q])) mask |= 1u << q;
    } else if (Lights(q, point, normal, &views[q])) {
      mask |= 1u << q;
    }
  }
  const int count = CountProjectors(mask);
  if (count == 0) return;
  if (count == 1) {
    weights[std::countr_zero(mask)] = 1.0;
    return;
  }
  double total = 0;
  double best_score = -1;
  size_t best = 0;
  for (size_t q = 0; q < num; ++q) {
    if (!(mask & (1u << q))) continue;
    const View& view = views[q];
    double term = 0;
    switch (options.method) {
      case BlendMethod::kPaper:
        term = PaperTerm(fast[q].DistanceAt(view.px, view.py, view.depth, fast[q].Tolerance(view)));
        break;
      case BlendMethod::kHard: {
        const double score = double(view.cos_theta) / (double(view.depth) * view.depth);
        if (score > best_score) {
          best_score = score;
          best = q;
        }
        break;
      }
      case BlendMethod::kEdge:
        term = std::max(0.0, double(std::min({view.px, fast[q].width - view.px, view.py, fast[q].height - view.py})));
        break;
      case BlendMethod::kAngle:
        term = std::max(0.0, double(view.cos_theta));
        break;
    }
    weights[q] = term;
    total += term;
  }
  if (options.method == BlendMethod::kHard) {
    for (size_t q = 0; q < num; ++q) weights[q] = q == best ? 1.0 : 0.0;
    return;
  }
  for (size_t q = 0; q < num; ++q) {
    if (mask & (1u << q)) weights[q] = total > 0 ? weights[q] / total : 1.0 / count;
  }
}

BlendEvaluator::BlendEvaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BlendEvaluator::BlendEvaluator() = default;
BlendEvaluator::~BlendEvaluator() = default;
BlendEvaluator::BlendEvaluator(BlendEvaluator&&) noexcept = default;
BlendEvaluator& BlendEvaluator::operator=(BlendEvaluator&&) noexcept = default;

uint32_t BlendEvaluator::LitBy(const Vec3d& point, const Vec3d& normal) const {
  const Vec3f x = point.cast<float>(), n = normal.cast<float>();
  uint32_t mask = 0;
  for (size_t q = 0; q < impl_->projectors.size(); ++q) {
    View view;
    if (impl_->Lights(q, x, n, &view)) mask |= 1u << q;
  }
  return mask;
}

std::vector<double> BlendEvaluator::WeightsAt(const Vec3d& point, const Vec3d& normal) const {
  std::vector<double> weights(impl_->projectors.size(), 0.0);
  impl_->WeightsAt(point.cast<float>(), normal.cast<float>(), 0, weights.data());
  return weights;
}

struct BlendWorkspace::Buffers {
  struct PerProjector {
    std::vector<uint32_t> lit_by;  // projectors lighting each pixel's point (0 where unlit)
    std::vector<uint8_t> cells;    // the distance field's graph (ObstacleCell bits)
    // Per row, the span of the pixels lit by several projectors ({0, 0} if none; step 1).
    std::vector<std::pair<int, int>> overlap_spans;
    // Paper only: the padded tables of the bilinear d lookup, FastProjector::lit_depth
    // (written in step 1) and d_taps (step 2), shared with an evaluator that outlives the
    // call.
    std::shared_ptr<std::vector<float>> lit_depth, d_taps;
    ObstacleDistanceWorkspace queues;
  };
  std::vector<PerProjector> projectors;
};

BlendWorkspace::BlendWorkspace() : buffers_(std::make_unique<Buffers>()) {}
BlendWorkspace::~BlendWorkspace() = default;
BlendWorkspace::BlendWorkspace(BlendWorkspace&&) noexcept = default;
BlendWorkspace& BlendWorkspace::operator=(BlendWorkspace&&) noexcept = default;

namespace {

// FastProjector::Project and Tolerance over a run of points, into arrays; `q` by value
// keeps its members out of the stores' way.
SL_VECTOR_CLONES
void ProjectRun(const FastProjector q, float cos_max, const float* __restrict x, const float* __restrict n, size_t count,
                float* __restrict px, float* __restrict py, float* __restrict depth, float* __restrict cos_theta,
                float* __restrict tolerance, uint32_t* __restrict nearest, uint8_t* __restrict decision) {
  for (size_t k = 0; k < count; ++k) {
    const View view = q.Project(x + 3 * k, n + 3 * k);
    px[k] = view.px;
    py[k] = view.py;
    depth[k] = view.depth;
    cos_theta[k] = view.cos_theta;
    const bool candidate = q.Valid(view.px, view.py, view.depth) & (view.cos_theta >= cos_max);
    const float t = q.Tolerance(view);  // computed either way, so that the select has no branch
    tolerance[k] = candidate ? t : -1.0f;
    if (nearest != nullptr) nearest[k] = candidate ? static_cast<uint32_t>(q.NearestPixel(view)) : 0u;
  }
  if (decision == nullptr) return;
  // The shadow-buffer decision at the nearest pixel: loads from q's depth map (8 MB at
  // 1920x1080, beyond L2) along the run's curve through q's image. Prefetching every
  // fourth pixel's line first lets the loads of the whole run overlap (the decision loop
  // alone waits on a few at a time): step 1 of the benchmark's 4 projectors 86 -> 77 ms.
  for (size_t k = 0; k < count; k += 4) __builtin_prefetch(q.depth + nearest[k]);
  for (size_t k = 0; k < count; ++k) {
    const FastProjector::Decision d = FastProjector::Decide(q.depth[nearest[k]] - depth[k], tolerance[k]);
    decision[k] = tolerance[k] >= 0 ? d : FastProjector::kHidden;
  }
}

// A coordinate clamped into [0, max] (NaN to 0), as comparisons: a select on the loaded
// value itself, or std::min / std::max, keeps GCC 12 from vectorising the loops below.
inline float ClampIntoImage(float v, float max) {
  const float v0 = v > 0 ? v : 0.f;
  return v0 < max ? v0 : max;
}

// A run's FastProjector::Taps as arrays (scratch of a caller), for the passes below: the
// table index of the top-left tap and the weights of the right column and the lower row
// (the others are 1 minus them).
struct TapsRun {
  uint32_t* __restrict top;
  float* __restrict right;
  float* __restrict lower;

  SL_INLINE void Set(size_t k, const FastProjector::Taps& t) const {
    top[k] = t.top;
    right[k] = t.right;
    lower[k] = t.lower;
  }
  SL_INLINE FastProjector::Taps operator[](size_t k) const {
    return FastProjector::Taps{top[k], 1 - right[k], right[k], 1 - lower[k], lower[k]};
  }
};

// The taps of pixel (px, py) of a w x h projector, clamped into its image: a non-candidate
// view's pixel may lie anywhere (or be NaN), a candidate's is unchanged, so that every index
// of a lookup is valid.
SL_INLINE FastProjector::Taps ClampedTaps(int w, int h, float px, float py) {
  const float x_max = std::nextafter(float(w), 0.f), y_max = std::nextafter(float(h), 0.f);
  return FastProjector::TapsAt(w + 2, ClampIntoImage(px, x_max), ClampIntoImage(py, y_max));
}

// The surface part of PaperTerm(q.DistanceAt(...)) over a run of taps into q's d table
// (row stride `stride`), into term: FastProjector::SurfaceBilinear's term, flagged where
// the table flags the block (the caller then takes the depth-tested path). Vectorised like
// ProjectRun. The table lies beyond L2 and its lines are prefetched first, as in ProjectRun
// (the benchmark's step 3: 98 -> 85 ms). The inline helpers here are called by vectorised
// clones, and vectorise there.
SL_INLINE void SurfaceTermRun(int stride, const float* __restrict d_taps, const TapsRun& taps, size_t count,
                              float* __restrict term) {
  for (size_t k = 0; k < count; k += 4) {
    __builtin_prefetch(d_taps + taps.top[k]);
    __builtin_prefetch(d_taps + taps.top[k] + stride);
  }
  for (size_t k = 0; k < count; ++k) {
    const float d = FastProjector::SurfaceBilinear(stride, d_taps, taps[k]);
    term[k] = FastProjector::CopyFlag(PaperTerm(FastProjector::Unflagged(d)), d);
  }
}

// PaperTerm(q.DistanceAt(...)) over a run of views (RowViews' arrays) of projector q, into
// term, where q lights the pixel (mask[k] & bit); the other entries get a meaningless
// value. The surface part by SurfaceTermRun; the depth-tested part, where the table flags
// it (about 3 % of the lookups in the benchmark's rig), in a second, scalar pass.
SL_VECTOR_CLONES
void PaperTermRun(const FastProjector q, const float* __restrict px, const float* __restrict py,
                  const float* __restrict depth, const float* __restrict tolerance, size_t count,
                  const uint32_t* __restrict mask, uint32_t bit, float* __restrict term, TapsRun taps) {
  const int stride = q.w + 2;
  for (size_t k = 0; k < count; ++k) taps.Set(k, ClampedTaps(q.w, q.h, px[k], py[k]));
  SurfaceTermRun(stride, q.d_taps, taps, count, term);
  for (size_t k = 0; k < count; ++k) {
    if (!FastProjector::IsFlagged(term[k]) || !(mask[k] & bit)) continue;
    term[k] = PaperTerm(FastProjector::DepthTestedBilinear(stride, q.d_taps, q.lit_depth, taps[k], depth[k], tolerance[k]));
  }
}

// Where projector q sees the pixels of a row of projector p, both undistorted, from their
// depths alone: pixel centre u of row v at depth z (on p's ray through the centre, as
// Coverage defines the point) has q's homogeneous image coordinates (x z_q, y z_q, z_q) =
// z (base + u step) + offset. In double: K_q R_q R_p^T K_p^-1 and K_q (R_q c_p + t_q).
struct DepthsToImage {
  Mat3d image_from_ray;   // q's image from p's pixel ray (u, v, 1) scaled to z = 1
  Vec3d image_of_centre;  // q's image of p's centre
  DepthsToImage(const BlendProjector& p, const BlendProjector& q) {
    const Mat3d q_rotation = q.proj_from_world.RotationMatrix();
    image_from_ray = q.camera.K() * q_rotation * p.proj_from_world.RotationMatrix().transpose() * p.camera.K().inverse();
    image_of_centre = q.camera.K() * (q_rotation * p.proj_from_world.InverseOrigin() + q.proj_from_world.translation);
  }
};
struct RowFromDepths {
  float base[3], step[3], offset[3];
  RowFromDepths(const DepthsToImage& m, int y) {
    const Vec3d b = m.image_from_ray * Vec3d(0, y + 0.5, 1), s = m.image_from_ray.col(0);
    for (int k = 0; k < 3; ++k) {
      base[k] = float(b[k]);
      step[k] = float(s[k]);
      offset[k] = float(m.image_of_centre[k]);
    }
  }
};

// PaperTermRun for a run of pixels [x0, x0 + count) of one row of projector p and an
// undistorted q (p undistorted too), straight from the coverage: the taps of the surface
// part from the pixels' depths (RowFromDepths, which reads 4 bytes per pixel rather than
// the point's 12: step 3 72 -> 69 ms in the benchmark); the depth-tested part, where the
// table flags the lookup, from the points and normals through FastProjector::Project.
SL_VECTOR_CLONES
void DepthsPaperTermRun(const FastProjector q, const RowFromDepths m, int x0, const float* __restrict depth,
                        const float* __restrict x, const float* __restrict n, size_t count,
                        const uint32_t* __restrict mask, uint32_t bit, float* __restrict term, TapsRun taps) {
  const int stride = q.w + 2;
  for (size_t k = 0; k < count; ++k) {
    const float u = float(x0 + int(k)) + 0.5f, z = depth[k];
    const float xz = z * (m.base[0] + u * m.step[0]) + m.offset[0];
    const float yz = z * (m.base[1] + u * m.step[1]) + m.offset[1];
    const float inv_z = 1.0f / (z * (m.base[2] + u * m.step[2]) + m.offset[2]);
    taps.Set(k, ClampedTaps(q.w, q.h, xz * inv_z, yz * inv_z));
  }
  SurfaceTermRun(stride, q.d_taps, taps, count, term);
  for (size_t k = 0; k < count; ++k) {
    if (!FastProjector::IsFlagged(term[k]) || !(mask[k] & bit)) continue;
    const View view = q.Project(x + 3 * k, n + 3 * k);
    term[k] = PaperTerm(FastProjector::DepthTestedBilinear(stride, q.d_taps, q.lit_depth, taps[k], view.depth,
                                                           q.Tolerance(view)));
  }
}

// The views in projector q of a run of coverage pixels, as arrays: the batched form of
// FastProjector::ViewOf, whose arithmetic it shares. Entry k is a *candidate* (in q's
// image, in front of q, within theta_max) exactly where tolerance[k] >= 0, which then holds
// the shadow-buffer tolerance.
struct RowViews {
  std::vector<float> px, py, depth, cos_theta, tolerance;
  std::vector<uint32_t> nearest;
  std::vector<uint8_t> decision;  // FastProjector::Decision, when computed

  void Compute(const FastProjector& q, float cos_max, const Vec3f* points, const Vec3f* normals, int count,
               bool with_decisions = false) {
    if (int(px.size()) < count) {
      for (auto* v : {&px, &py, &depth, &cos_theta, &tolerance}) v->resize(count);
      nearest.resize(count);
      decision.resize(count);
    }
    ProjectRun(q, cos_max, points->data(), normals->data(), size_t(count), px.data(), py.data(), depth.data(),
               cos_theta.data(), tolerance.data(), with_decisions ? nearest.data() : nullptr,
               with_decisions && !q.distorted ? decision.data() : nullptr);
    if (q.distorted) {
      const float* x = points->data();
      for (int k = 0; k < count; ++k) {
        const bool candidate = depth[k] > 0 && q.DistortedPixel(x + 3 * k, &px[k], &py[k]) && q.Valid(px[k], py[k], depth[k]) &&
                               cos_theta[k] >= cos_max;
        tolerance[k] = candidate ? q.Tolerance(ViewAt(k)) : -1.0f;
        if (with_decisions) {
          decision[k] = candidate ? FastProjector::Decide(q.depth[q.NearestPixel(ViewAt(k))] - depth[k], tolerance[k])
                                  : FastProjector::kHidden;
        }
      }
    }
  }
  // q lights the point of entry k (the shadow-buffer test of FastProjector::Lights, from the
  // decisions).
  bool Lights(const FastProjector& q, int k) const {
    return decision[k] == FastProjector::kVisible || (decision[k] == FastProjector::kVote && q.Vote(ViewAt(k), tolerance[k]));
  }
  View ViewAt(int k) const { return View{px[k], py[k], depth[k], cos_theta[k]}; }
};

// The first and one-past-last index in [begin, end) where pred holds ({0, 0} if nowhere).
template <typename Pred>
std::pair<int, int> Span(int begin, int end, Pred&& pred) {
  while (begin < end && !pred(begin)) ++begin;
  if (begin == end) return {0, 0};
  while (!pred(end - 1)) --end;
  return {begin, end};
}

// The smallest span holding spans a and b (either may be empty).
std::pair<int, int> SpanUnion(std::pair<int, int> a, std::pair<int, int> b) {
  if (a.first >= a.second) return b;
  if (b.first >= b.second) return a;
  return {std::min(a.first, b.first), std::max(a.second, b.second)};
}

// Whether neighbouring pixels a + k and b + k (k < count) lie on one surface: both lit, the
// same object, and surface points no further apart than sqrt(ratio_squared) x their smaller
// depth (else a depth discontinuity separates them). Symmetric in a and b. The arrays are
// the coverage's, offset to a and b; vectorised like ProjectRun.
SL_VECTOR_CLONES
void ContinuityRun(const uint8_t* __restrict lit_a, const uint8_t* __restrict lit_b, const int* __restrict object_a,
                   const int* __restrict object_b, const float* __restrict depth_a, const float* __restrict depth_b,
                   const float* __restrict point_a, const float* __restrict point_b, size_t count, float ratio_squared,
                   uint8_t* __restrict continuous) {
  for (size_t k = 0; k < count; ++k) {
    const float dx = point_a[3 * k] - point_b[3 * k], dy = point_a[3 * k + 1] - point_b[3 * k + 1],
                dz = point_a[3 * k + 2] - point_b[3 * k + 2];
    const float d = depth_a[k] < depth_b[k] ? depth_a[k] : depth_b[k];
    continuous[k] = (lit_a[k] != 0) & (lit_b[k] != 0) & (object_a[k] == object_b[k]) &
                    (dx * dx + dy * dy + dz * dz <= ratio_squared * d * d);
  }
}

// Projector `bit` added to the masks and counts of a run's pixels where its decision says
// visible; whether any decision is a vote (which the caller then takes).
SL_VECTOR_CLONES
bool AddVisible(const uint8_t* __restrict decision, size_t count, uint32_t bit, uint32_t* __restrict mask,
                uint8_t* __restrict n) {
  uint8_t votes = 0;
  for (size_t k = 0; k < count; ++k) {
    const uint8_t visible = decision[k] == FastProjector::kVisible;
    mask[k] |= bit & (0u - visible);
    n[k] += visible;
    votes |= decision[k] == FastProjector::kVote;
  }
  return votes != 0;
}

// The per-pixel outputs of step 1 for row y, pixels [lo, hi), from the row passes: the
// graph's cells, the discontinuity image, lit_by, overlap counts and (if not null)
// lit_depth. right[x + 1] is the step right of pixel x; lit_row points at the row's lit
// flags (the rows above and below are read only where they exist), lit_padded at a copy
// with a 0 on either side (lit_padded[x + 1] = lit_row[x]), so that no load is conditional.
SL_VECTOR_CLONES
void AssembleRow(int w, int y, int h, int lo, int hi, uint32_t own, const uint8_t* __restrict lit_row,
                 const uint8_t* __restrict lit_padded,
                 const uint8_t* __restrict right, const uint8_t* __restrict down, const uint8_t* __restrict up,
                 const uint32_t* __restrict lights, const uint8_t* __restrict lights_count,
                 const float* __restrict depth_row, uint8_t* __restrict discontinuity, uint32_t* __restrict lit_by,
                 uint8_t* __restrict count, uint8_t* __restrict cells, float* __restrict lit_depth) {
  const bool has_up = y > 0, has_down = y + 1 < h;
  const uint8_t vertical_inside = uint8_t((has_down ? kStepDown : 0) | (has_up ? kStepUp : 0));
  const uint8_t* lit_above = has_up ? lit_row - w : lit_row;
  const uint8_t* lit_below = has_down ? lit_row + w : lit_row;
  const uint8_t above_mask = has_up ? 0xff : 0, below_mask = has_down ? 0xff : 0;
  // Arithmetic instead of selects, so that GCC if-converts and vectorises the loop.
  for (int x = lo; x < hi; ++x) {
    const uint8_t is_lit = lit_row[x] != 0;
    const uint8_t lit_mask = uint8_t(-is_lit);
    const uint8_t steps = uint8_t((right[x + 1] != 0) * kStepRight | (right[x] != 0) * kStepLeft |
                                  (down[x] != 0) * kStepDown | (up[x] != 0) * kStepUp);
    const uint8_t inside = uint8_t(vertical_inside | (x + 1 < w) * kStepRight | (x > 0) * kStepLeft);
    // An unlit pixel is a discontinuity where it borders a lit one.
    const uint8_t borders_lit =
        (lit_padded[x + 2] | lit_padded[x] | (lit_below[x] & below_mask) | (lit_above[x] & above_mask)) != 0;
    discontinuity[x] = uint8_t((is_lit & (steps != inside)) | ((1 - is_lit) & borders_lit));
    lit_by[x] = lights[x] & (0u - is_lit);
    count[x] = lights_count[x] & lit_mask;
    cells[x] = uint8_t((steps | (lights[x] == own) * kSourceCell) & lit_mask);
  }
  if (lit_depth == nullptr) return;
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  for (int x = lo; x < hi; ++x) lit_depth[x] = lit_row[x] ? depth_row[x] : kInfinity;
}

// Step 1 for projector p: which projectors light each lit pixel's point (shadow-buffer test
// in every other projector), its overlap count, the distance field's graph (steps between
// lit neighbours on one surface; sources: lit by p alone) and the discontinuity image.
// Row by row, in passes over arrays that vectorise.
void VisibilityAndGraph(const BlendEvaluator::Impl& f, size_t p, const BlendWeightOptions& options,
                        BlendWorkspace::Buffers::PerProjector* buf, ProjectorBlend* out) {
  const Coverage& c = *f.projectors[p].coverage;
  const int w = c.width, h = c.height;
  const size_t num = f.projectors.size();
  const uint32_t own = 1u << p;
  const float ratio_squared = static_cast<float>(options.discontinuity_ratio * options.discontinuity_ratio);
  const uint8_t* lit = c.lit.data();
  const float* depth = c.depth.data();
  uint32_t* lit_by = buf->lit_by.data();
  uint8_t* cells = buf->cells.data();
  uint8_t* count = out->overlap_count.data();
  uint8_t* discontinuity = out->discontinuity.data();
  std::pair<int, int>* overlap_spans = buf->overlap_spans.data();
  // Paper only: row y of the padded lit-depth table.
  float* lit_depth_table = options.method == BlendMethod::kPaper ? buf->lit_depth->data() : nullptr;
  auto lit_depth_row = [&](int y) { return lit_depth_table + PaddedIndex(w, 0, y); };
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  // continuous[x] for pixels (x, y) and (x + dx, y + dy), x in [begin, end).
  auto continuity = [&](int y, int begin, int end, int dx, int dy, uint8_t* continuous) {
    const size_t a = size_t(y) * w + begin, b = size_t(y + dy) * w + begin + dx;
    ContinuityRun(lit + a, lit + b, c.object_id.data() + a, c.object_id.data() + b, depth + a, depth + b,
                  c.point_in_world[a].data(), c.point_in_world[b].data(), size_t(end - begin), ratio_squared,
                  continuous + begin);
  };
  // The lit span of every row, read for the row and its neighbours.
  std::vector<std::pair<int, int>> lit_spans(h);
  for (int y = 0; y < h; ++y) lit_spans[y] = Span(0, w, [&](int x) { return lit[size_t(y) * w + x] != 0; });
  ParallelFor(size_t(h), options.num_threads, [&](size_t row_begin, size_t row_end) {
    std::vector<RowViews> views(num);
    // Per pixel of the row: whether the step right / down / up stays on one surface
    // (right[x + 1] for pixel x, so that right[x] is the step left), the projectors lighting
    // it and their count. Entries outside the current row's range may hold stale values;
    // they are only read where the pixel is unlit, and masked.
    std::vector<uint8_t> right(w + 1, 0), down(w, 0), up(w, 0), lights_count(w, 0);
    std::vector<uint32_t> lights(w, 0);
    std::vector<uint8_t> lit_padded(w + 2, 0);
    for (int y = int(row_begin); y < int(row_end); ++y) {
      const size_t row = size_t(y) * w;
      const auto [x_begin, x_end] = lit_spans[y];
      // Outside the lit spans of this row and its neighbours, nothing is lit nor borders a
      // lit pixel. (The next row's lit pixels lie inside this range, so `down` covers them
      // when it becomes `up`.)
      std::pair<int, int> range = lit_spans[y];
      if (y > 0) range = SpanUnion(range, lit_spans[y - 1]);
      if (y + 1 < h) range = SpanUnion(range, lit_spans[y + 1]);
      auto [lo, hi] = range;
      overlap_spans[y] = {0, 0};
      if (lo < hi) {
        lo = std::max(0, lo - 1);
        hi = std::min(w, hi + 1);
      }
      for (const auto& [b, e] : {std::pair<int, int>{0, lo}, std::pair<int, int>{hi, w}}) {
        if (b >= e) continue;
        std::fill(lit_by + row + b, lit_by + row + e, 0u);
        std::fill(cells + row + b, cells + row + e, uint8_t(0));
        std::fill(count + row + b, count + row + e, uint8_t(0));
        std::fill(discontinuity + row + b, discontinuity + row + e, uint8_t(0));
        if (lit_depth_table != nullptr) std::fill(lit_depth_row(y) + b, lit_depth_row(y) + e, kInfinity);
      }
      if (lo == hi) continue;

      // The projectors lighting each lit pixel's point: p itself, and the others whose
      // shadow-buffer test passes.
      std::fill(lights.begin() + x_begin, lights.begin() + x_end, own);
      std::fill(lights_count.begin() + x_begin, lights_count.begin() + x_end, uint8_t(1));
      for (size_t q = 0; q < num; ++q) {
        if (q == p || x_begin == x_end) continue;
        RowViews& v = views[q];
        v.Compute(f.fast[q], f.cos_max, &c.point_in_world[row + x_begin], &c.normal_in_world[row + x_begin],
                  x_end - x_begin, true);
        const uint32_t bit = 1u << q;
        const int run = x_end - x_begin;
        const uint8_t* decision = v.decision.data();
        uint32_t* mask = lights.data() + x_begin;
        uint8_t* n = lights_count.data() + x_begin;
        if (!AddVisible(decision, size_t(run), bit, mask, n)) continue;
        // Where the nearest pixel is inconclusive, its bilinear neighbours vote (rare).
        for (int k = 0; k < run; ++k) {
          if (decision[k] == FastProjector::kVote && v.Lights(f.fast[q], k)) {
            mask[k] |= bit;
            ++n[k];
          }
        }
      }

      // The graph's steps: right and down tested here; left is the step right of the pixel
      // before, up the previous row's down (tested again on a chunk's first row, whose
      // previous row another thread handles).
      const int right_end = std::min(hi, w - 1);
      if (lo < right_end) continuity(y, lo, right_end, 1, 0, right.data() + 1);
      right[0] = 0;
      if (hi == w) right[w] = 0;
      if (y + 1 < h) {
        continuity(y, lo, hi, 0, 1, down.data());
      } else {
        std::fill(down.begin() + lo, down.begin() + hi, uint8_t(0));
      }
      if (y == int(row_begin)) {
        if (y > 0) {
          continuity(y, lo, hi, 0, -1, up.data());
        } else {
          std::fill(up.begin() + lo, up.begin() + hi, uint8_t(0));
        }
      }

      std::copy(lit + row + lo, lit + row + hi, lit_padded.begin() + lo + 1);
      lit_padded[lo] = lo > 0 ? lit[row + lo - 1] : 0;
      lit_padded[hi + 1] = hi < w ? lit[row + hi] : 0;
      AssembleRow(w, y, h, lo, hi, own, lit + row, lit_padded.data(), right.data(), down.data(), up.data(), lights.data(),
                  lights_count.data(), depth + row, discontinuity + row, lit_by + row, count + row, cells + row,
                  lit_depth_table != nullptr ? lit_depth_row(y) : nullptr);
      // The pixels lit by several projectors, within the lit span.
      overlap_spans[y] = Span(x_begin, x_end, [&](int x) { return SeveralProjectors(lit_by[row + x]); });
      std::swap(up, down);
    }
  });
}

// The weight changes between 4-neighbour lit pixels that paths may cross (an open step) in
// or next to an overlap (elsewhere both weights are 1): their maximum, and a histogram of
// 2^12 bins over [0, 1] for the 99th percentile (the upper edge of the bin that holds it:
// at most 2^-12 above the exact value; the table stays in L1).
class ChangeHistogram {
 public:
  static constexpr int kBins = 1 << 12;
  // Two copies of the bins, for even and odd pixels, summed in Finish: neighbouring
  // changes are alike and fall into one bin, whose increments would otherwise wait on each
  // other.
  ChangeHistogram() : bins_(2 * kBins, 0) {}

  void Add(float change, size_t copy) {
    max_ = std::max(max_, change);
    ++bins_[copy * kBins + size_t(std::min(kBins - 1, static_cast<int>(change * float(kBins))))];
    ++total_;
  }
  void Merge(const ChangeHistogram& other) {
    max_ = std::max(max_, other.max_);
    for (size_t k = 0; k < bins_.size(); ++k) bins_[k] += other.bins_[k];
    total_ += other.total_;
  }
  // Pairs of pixels i and i + 1 for i in [row + begin, row + end) (step right), or i and
  // i + w (step down), of one projector's images.
  void AddPairs(const float* weight, const uint32_t* lit_by, const uint8_t* cells, size_t row, int begin, int end,
                size_t offset, uint8_t step) {
    for (size_t i = row + begin; i < row + size_t(end); ++i) {
      if ((cells[i] & step) && (SeveralProjectors(lit_by[i]) || SeveralProjectors(lit_by[i + offset]))) {
        Add(std::abs(weight[i] - weight[i + offset]), i & 1);
      }
    }
  }
  void Finish(BlendStats* stats) const {
    stats->max_neighbour_change = max_;
    stats->p99_neighbour_change = 0;
    if (total_ == 0) return;
    const size_t k = std::min(total_ - 1, size_t(0.99 * double(total_)));
    size_t below = 0;
    int bin = 0;
    while (below + bins_[bin] + bins_[kBins + bin] <= k) {
      below += bins_[bin] + bins_[kBins + bin];
      ++bin;
    }
    stats->p99_neighbour_change = std::min<double>(max_, double(bin + 1) / kBins);
  }

 private:
  std::vector<uint32_t> bins_;
  float max_ = 0;
  size_t total_ = 0;
};

// The row loops of step 3, as functions so that their restrict qualifiers hold and GCC
// vectorises them: weights 1 where lit and 0 elsewhere; each pixel's own term 1/d_p, also
// the start of its total; the terms of a projector `bit` added where it lights; own / total
// where several projectors light.
SL_VECTOR_CLONES
void LitOrNot(const uint32_t* __restrict mask, size_t count, float* __restrict weight) {
  for (size_t k = 0; k < count; ++k) weight[k] = mask[k] == 0 ? 0.f : 1.f;
}
SL_VECTOR_CLONES
void OwnTerms(const float* __restrict distance, size_t count, float* __restrict own, float* __restrict total) {
  for (size_t k = 0; k < count; ++k) total[k] = own[k] = PaperTerm(distance[k]);
}
SL_VECTOR_CLONES
void AddTerms(const uint32_t* __restrict mask, uint32_t bit, const float* __restrict term, size_t count,
              float* __restrict total) {
  for (size_t k = 0; k < count; ++k) total[k] += (mask[k] & bit) ? term[k] : 0.f;
}
SL_VECTOR_CLONES
void Normalise(const uint32_t* __restrict mask, const float* __restrict own, const float* __restrict total, size_t count,
               float* __restrict weight) {
  for (size_t k = 0; k < count; ++k) {
    if (SeveralProjectors(mask[k])) weight[k] = own[k] / total[k];
  }
}

// Step 3 for projector p: each pixel's weight is the weight function at its surface point,
// so the weights of the pixels that light one point come from one computation. For the
// paper's method the pixel's own d_p is read directly (the function's bilinear lookup at
// the pixel's own centre), the other projectors' through their views. The neighbour
// changes of the finished rows go into `changes` while they are in cache.
void PixelWeights(const BlendEvaluator::Impl& f, size_t p, const BlendWorkspace::Buffers::PerProjector& buf,
                  int num_threads, ImageF* weight_image, ChangeHistogram* changes) {
  const Coverage& c = *f.projectors[p].coverage;
  const int w = c.width, h = c.height;
  const size_t num = f.projectors.size();
  float* weight = weight_image->data();
  const uint32_t* lit_by = buf.lit_by.data();
  const uint8_t* cells = buf.cells.data();
  const float* own_distance = f.fast[p].distance;
  std::mutex mutex;
  std::vector<int> chunk_last_rows;  // their steps down are added after all rows are done
  const bool p_distorted = f.fast[p].distorted;
  std::vector<DepthsToImage> to_image;  // for DepthsPaperTermRun
  for (size_t q = 0; q < num; ++q) to_image.emplace_back(f.projectors[p], f.projectors[q]);
  ParallelFor(size_t(h), num_threads, [&](size_t row_begin, size_t row_end) {
    std::vector<RowViews> views(num);
    std::vector<float> own(w), total(w), term(w), tap_right(w), tap_lower(w);
    std::vector<uint32_t> tap_top(w);
    const TapsRun taps{tap_top.data(), tap_right.data(), tap_lower.data()};
    ChangeHistogram chunk_changes;
    std::pair<int, int> previous_span{0, 0};
    for (int y = int(row_begin); y < int(row_end); ++y) {
      const size_t row = size_t(y) * w;
      const uint32_t* mask = lit_by + row;
      const auto [x_begin, x_end] = buf.overlap_spans[y];
      LitOrNot(mask, size_t(w), weight + row);
      if (x_begin < x_end && f.options.method != BlendMethod::kPaper) {
        for (int x = x_begin; x < x_end; ++x) {
          if (!SeveralProjectors(mask[x])) continue;
          double weights[32];
          f.WeightsAt(c.point_in_world[row + x], c.normal_in_world[row + x], mask[x], weights);
          weight[row + x] = static_cast<float>(weights[p]);
        }
      } else if (x_begin < x_end) {
        OwnTerms(own_distance + row + x_begin, size_t(x_end - x_begin), own.data() + x_begin, total.data() + x_begin);
        for (size_t q = 0; q < num; ++q) {
          if (q == p) continue;
          const FastProjector& fq = f.fast[q];
          const uint32_t bit = 1u << q;
          // The run of pixels q lights in this row.
          int q_begin = x_begin, q_end = x_end;
          while (q_begin < q_end && !(mask[q_begin] & bit)) ++q_begin;
          while (q_end > q_begin && !(mask[q_end - 1] & bit)) --q_end;
          if (q_begin == q_end) continue;
          const int run = q_end - q_begin;
          const Vec3f* points = &c.point_in_world[row + q_begin];
          const Vec3f* normals = &c.normal_in_world[row + q_begin];
          if (fq.distorted || p_distorted) {
            RowViews& v = views[q];
            v.Compute(fq, f.cos_max, points, normals, run);
            PaperTermRun(fq, v.px.data(), v.py.data(), v.depth.data(), v.tolerance.data(), size_t(run), mask + q_begin,
                         bit, term.data(), taps);
          } else {
            DepthsPaperTermRun(fq, RowFromDepths(to_image[q], y), q_begin, c.depth.data() + row + q_begin, points->data(),
                               normals->data(), size_t(run), mask + q_begin, bit, term.data(), taps);
          }
          // Where q's bit is set, q lights the point and its term counts.
          AddTerms(mask + q_begin, bit, term.data(), size_t(run), total.data() + q_begin);
        }
        Normalise(mask + x_begin, own.data() + x_begin, total.data() + x_begin, size_t(x_end - x_begin),
                  weight + row + x_begin);
      }
      // Steps right within this row, and down from the previous one, touching an overlap.
      if (x_begin < x_end) {
        chunk_changes.AddPairs(weight, lit_by, cells, row, std::max(0, x_begin - 1), std::min(x_end, w - 1), 1,
                               kStepRight);
      }
      if (y > int(row_begin)) {
        const auto [b, e] = SpanUnion(previous_span, {x_begin, x_end});
        if (b < e) chunk_changes.AddPairs(weight, lit_by, cells, row - w, b, e, size_t(w), kStepDown);
      }
      previous_span = {x_begin, x_end};
    }
    std::lock_guard<std::mutex> lock(mutex);
    changes->Merge(chunk_changes);
    if (int(row_end) < h) chunk_last_rows.push_back(int(row_end) - 1);
  });
  for (const int y : chunk_last_rows) {
    const auto [b, e] = SpanUnion(buf.overlap_spans[y], buf.overlap_spans[y + 1]);
    if (b < e) changes->AddPairs(weight, lit_by, cells, size_t(y) * w, b, e, size_t(w), kStepDown);
  }
}

// Gives `image` the shape width x height x 1, keeping its memory if it has that shape.
template <typename T>
void Reshape(int width, int height, Image<T>* image) {
  if (image->width() != width || image->height() != height || image->channels() != 1) *image = Image<T>(width, height, 1);
}

}  // namespace

BlendResult ComputeBlendWeights(const std::vector<BlendProjector>& projectors, const BlendWeightOptions& options,
                                BlendEvaluator* evaluator, BlendWorkspace* workspace) {
  BlendResult result;
  ComputeBlendWeightsInto(projectors, options, &result, evaluator, workspace);
  return result;
}

void ComputeBlendWeightsInto(const std::vector<BlendProjector>& projectors, const BlendWeightOptions& options,
                             BlendResult* result, BlendEvaluator* evaluator_out, BlendWorkspace* workspace) {
  const std::string problem = options.Check();
  SL_CHECK_MSG(problem.empty(), "invalid BlendWeightOptions: {}", problem);
  SL_CHECK_LE(projectors.size(), 32u);
  SL_CHECK(result != nullptr);
  Timer timer;
  const size_t num = projectors.size();
  for (const BlendProjector& p : projectors) {
    SL_CHECK(p.coverage != nullptr);
    SL_CHECK(p.coverage->width == p.camera.width && p.coverage->height == p.camera.height);
  }
  BlendWorkspace local_workspace;
  BlendWorkspace::Buffers& ws = *(workspace != nullptr ? workspace : &local_workspace)->buffers_;
  ws.projectors.resize(num);

  auto impl = std::make_unique<BlendEvaluator::Impl>();
  impl->projectors = projectors;
  for (const BlendProjector& p : impl->projectors) impl->fast.emplace_back(p, options.visibility_tolerance_px);
  impl->options = options;
  impl->cos_max = static_cast<float>(std::cos(options.theta_max_deg * M_PI / 180.0));

  result->projectors.resize(num);
  result->stats = BlendStats();

  BlendStats& stats = result->stats;
  // Step 1: cross-projector visibility, overlap counts, depth discontinuities.
  Timer step_timer;
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    const size_t n = size_t(c.width) * c.height;
    ProjectorBlend& out = result->projectors[p];
    Reshape(c.width, c.height, &out.overlap_count);
    Reshape(c.width, c.height, &out.discontinuity);
    BlendWorkspace::Buffers::PerProjector& buf = ws.projectors[p];
    buf.lit_by.resize(n);
    buf.cells.resize(n);
    buf.overlap_spans.resize(size_t(c.height));
    if (options.method == BlendMethod::kPaper) {
      // A fresh table where a kept evaluator still reads the previous one; its border +inf.
      if (!(buf.lit_depth && buf.lit_depth.use_count() == 1)) buf.lit_depth = std::make_shared<std::vector<float>>();
      PaddedBorder(c.width, c.height, std::numeric_limits<float>::infinity(), buf.lit_depth.get());
      impl->fast[p].lit_depth = buf.lit_depth->data();
      impl->tables.push_back(buf.lit_depth);
    }
    VisibilityAndGraph(*impl, p, options, &buf, &out);
  }

  stats.visibility_seconds = step_timer.ElapsedSeconds();

  // Step 2 (paper): distance to the nearest pixel lit by p alone, without crossing
  // discontinuities.
  step_timer.Restart();
  for (size_t p = 0; p < num; ++p) {
    std::shared_ptr<ImageF>& distance = result->projectors[p].distance;
    if (options.method != BlendMethod::kPaper) {
      distance.reset();
      continue;
    }
    const Coverage& c = *projectors[p].coverage;
    if (!(distance && distance.use_count() == 1 && distance->width() == c.width && distance->height() == c.height)) {
      distance = std::make_shared<ImageF>(c.width, c.height, 1);
    }
    impl->fast[p].distance = distance->data();
    // A fresh table where a kept evaluator still reads the previous one.
    std::shared_ptr<std::vector<float>>& d_taps = ws.projectors[p].d_taps;
    if (!(d_taps && d_taps.use_count() == 1)) d_taps = std::make_shared<std::vector<float>>();
    impl->tables.push_back(d_taps);
  }
  if (options.method == BlendMethod::kPaper) {
    const int threads = std::min<int>(options.num_threads > 0 ? options.num_threads : DefaultThreadCount(), int(num));
    ParallelFor(num, threads, [&](size_t begin, size_t end) {
      for (size_t p = begin; p < end; ++p) {
        const Coverage& c = *projectors[p].coverage;
        ComputeObstacleDistance(c.width, c.height, ws.projectors[p].cells.data(), result->projectors[p].distance->data(),
                                &ws.projectors[p].queues);
        DistanceTable(c.width, c.height, ws.projectors[p].cells.data(), impl->fast[p].distance, ws.projectors[p].d_taps.get());
        impl->fast[p].d_taps = ws.projectors[p].d_taps->data();
      }
    });
  }

  stats.distance_seconds = step_timer.ElapsedSeconds();

  // Step 3: the weights, and their smoothness within each framebuffer.
  step_timer.Restart();
  ChangeHistogram changes;
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    Reshape(c.width, c.height, &result->projectors[p].weight);
    PixelWeights(*impl, p, ws.projectors[p], options.num_threads, &result->projectors[p].weight, &changes);
  }
  changes.Finish(&stats);
  stats.weights_seconds = step_timer.ElapsedSeconds();
  stats.seconds = timer.ElapsedSeconds();
  if (evaluator_out == nullptr) return;
  // The evaluator keeps the tables; the result's arrays may change after this.
  for (FastProjector& f : impl->fast) f.distance = nullptr;
  *evaluator_out = BlendEvaluator(std::move(impl));
}

void WriteWeightImages(const std::string& dir, const std::vector<std::string>& names,
                       const BlendResult& result) {
  SL_CHECK_EQ(names.size(), result.projectors.size());
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError(dir, "cannot create directory: " + ec.message());
  for (size_t p = 0; p < names.size(); ++p) {
    const ImageF& weight = result.projectors[p].weight;
    WriteExr((std::filesystem::path(dir) / ("weight_" + names[p] + ".exr")).string(), weight);
    Image16 png(weight.width(), weight.height(), 1);
    for (size_t i = 0; i < png.values().size(); ++i) {
      png.values()[i] = static_cast<uint16_t>(std::lround(std::clamp(weight.values()[i], 0.f, 1.f) * 65535.0));
    }
    WritePng((std::filesystem::path(dir) / ("weight_" + names[p] + ".png")).string(), png);
  }
}

}  // namespace shaderlamps
