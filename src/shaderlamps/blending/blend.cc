#include "shaderlamps/blending/blend.h"

#include <algorithm>
#include <cmath>
#include <bit>
#include <filesystem>
#include <memory>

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
// f(index, weight) is called for each neighbour inside the image.
template <typename F>
bool ForBilinearNeighbours(int width, int height, const Vec2d& pixel, F&& f) {
  const double x = pixel.x() - 0.5, y = pixel.y() - 0.5;
  if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height)) return false;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double tx = x - x0, ty = y - y0;
  for (int k = 0; k < 4; ++k) {
    const int xi = x0 + (k & 1), yi = y0 + (k >> 1);
    if (xi < 0 || yi < 0 || xi >= width || yi >= height) continue;
    const double w = ((k & 1) ? tx : 1 - tx) * ((k >> 1) ? ty : 1 - ty);
    f(size_t(yi) * width + xi, w);
  }
  return true;
}

// What projector q sees of a world point: its pixel, depth and cos theta there.
struct View {
  bool in_image = false;
  Vec2d pixel = Vec2d::Zero();
  double depth = 0;
  double cos_theta = 0;
};

// A projector's camera and pose unpacked for the inner loops (no quaternions, no optionals).
struct FastProjector {
  Mat3d rotation;
  Vec3d translation, centre;
  const PinholeCamera* camera = nullptr;
  bool distorted = false;
  double width = 0, height = 0;

  explicit FastProjector(const BlendProjector& p)
      : rotation(p.proj_from_world.RotationMatrix()),
        translation(p.proj_from_world.translation),
        centre(p.proj_from_world.InverseOrigin()),
        camera(&p.camera),
        distorted(!p.camera.distortion.IsZero()),
        width(p.camera.width),
        height(p.camera.height) {}

  View ViewOf(const Vec3d& point, const Vec3d& normal) const {
    View view;
    const Vec3d in_proj = rotation * point + translation;
    if (!(in_proj.z() > 0)) return view;
    if (distorted) {
      view.pixel = *camera->Project(in_proj);
    } else {
      const double x = in_proj.x() / in_proj.z(), y = in_proj.y() / in_proj.z();
      view.pixel = Vec2d(camera->fx * x + camera->skew * y + camera->cx, camera->fy * y + camera->cy);
    }
    if (!(view.pixel.x() >= 0 && view.pixel.y() >= 0 && view.pixel.x() < width && view.pixel.y() < height)) return view;
    view.in_image = true;
    view.depth = in_proj.z();
    view.cos_theta = normal.dot((centre - point).normalized());
    return view;
  }
};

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
  double cos_max = 0.5;
  std::vector<ImageF> distance;  // paper only

  // The shadow-buffer test: does q light `point` (normal `normal`)?
  bool Lights(size_t q, const Vec3d& point, const Vec3d& normal, View* view_out) const {
    const View view = fast[q].ViewOf(point, normal);
    if (view_out) *view_out = view;
    if (!view.in_image || view.cos_theta < cos_max) return false;
    const Coverage& cq = *projectors[q].coverage;
    const double tolerance = Tolerance(q, view);
    // The pixel whose square holds the projection decides: on the same surface, visible;
    // something nearer, in shadow. Where that pixel sees something farther or nothing, the
    // point lies at the edge of what q sees (a silhouette, the wall's corner) and the bilinear
    // neighbours vote, so a coverage edge does not make spurious single-projector pixels.
    const size_t nearest = cq.Index(static_cast<int>(view.pixel.x()), static_cast<int>(view.pixel.y()));
    if (cq.Hit(nearest)) {
      const double difference = double(cq.depth[nearest]) - view.depth;
      if (std::abs(difference) <= tolerance) return true;
      if (difference < 0) return false;
    }
    bool visible = false;
    ForBilinearNeighbours(cq.width, cq.height, view.pixel, [&](size_t j, double) {
      if (cq.Hit(j) && std::abs(double(cq.depth[j]) - view.depth) <= tolerance) visible = true;
    });
    return visible;
  }

  double Tolerance(size_t q, const View& view) const {
    return options.visibility_tolerance_px * view.depth / projectors[q].camera.fx / std::max(view.cos_theta, 0.1);
  }

  void WeightsAt(const Vec3d& point, const Vec3d& normal, uint32_t known_mask, double* weights) const;

  // d_q at the point: bilinear over q's lit pixels on the same surface (exact at q's pixel
  // centres).
  double DistanceAt(size_t q, const View& view) const {
    const Coverage& cq = *projectors[q].coverage;
    const double tolerance = Tolerance(q, view);
    double sum = 0, weight = 0;
    ForBilinearNeighbours(cq.width, cq.height, view.pixel, [&](size_t j, double w) {
      if (!cq.lit[j] || std::abs(double(cq.depth[j]) - view.depth) > tolerance) return;
      sum += w * distance[q].values()[j];
      weight += w;
    });
    return weight > 0 ? sum / weight : double(kUnreachableDistance);
  }
};

