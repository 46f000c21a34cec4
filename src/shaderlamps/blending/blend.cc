#include "shaderlamps/blending/blend.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "shaderlamps/blending/distance_field.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/parallel.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/image/image_io.h"

namespace shaderlamps {
namespace {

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
  float r[9];       // proj_from_world rotation, row-major
  float t[3];       // proj_from_world translation
  float centre[3];  // projector centre in the world
  float fx, fy, skew, cx, cy;
  float width, height;
  int w, h;
  const PinholeCamera* camera;     // for lens distortion
  const Rigid3d* proj_from_world;  // likewise
  bool distorted;
  float tolerance_scale;  // visibility_tolerance_px / fx
  const float* depth;
  const uint8_t* lit;
  const float* distance = nullptr;  // paper only, set once computed

  FastProjector(const BlendProjector& p, double visibility_tolerance_px)
      : camera(&p.camera), proj_from_world(&p.proj_from_world), distorted(!p.camera.distortion.IsZero()) {
    const Mat3d rotation = p.proj_from_world.RotationMatrix();
    const Vec3d c = p.proj_from_world.InverseOrigin();
    for (int k = 0; k < 9; ++k) r[k] = float(rotation(k / 3, k % 3));
    for (int k = 0; k < 3; ++k) {
      t[k] = float(p.proj_from_world.translation[k]);
      centre[k] = float(c[k]);
    }
    fx = float(p.camera.fx);
    fy = float(p.camera.fy);
    skew = float(p.camera.skew);
    cx = float(p.camera.cx);
    cy = float(p.camera.cy);
    w = p.camera.width;
    h = p.camera.height;
    width = float(w);
    height = float(h);
    tolerance_scale = float(visibility_tolerance_px / p.camera.fx);
    depth = p.coverage->depth.data();
    lit = p.coverage->lit.data();
  }

  // The view of world point x (normal n) without any test: the arithmetic shared by ViewOf
  // and ProjectRun (branch-free, so that loops over it vectorise; results are meaningless
  // where Valid() fails). Lens distortion is applied by the callers.
  View Project(const float* x, const float* n) const {
    const float X = r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + t[0];
    const float Y = r[3] * x[0] + r[4] * x[1] + r[5] * x[2] + t[1];
    const float Z = r[6] * x[0] + r[7] * x[1] + r[8] * x[2] + t[2];
    const float inv_z = 1.0f / Z, u = X * inv_z, v = Y * inv_z;
    const float dx = centre[0] - x[0], dy = centre[1] - x[1], dz = centre[2] - x[2];
    return View{fx * u + skew * v + cx, fy * v + cy, Z,
                (n[0] * dx + n[1] * dy + n[2] * dz) / std::sqrt(dx * dx + dy * dy + dz * dz)};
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
  float Tolerance(const View& view) const { return tolerance_scale * view.depth / std::max(view.cos_theta, 0.1f); }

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
  // centres).
  float DistanceAt(const View& view, float tolerance) const {
    float sum = 0, weight = 0;
    ForBilinearNeighbours(w, h, view.px, view.py, [&](size_t j, float b) {
      if (!lit[j] || !(std::abs(depth[j] - view.depth) <= tolerance)) return;
      sum += b * distance[j];
      weight += b;
    });
    return weight > 0 ? sum / weight : kUnreachableDistance;
  }
};

// Bit counts of projector masks (std::popcount is a library call on baseline x86-64).
inline int CountProjectors(uint32_t mask) {
  int count = 0;
  for (; mask != 0; mask &= mask - 1) ++count;
  return count;
}
inline bool SeveralProjectors(uint32_t mask) { return (mask & (mask - 1)) != 0; }

// The paper's unnormalised weight 1/d (d >= 1e-3 px keeps it finite at a source's edge).
inline double PaperTerm(float distance) { return 1.0 / std::max(double(distance), 1e-3); }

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
  std::vector<std::shared_ptr<const ImageF>> distance;  // paper only (kept alive here)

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
        term = PaperTerm(fast[q].DistanceAt(view, fast[q].Tolerance(view)));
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
    ObstacleDistanceWorkspace queues;
  };
  std::vector<PerProjector> projectors;
};

BlendWorkspace::BlendWorkspace() : buffers_(std::make_unique<Buffers>()) {}
BlendWorkspace::~BlendWorkspace() = default;
BlendWorkspace::BlendWorkspace(BlendWorkspace&&) noexcept = default;
BlendWorkspace& BlendWorkspace::operator=(BlendWorkspace&&) noexcept = default;