BlendEvaluator::BlendEvaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BlendEvaluator::BlendEvaluator() = default;
BlendEvaluator::~BlendEvaluator() = default;
BlendEvaluator::BlendEvaluator(BlendEvaluator&&) noexcept = default;
BlendEvaluator& BlendEvaluator::operator=(BlendEvaluator&&) noexcept = default;

uint32_t BlendEvaluator::LitBy(const Vec3d& point, const Vec3d& normal) const {
  uint32_t mask = 0;
  for (size_t q = 0; q < impl_->projectors.size(); ++q) {
    if (impl_->Lights(q, point, normal, nullptr)) mask |= 1u << q;
  }
  return mask;
}

// The weight of every projector at a point, into weights[0 .. num). `known_mask`, if not 0,
// is the set of projectors that light the point (computed already by the caller).
void BlendEvaluator::Impl::WeightsAt(const Vec3d& point, const Vec3d& normal, uint32_t known_mask,
                                     double* weights) const {
  const size_t num = projectors.size();
  View views[32];
  uint32_t mask = 0;
  for (size_t q = 0; q < num; ++q) {
    weights[q] = 0;
    if (known_mask != 0) {
      if (known_mask & (1u << q)) views[q] = fast[q].ViewOf(point, normal);
    } else if (Lights(q, point, normal, &views[q])) {
      mask |= 1u << q;
    }
  }
  if (known_mask != 0) mask = known_mask;
  const int count = std::popcount(mask);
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
        term = 1.0 / std::max(DistanceAt(q, view), 1e-3);
        break;
      case BlendMethod::kHard: {
        const double score = view.cos_theta / (view.depth * view.depth);
        if (score > best_score) {
          best_score = score;
          best = q;
        }
        break;
      }
      case BlendMethod::kEdge:
        term = std::max(0.0, std::min({view.pixel.x(), fast[q].width - view.pixel.x(), view.pixel.y(), fast[q].height - view.pixel.y()}));
        break;
      case BlendMethod::kAngle:
        term = std::max(0.0, view.cos_theta);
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

std::vector<double> BlendEvaluator::WeightsAt(const Vec3d& point, const Vec3d& normal) const {
  std::vector<double> weights(impl_->projectors.size(), 0.0);
  impl_->WeightsAt(point, normal, 0, weights.data());
  return weights;
}

BlendResult ComputeBlendWeights(const std::vector<BlendProjector>& projectors,
                                const BlendWeightOptions& options, BlendEvaluator* evaluator_out) {
  const std::string problem = options.Check();
  SL_CHECK_MSG(problem.empty(), "invalid BlendWeightOptions: {}", problem);
  SL_CHECK_LE(projectors.size(), 32u);
  Timer timer;
  const size_t num = projectors.size();
  for (const BlendProjector& p : projectors) {
    SL_CHECK(p.coverage != nullptr);
    SL_CHECK(p.coverage->width == p.camera.width && p.coverage->height == p.camera.height);
  }
  auto impl = std::make_unique<BlendEvaluator::Impl>();
  impl->projectors = projectors;
  for (const BlendProjector& p : impl->projectors) impl->fast.emplace_back(p);  // points into impl
  impl->options = options;
  impl->cos_max = std::cos(options.theta_max_deg * M_PI / 180.0);
  BlendEvaluator evaluator(std::move(impl));

  BlendResult result;
  result.projectors.resize(num);
  std::vector<std::vector<uint8_t>> blocked_right(num), blocked_down(num);
  std::vector<std::vector<uint32_t>> lit_by(num);  // projectors lighting each pixel's point

  // Step 1: cross-projector visibility, overlap counts and depth discontinuities.
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    const int w = c.width, h = c.height;
    const size_t n = size_t(w) * h;
    ProjectorBlend& out = result.projectors[p];
    out.overlap_count = Image<uint8_t>(w, h, 1, 0);
    out.discontinuity = Image<uint8_t>(w, h, 1, 0);
    blocked_right[p].assign(n, 0);
    blocked_down[p].assign(n, 0);
    lit_by[p].assign(n, 0);
    ParallelFor(n, options.num_threads, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        if (!c.lit[i]) continue;
        // p lights its own lit pixels; only the others need the shadow-buffer test.
        const Vec3d point = c.point_in_world[i].cast<double>(), normal = c.normal_in_world[i].cast<double>();
        uint32_t mask = 1u << p;
        for (size_t q = 0; q < num; ++q) {
          if (q != p && evaluator.impl_->Lights(q, point, normal, nullptr)) mask |= 1u << q;
        }
        lit_by[p][i] = mask;
        out.overlap_count.values()[i] = static_cast<uint8_t>(std::popcount(mask));
      }
    });
    auto discontinuous = [&](size_t a, size_t b) {
      if (!c.lit[a] || !c.lit[b]) return true;
      if (c.object_id[a] != c.object_id[b]) return true;
      const double jump = (c.point_in_world[a] - c.point_in_world[b]).norm();
      return jump > options.discontinuity_ratio * std::min(c.depth[a], c.depth[b]);
    };
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * w + x;
        if (x + 1 < w && discontinuous(i, i + 1)) {
          blocked_right[p][i] = 1;
          if (c.lit[i] || c.lit[i + 1]) out.discontinuity.values()[i] = out.discontinuity.values()[i + 1] = 1;
        }
        if (y + 1 < h && discontinuous(i, i + w)) {
          blocked_down[p][i] = 1;
          if (c.lit[i] || c.lit[i + w]) out.discontinuity.values()[i] = out.discontinuity.values()[i + w] = 1;
        }
      }
    }
  }

  // Step 2 (paper): distance to the nearest count-1 pixel without crossing discontinuities.
  evaluator.impl_->distance.resize(num);
  if (options.method == BlendMethod::kPaper) {
    const int threads = std::min<int>(options.num_threads > 0 ? options.num_threads : DefaultThreadCount(), int(num));
    ParallelFor(num, threads, [&](size_t begin, size_t end) {
      for (size_t p = begin; p < end; ++p) {
        const Coverage& c = *projectors[p].coverage;
        std::vector<uint8_t> source(c.lit.size(), 0);
        for (size_t i = 0; i < source.size(); ++i) source[i] = c.lit[i] && result.projectors[p].overlap_count.values()[i] == 1;
        ImageF distance(c.width, c.height, 1);
        distance.values() = ComputeObstacleDistance(c.width, c.height, source, c.lit, blocked_right[p], blocked_down[p]);
        evaluator.impl_->distance[p] = distance;
        result.projectors[p].distance = std::move(distance);
      }
    });
  }

  // Step 3: each pixel's weight is the weight function at its surface point, so the weights
  // of the pixels that light one point come from one computation.
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    ProjectorBlend& out = result.projectors[p];
    out.weight = ImageF(c.width, c.height, 1, 0.f);
    ParallelFor(size_t(c.width) * c.height, options.num_threads, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        if (!c.lit[i]) continue;
        if (out.overlap_count.values()[i] == 1) {
          out.weight.values()[i] = 1.f;
          continue;
        }
        double weights[32];
        evaluator.impl_->WeightsAt(c.point_in_world[i].cast<double>(), c.normal_in_world[i].cast<double>(),
                                   lit_by[p][i], weights);
        out.weight.values()[i] = static_cast<float>(weights[p]);
      }
    });
  }

  // Step 4: smoothness within each framebuffer, over neighbour pairs that paths may cross.
  std::vector<float> changes;
  for (size_t p = 0; p < num; ++p) {
    const Coverage& c = *projectors[p].coverage;
    const std::vector<float>& w = result.projectors[p].weight.values();
    const std::vector<uint8_t>& count = result.projectors[p].overlap_count.values();
    auto add = [&](size_t a, size_t b) {
      const float change = std::abs(w[a] - w[b]);
      result.stats.max_neighbour_change = std::max<double>(result.stats.max_neighbour_change, change);
      if (count[a] > 1 || count[b] > 1) changes.push_back(change);
    };
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        const size_t i = size_t(y) * c.width + x;
        if (!c.lit[i]) continue;
        if (x + 1 < c.width && !blocked_right[p][i]) add(i, i + 1);
        if (y + 1 < c.height && !blocked_down[p][i]) add(i, i + c.width);
      }
    }
  }
  if (!changes.empty()) {
    const size_t k = std::min(changes.size() - 1, size_t(0.99 * double(changes.size())));
    std::nth_element(changes.begin(), changes.begin() + k, changes.end());
    result.stats.p99_neighbour_change = changes[k];
  }
  result.stats.seconds = timer.ElapsedSeconds();
  if (evaluator_out != nullptr) *evaluator_out = std::move(evaluator);
  return result;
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