namespace {

// FastProjector::Project and Tolerance over a run of points, into arrays. A separate
// function so that the restrict qualifiers hold and the loop vectorises; `q` by value keeps
// its members out of the stores' way. Baseline x86-64 (SSE2) cannot deinterleave the
// points' x, y, z, so GCC also builds an AVX2 clone, picked at load time where the CPU has
// it; both round every operation the same way (no FMA contraction in ISO C++ mode), so
// they and the scalar ViewOf agree bit for bit.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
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
  // The shadow-buffer decision at the nearest pixel, a gather (an AVX2 instruction).
  for (size_t k = 0; k < count; ++k) {
    const FastProjector::Decision d = FastProjector::Decide(q.depth[nearest[k]] - depth[k], tolerance[k]);
    decision[k] = tolerance[k] >= 0 ? d : FastProjector::kHidden;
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
  bool Candidate(int k) const { return tolerance[k] >= 0; }
  View ViewAt(int k) const { return View{px[k], py[k], depth[k], cos_theta[k]}; }
};

// The first and one-past-last index in [0, w) where pred holds ({0, 0} if nowhere).
template <typename Pred>
std::pair<int, int> Span(int w, Pred&& pred) {
  int begin = 0, end = w;
  while (begin < w && !pred(begin)) ++begin;
  if (begin == w) return {0, 0};
  while (!pred(end - 1)) --end;
  return {begin, end};
}

// Step 1 for projector p: which projectors light each lit pixel's point (shadow-buffer test
// in every other projector), its overlap count, the distance field's graph (steps between
// lit neighbours on one surface; sources: lit by p alone) and the discontinuity image.
void VisibilityAndGraph(const BlendEvaluator::Impl& f, size_t p, const BlendWeightOptions& options,
                        BlendWorkspace::Buffers::PerProjector* buf, ProjectorBlend* out) {
  const Coverage& c = *f.projectors[p].coverage;
  const int w = c.width, h = c.height;
  const size_t num = f.projectors.size();
  const uint32_t own = 1u << p;
  const float ratio_squared = static_cast<float>(options.discontinuity_ratio * options.discontinuity_ratio);
  const uint8_t* lit = c.lit.data();
  const int* object = c.object_id.data();
  const float* depth = c.depth.data();
  const Vec3f* point = c.point_in_world.data();
  uint32_t* lit_by = buf->lit_by.data();
  uint8_t* cells = buf->cells.data();
  uint8_t* count = out->overlap_count.data();
  uint8_t* discontinuity = out->discontinuity.data();
  // Whether lit pixel a and its neighbour b lie on one surface: b lit, the same object, and
  // surface points no further apart than discontinuity_ratio x their depth (else a depth
  // discontinuity separates them). Symmetric in a and b, so the steps are too.
  auto continuous = [&](size_t a, size_t b) {
    if (!lit[b] || object[a] != object[b]) return false;
    const float d = std::min(depth[a], depth[b]);
    return (point[a] - point[b]).squaredNorm() <= ratio_squared * d * d;
  };
  ParallelFor(size_t(h), options.num_threads, [&](size_t row_begin, size_t row_end) {
    std::vector<RowViews> views(num);
    for (int y = int(row_begin); y < int(row_end); ++y) {
      const size_t row = size_t(y) * w;
      const auto [x_begin, x_end] = Span(w, [&](int x) { return lit[row + x] != 0; });
      for (size_t q = 0; q < num; ++q) {
        if (q != p) {
          views[q].Compute(f.fast[q], f.cos_max, &point[row + x_begin], &c.normal_in_world[row + x_begin], x_end - x_begin, true);
        }
      }
      // Steps right and down are tested here; left and up are the neighbours' right and
      // down, read back from this row and the previous one (tested again on a chunk's first
      // row, whose previous row another thread writes).
      const bool up_from_previous_row = y > int(row_begin);
      // Outside the lit spans of this row and its neighbours, nothing is lit nor borders a
      // lit pixel.
      auto lit_span = [&](int yy) { return Span(w, [&](int x) { return lit[size_t(yy) * w + x] != 0; }); };
      int lo = x_begin, hi = x_end;
      for (int yy : {y - 1, y + 1}) {
        if (yy < 0 || yy >= h) continue;
        const auto [b, e] = lit_span(yy);
        if (b < e) {
          lo = lo < hi ? std::min(lo, b) : b;
          hi = std::max(hi, e);
        }
      }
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
      }
      for (int x = lo; x < hi; ++x) {
        const size_t i = row + x;
        const bool has_right = x + 1 < w, has_left = x > 0, has_down = y + 1 < h, has_up = y > 0;
        if (!lit[i]) {
          lit_by[i] = 0;
          cells[i] = 0;
          count[i] = 0;
          discontinuity[i] = (has_right && lit[i + 1]) || (has_left && lit[i - 1]) || (has_down && lit[i + w]) ||
                             (has_up && lit[i - w]);
          continue;
        }
        uint8_t steps = 0;
        if (has_right && continuous(i, i + 1)) steps |= kStepRight;
        if (has_down && continuous(i, i + w)) steps |= kStepDown;
        if (has_left && (cells[i - 1] & kStepRight)) steps |= kStepLeft;
        if (has_up && (up_from_previous_row ? (cells[i - w] & kStepDown) != 0 : continuous(i, i - w))) steps |= kStepUp;
        const uint8_t inside = uint8_t((has_right ? kStepRight : 0) | (has_left ? kStepLeft : 0) | (has_down ? kStepDown : 0) |
                                       (has_up ? kStepUp : 0));
        discontinuity[i] = steps != inside;
        // p lights its own lit pixels; only the others need the shadow-buffer test.
        uint32_t mask = own;
        const int k = x - x_begin;
        for (size_t q = 0; q < num; ++q) {
          if (q == p) continue;
          const RowViews& v = views[q];
          if (v.Lights(f.fast[q], k)) mask |= 1u << q;
        }
        lit_by[i] = mask;
        count[i] = static_cast<uint8_t>(CountProjectors(mask));
        cells[i] = steps | (mask == own ? kSourceCell : 0);
      }
    }
  });
}

// Step 3 for projector p: each pixel's weight is the weight function at its surface point,
// so the weights of the pixels that light one point come from one computation. For the
// paper's method the pixel's own d_p is read directly (the function's bilinear lookup at
// the pixel's own centre), the other projectors' through their views.
void PixelWeights(const BlendEvaluator::Impl& f, size_t p, const BlendWorkspace::Buffers::PerProjector& buf,
                  int num_threads, ImageF* weight_image) {
  const Coverage& c = *f.projectors[p].coverage;
  const int w = c.width, h = c.height;
  const size_t num = f.projectors.size();
  float* weight = weight_image->data();
  const uint32_t* lit_by = buf.lit_by.data();
  const float* own_distance = f.fast[p].distance;
  ParallelFor(size_t(h), num_threads, [&](size_t row_begin, size_t row_end) {
    std::vector<RowViews> views(num);
    std::vector<double> own(w), total(w);
    for (int y = int(row_begin); y < int(row_end); ++y) {
      const size_t row = size_t(y) * w;
      const uint32_t* mask = lit_by + row;
      const auto [x_begin, x_end] = Span(w, [&](int x) { return SeveralProjectors(mask[x]); });
      for (int x = 0; x < w; ++x) weight[row + x] = mask[x] == 0 ? 0.f : 1.f;
      if (x_begin == x_end) continue;
      if (f.options.method != BlendMethod::kPaper) {
        for (int x = x_begin; x < x_end; ++x) {
          if (!SeveralProjectors(mask[x])) continue;
          double weights[32];
          f.WeightsAt(c.point_in_world[row + x], c.normal_in_world[row + x], mask[x], weights);
          weight[row + x] = static_cast<float>(weights[p]);
        }
        continue;
      }
      for (int x = x_begin; x < x_end; ++x) total[x] = own[x] = PaperTerm(own_distance[row + x]);
      for (size_t q = 0; q < num; ++q) {
        if (q == p) continue;
        const FastProjector& fq = f.fast[q];
        const uint32_t bit = 1u << q;
        // The run of pixels q lights in this row.
        int q_begin = x_begin, q_end = x_end;
        while (q_begin < q_end && !(mask[q_begin] & bit)) ++q_begin;
        while (q_end > q_begin && !(mask[q_end - 1] & bit)) --q_end;
        if (q_begin == q_end) continue;
        RowViews& v = views[q];
        v.Compute(fq, f.cos_max, &c.point_in_world[row + q_begin], &c.normal_in_world[row + q_begin], q_end - q_begin);
        for (int x = q_begin; x < q_end; ++x) {
          const int k = x - q_begin;
          // The same arithmetic as in step 1, so q's bit implies a candidate view.
          if (!(mask[x] & bit)) continue;
          total[x] += PaperTerm(fq.DistanceAt(v.ViewAt(k), v.tolerance[k]));
        }
      }
      for (int x = x_begin; x < x_end; ++x) {
        if (SeveralProjectors(mask[x])) weight[row + x] = static_cast<float>(own[x] / total[x]);
      }
    }
  });
}

// Step 4: the largest weight change between 4-neighbour lit pixels that paths may cross
// (an open step), over all projectors, and its 99th percentile over the pairs in or next to
// an overlap, taken from a histogram of 2^12 bins over [0, 1] (the upper edge of the bin
// that holds it: at most 2^-12 above the exact value; the table stays in L1). Pairs outside
// overlaps have weight 1 on both sides and change 0.
void NeighbourChangeStats(const BlendResult& result, const std::vector<BlendWorkspace::Buffers::PerProjector>& buffers,
                          BlendStats* stats) {
  constexpr int kBins = 1 << 12;
  std::vector<uint32_t> histogram(kBins, 0);
  float max_change = 0;
  size_t total = 0;
  auto add = [&](float change) {
    max_change = std::max(max_change, change);
    ++histogram[std::min(kBins - 1, static_cast<int>(change * float(kBins)))];
    ++total;
  };
  for (size_t p = 0; p < result.projectors.size(); ++p) {
    const ProjectorBlend& b = result.projectors[p];
    const int w = b.weight.width();
    const float* weight = b.weight.data();
    const uint8_t* count = b.overlap_count.data();
    const uint8_t* cells = buffers[p].cells.data();
    const size_t n = b.weight.num_pixels();
    for (size_t i = 0; i < n; ++i) {
      const uint8_t cell = cells[i];
      if (!(cell & (kStepRight | kStepDown))) continue;
      if ((cell & kStepRight) && (count[i] > 1 || count[i + 1] > 1)) add(std::abs(weight[i] - weight[i + 1]));
      if ((cell & kStepDown) && (count[i] > 1 || count[i + w] > 1)) add(std::abs(weight[i] - weight[i + w]));
    }
  }
  stats->max_neighbour_change = max_change;
  stats->p99_neighbour_change = 0;
  if (total == 0) return;
  const size_t k = std::min(total - 1, size_t(0.99 * double(total)));
  size_t below = 0;
  int bin = 0;
  while (below + histogram[bin] <= k) below += histogram[bin++];
  stats->p99_neighbour_change = std::min<double>(max_change, double(bin + 1) / kBins);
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
  impl->distance.resize(num);

  result->projectors.resize(num);
  result->stats = BlendStats();

  // Step 1: cross-projector visibility, overlap counts, depth discontinuities.
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    const size_t n = size_t(c.width) * c.height;
    ProjectorBlend& out = result->projectors[p];
    Reshape(c.width, c.height, &out.overlap_count);
    Reshape(c.width, c.height, &out.discontinuity);
    ws.projectors[p].lit_by.resize(n);
    ws.projectors[p].cells.resize(n);
    VisibilityAndGraph(*impl, p, options, &ws.projectors[p], &out);
  }

  // Step 2 (paper): distance to the nearest pixel lit by p alone, without crossing
  // discontinuities.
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
    impl->distance[p] = distance;
  }
  if (options.method == BlendMethod::kPaper) {
    const int threads = std::min<int>(options.num_threads > 0 ? options.num_threads : DefaultThreadCount(), int(num));
    ParallelFor(num, threads, [&](size_t begin, size_t end) {
      for (size_t p = begin; p < end; ++p) {
        const Coverage& c = *projectors[p].coverage;
        ComputeObstacleDistance(c.width, c.height, ws.projectors[p].cells.data(), result->projectors[p].distance->data(),
                                &ws.projectors[p].queues);
      }
    });
  }

  // Step 3: the weights.
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    Reshape(c.width, c.height, &result->projectors[p].weight);
    PixelWeights(*impl, p, ws.projectors[p], options.num_threads, &result->projectors[p].weight);
  }

  // Step 4: smoothness within each framebuffer.
  NeighbourChangeStats(*result, ws.projectors, &result->stats);
  result->stats.seconds = timer.ElapsedSeconds();
  if (evaluator_out != nullptr) *evaluator_out = BlendEvaluator(std::move(impl));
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
