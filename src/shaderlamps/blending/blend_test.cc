#include "shaderlamps/blending/blend.h"

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <cstdlib>
#include <random>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "shaderlamps/blending/distance_field.h"
#include "shaderlamps/geometry/builtin_objects.h"

namespace shaderlamps {
namespace {

// Projector framebuffers in these tests (the largest the test suite allows).
constexpr int kWidth = 320, kHeight = 240;

struct Scene {
  std::string name;
  TriangleMesh mesh;
  RayCaster caster;
  std::vector<PinholeCamera> cameras;
  std::vector<Rigid3d> poses;
  std::vector<Coverage> coverages;

  std::vector<BlendProjector> Projectors() const {
    std::vector<BlendProjector> out;
    for (size_t p = 0; p < cameras.size(); ++p) out.push_back({cameras[p], poses[p], &coverages[p]});
    return out;
  }
};

// `count` projectors on an arc in front of the object (kWidth x kHeight, lens shift upwards).
std::unique_ptr<Scene> MakeScene(const std::string& object, int count, double spread_deg,
                                 const LensDistortion& distortion = {}) {
  auto scene = std::make_unique<Scene>();
  scene->name = object;
  scene->mesh = *MakeBuiltinObject(object);
  scene->caster.AddMesh(scene->mesh);
  scene->caster.Commit();
  const Box3d bounds = scene->mesh.Bounds();
  const Vec3d centre = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm();
  for (int p = 0; p < count; ++p) {
    const double angle = (-90 + spread_deg * (count == 1 ? 0 : (p / double(count - 1) - 0.5))) * M_PI / 180;
    const Vec3d eye = centre + 3.2 * radius * Vec3d(std::cos(angle), std::sin(angle), 0.45);
    PinholeCamera camera;
    camera.width = kWidth;
    camera.height = kHeight;
    camera.fx = camera.fy = 1.44 * kWidth;
    camera.cx = 0.5 * kWidth;
    camera.cy = 0.8 * kHeight;
    camera.distortion = distortion;
    const Rigid3d look = LookAt(eye, centre, Vec3d::UnitZ());
    const Vec3d central_ray = camera.Unproject(Vec2d(0.5 * kWidth, 0.5 * kHeight)).normalized();
    const Rigid3d pitch(Eigen::Quaterniond::FromTwoVectors(central_ray, Vec3d::UnitZ()).conjugate(), Vec3d::Zero());
    scene->cameras.push_back(camera);
    scene->poses.push_back(pitch * look);
    scene->coverages.push_back(ComputeCoverageRayCast(scene->caster, camera, pitch * look));
  }
  return scene;
}

// Independent of the shadow-buffer test: projector q lights x if x is inside q's image,
// faces q within 60 degrees, and a ray cast from q's centre towards x first meets the
// surface no closer than x minus the same slope-scaled tolerance (1.5 pixel footprints).
bool LightsByRayCast(const Scene& scene, size_t q, const Vec3d& x, const Vec3d& normal) {
  const Vec3d c = scene.poses[q].InverseOrigin();
  const Vec3d in_proj = scene.poses[q] * x;
  const auto pixel = scene.cameras[q].Project(in_proj);
  if (!pixel || !scene.cameras[q].InImage(*pixel)) return false;
  const double cos_theta = normal.dot((c - x).normalized());
  if (cos_theta < 0.5) return false;
  Ray ray;
  ray.origin = c.cast<float>();
  ray.direction = (x - c).normalized().cast<float>();
  const RayHit first = scene.caster.Intersect(ray);
  const double tolerance = 1.5 * in_proj.z() / scene.cameras[q].fx / std::max(cos_theta, 0.1);
  // Depth along q's axis, as the shadow buffer measures it.
  const double depth_scale = in_proj.z() / (x - c).norm();
  return first.hit && (double(first.t) - (x - c).norm()) * depth_scale >= -tolerance;
}


// Whether x is within about two pixels of an edge of what projector q lights: a shadow or
// occlusion edge, q's coverage edge, a crease, or q's theta_max cutoff. There, which
// projectors light x changes within a pixel, so pixel sampling cannot settle the sum. The
// test: q's lit pixels on x's surface in the 5 x 5 neighbourhood of x's projection must all
// agree with the ray-cast decision `lights`.
bool NearAnEdge(const Scene& scene, size_t q, const Vec3d& x, const Vec3d& normal, bool lights) {
  const Vec3d c = scene.poses[q].InverseOrigin();
  const Vec3d in_proj = scene.poses[q] * x;
  const auto pixel = scene.cameras[q].Project(in_proj);
  if (!pixel || !(pixel->x() > -3 && pixel->y() > -3 && pixel->x() < kWidth + 3 && pixel->y() < kHeight + 3)) return false;
  const double cos_theta = normal.dot((c - x).normalized());
  if (std::abs(cos_theta - 0.5) < 0.03) return true;
  const Coverage& cov = scene.coverages[q];
  const double tolerance = 3.0 * in_proj.z() / scene.cameras[q].fx / std::max(cos_theta, 0.1);
  int same = 0, other = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int xi = int(std::floor(pixel->x())) + dx, yi = int(std::floor(pixel->y())) + dy;
      if (xi < 0 || yi < 0 || xi >= cov.width || yi >= cov.height) {
        ++other;
        continue;
      }
      const size_t i = cov.Index(xi, yi);
      (cov.lit[i] && std::abs(cov.depth[i] - in_proj.z()) < tolerance ? same : other)++;
    }
  }
  return lights ? other > 0 : same > 0;
}

// Samples surface points (random sub-pixel rays of every projector) and checks the weight
// function there: the projectors it says light the point are the ones a ray cast says
// (except within about a pixel of an edge, counted), their weights sum to 1 and the others
// get 0. It also resamples the weight images (bilinear, as a renderer would) and reports
// how far those sums stray from 1 away from edges: pixel sampling of a function with kinks.
struct SumCheck {
  int checked = 0, skipped = 0, disagree = 0;
  double worst = 0;            // weight function
  double worst_resampled = 0;  // bilinear in the weight images
};

SumCheck CheckWeightsSumToOne(const Scene& scene, const BlendResult& result, const BlendEvaluator& evaluator,
                              BlendMethod method, unsigned seed) {
  SumCheck check;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const size_t num = scene.cameras.size();
  for (size_t p = 0; p < num; ++p) {
    const Rigid3d world_from_proj = scene.poses[p].Inverse();
    for (int k = 0; k < 1500; ++k) {
      Ray ray;
      ray.origin = world_from_proj.translation.cast<float>();
      const Vec2d sample(u01(rng) * kWidth, u01(rng) * kHeight);
      ray.direction = (world_from_proj.rotation * scene.cameras[p].Unproject(sample)).normalized().cast<float>();
      const RayHit hit = scene.caster.Intersect(ray);
      if (!hit.hit) continue;
      const Vec3d x = (ray.origin + hit.t * ray.direction).cast<double>();
      const Vec3d normal = hit.normal.cast<double>();
      uint32_t ray_cast_mask = 0;
      bool near_edge = false;
      for (size_t q = 0; q < num; ++q) {
        const bool lights = LightsByRayCast(scene, q, x, normal);
        if (lights) ray_cast_mask |= 1u << q;
        near_edge = near_edge || NearAnEdge(scene, q, x, normal, lights);
      }
      if (ray_cast_mask == 0) continue;
      const uint32_t mask = evaluator.LitBy(x, normal);
      if (near_edge) {
        ++check.skipped;
        continue;
      }
      ++check.checked;
      if (mask != ray_cast_mask) {
        ++check.disagree;
        continue;
      }
      const std::vector<double> weights = evaluator.WeightsAt(x, normal);
      double sum = 0, resampled = 0;
      for (size_t q = 0; q < num; ++q) {
        if (!(mask & (1u << q))) {
          EXPECT_EQ(weights[q], 0.0);
          continue;
        }
        sum += weights[q];
        const Vec2d pixel = *scene.cameras[q].Project(scene.poses[q] * x);
        const double px = pixel.x() - 0.5, py = pixel.y() - 0.5;
        const int x0 = int(std::floor(px)), y0 = int(std::floor(py));
        const double tx = px - x0, ty = py - y0;
        double lo = 1, hi = 0, value = 0;
        for (int n = 0; n < 4; ++n) {
          const int xi = std::clamp(x0 + (n & 1), 0, kWidth - 1), yi = std::clamp(y0 + (n >> 1), 0, kHeight - 1);
          const float w = result.projectors[q].weight.values()[scene.coverages[q].Index(xi, yi)];
          value += ((n & 1) ? tx : 1 - tx) * ((n >> 1) ? ty : 1 - ty) * w;
          lo = std::min<double>(lo, w);
          hi = std::max<double>(hi, w);
        }
        resampled += value;
        if (method == BlendMethod::kHard && hi - lo > 0.5) resampled = std::nan("");  // on the switch line
      }
      check.worst = std::max(check.worst, std::abs(sum - 1.0));
      if (std::isfinite(resampled)) check.worst_resampled = std::max(check.worst_resampled, std::abs(resampled - 1.0));
    }
  }
  return check;
}

struct Case {
  std::string object;
  int count;
  double spread;
};

TEST(ComputeBlendWeights, PropertiesHoldForEveryMethodOnBuiltInScenes) {
  const std::vector<Case> cases = {{"vase", 2, 70}, {"palace", 3, 120}, {"wall_occluder", 2, 40},
                                   {"palace", 4, 150}, {"wall_occluder", 4, 60}};
  for (const Case& c : cases) {
    const auto scene = MakeScene(c.object, c.count, c.spread);
    for (BlendMethod method : AllBlendMethods()) {
      BlendWeightOptions options;
      options.method = method;
      BlendEvaluator evaluator;
      const BlendResult result = ComputeBlendWeights(scene->Projectors(), options, &evaluator);
      const std::string label = fmt::format("{} x{} {}", c.object, c.count, BlendMethodName(method));
      size_t overlap_pixels = 0;
      for (size_t p = 0; p < scene->cameras.size(); ++p) {
        const Coverage& cov = scene->coverages[p];
        const ProjectorBlend& b = result.projectors[p];
        for (size_t i = 0; i < cov.lit.size(); ++i) {
          const float w = b.weight.values()[i];
          // (c) 0 where not lit (no hit, back-facing or beyond theta_max).
          if (!cov.lit[i]) {
            ASSERT_EQ(w, 0.f) << label;
          }
          // (b) 1 where a single projector lights.
          if (cov.lit[i] && b.overlap_count.values()[i] == 1) {
            ASSERT_EQ(w, 1.f) << label;
          }
          ASSERT_GE(w, 0.f);
          ASSERT_LE(w, 1.f);
          overlap_pixels += cov.lit[i] && b.overlap_count.values()[i] > 1;
        }
      }
      EXPECT_GT(overlap_pixels, 500u) << label << ": the scene should have overlap";
      // (a) the weights of the projectors lighting a point sum to 1.
      const SumCheck sum = CheckWeightsSumToOne(*scene, result, evaluator, method, 7);
      EXPECT_LT(sum.worst, 1e-9) << label;
      EXPECT_GT(sum.checked, 40) << label;
      EXPECT_LE(sum.disagree, sum.checked / 50) << label << ": shadow buffer and ray cast disagree";
      // Each pixel holds the weight function at its point. The images read a pixel's own
      // d_p directly, the function looks it up bilinearly at the point's projection, which
      // the float point puts within ~1e-4 px of the pixel centre.
      double worst_pixel = 0;
      for (size_t p = 0; p < scene->cameras.size(); ++p) {
        const Coverage& cov = scene->coverages[p];
        for (size_t i = 0; i < cov.lit.size(); i += 7) {
          if (!cov.lit[i]) continue;
          const auto w = evaluator.WeightsAt(cov.point_in_world[i].cast<double>(), cov.normal_in_world[i].cast<double>());
          worst_pixel = std::max(worst_pixel, std::abs(result.projectors[p].weight.values()[i] - w[p]));
        }
      }
      EXPECT_LT(worst_pixel, 1e-4) << label;
      if (std::getenv("SL_DEBUG_BLEND")) {
        const std::string dir = std::string(SL_TEST_OUTPUT_DIR) + "/blend/" + c.object + std::to_string(c.count) + "_" + BlendMethodName(method);
        std::vector<std::string> names;
        for (size_t p = 0; p < scene->cameras.size(); ++p) names.push_back(std::to_string(p));
        WriteWeightImages(dir, names, result);
      }
      // (d) smoothness within each framebuffer, reported per method.
      std::printf("%-22s neighbour change max %.4f p99 %.4f; sums: function %.1e, images resampled %.1e; "
                  "pixels vs function %.1e; %d points, %d near edges, %d visibility disagreements\n",
                  label.c_str(), result.stats.max_neighbour_change, result.stats.p99_neighbour_change, sum.worst, sum.worst_resampled,
                  worst_pixel,
                  sum.checked, sum.skipped, sum.disagree);
      // The stated bound for the paper's method: p99 below 0.15 on the vase and the walls; on
      // the palace, whose minaret and chhatri bases put two projectors' shadows side by side
      // (where every method must jump), below 0.45.
      if (method == BlendMethod::kPaper) {
        EXPECT_LT(result.stats.p99_neighbour_change, c.object == "palace" ? 0.45 : 0.15) << label;
      }
    }
  }
}

TEST(ComputeBlendWeights, OnlyThePaperMethodIsSmoothAcrossTheOccludersShadows) {
  // The paper's Figure 6: a wall, an occluder, two projectors. Where one projector's shadow
  // begins the other lights alone; the baselines jump there, the paper's method does not.
  const auto scene = MakeScene("wall_occluder", 2, 40);
  for (BlendMethod method : AllBlendMethods()) {
    BlendWeightOptions options;
    options.method = method;
    const BlendResult result = ComputeBlendWeights(scene->Projectors(), options);
    if (method == BlendMethod::kPaper) {
      EXPECT_LT(result.stats.max_neighbour_change, 0.1);
    } else {
      EXPECT_GT(result.stats.max_neighbour_change, 0.4) << BlendMethodName(method);
    }
  }
}

TEST(ComputeBlendWeights, DiscontinuitiesAndOverlapCountsFollowTheirDefinitions) {
  // A direct, pair-by-pair reading of the definitions: neighbours a, b are separated when
  // either is unlit, they lie on different objects, or their points are further apart than
  // discontinuity_ratio x the nearer depth; a pixel is marked when such a pair with a lit
  // end touches it. The overlap count is the number of projectors whose bit the weight
  // function's LitBy sets at the pixel's point (p itself always).
  // The wall once more with lens distortion: the batched views take the camera model's
  // path there, the weight function its own.
  struct DistortedCase {
    Case c;
    LensDistortion distortion;
  };
  for (const auto& [c, distortion] : std::vector<DistortedCase>{{{"palace", 3, 120}, {}},
                                                                 {{"wall_occluder", 2, 40}, {}},
                                                                 {{"wall_occluder", 2, 40}, {-0.15, 0.03, 0.001, -0.001}}}) {
    const auto scene = MakeScene(c.object, c.count, c.spread, distortion);
    BlendWeightOptions options;
    BlendEvaluator evaluator;
    const BlendResult result = ComputeBlendWeights(scene->Projectors(), options, &evaluator);
    for (size_t p = 0; p < scene->cameras.size(); ++p) {
      const Coverage& cov = scene->coverages[p];
      std::vector<uint8_t> expected(cov.lit.size(), 0);
      auto separated = [&](size_t a, size_t b) {
        if (!cov.lit[a] || !cov.lit[b] || cov.object_id[a] != cov.object_id[b]) return true;
        return (cov.point_in_world[a] - cov.point_in_world[b]).norm() >
               options.discontinuity_ratio * std::min(cov.depth[a], cov.depth[b]);
      };
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          const size_t i = cov.Index(x, y);
          for (const size_t j : {x + 1 < kWidth ? i + 1 : i, y + 1 < kHeight ? i + kWidth : i}) {
            if (j != i && separated(i, j) && (cov.lit[i] || cov.lit[j])) expected[i] = expected[j] = 1;
          }
        }
      }
      size_t marked = 0;
      for (size_t i = 0; i < expected.size(); ++i) {
        ASSERT_EQ(result.projectors[p].discontinuity.values()[i], expected[i]) << c.object << " projector " << p << " pixel " << i;
        marked += expected[i];
        if (cov.lit[i] && i % 5 == 0) {
          const uint32_t mask = evaluator.LitBy(cov.point_in_world[i].cast<double>(), cov.normal_in_world[i].cast<double>()) | (1u << p);
          ASSERT_EQ(result.projectors[p].overlap_count.values()[i], std::popcount(mask)) << c.object << " pixel " << i;
          const auto w = evaluator.WeightsAt(cov.point_in_world[i].cast<double>(), cov.normal_in_world[i].cast<double>());
          ASSERT_NEAR(result.projectors[p].weight.values()[i], w[p], 1e-4) << c.object << " pixel " << i;
        }
      }
      EXPECT_GT(marked, 100u) << c.object;
    }
  }
}

TEST(ComputeBlendWeights, PixelWeightsEqualTheWeightFunctionWithSkewAndLensShift) {
  // For undistorted projectors, step 3 finds where the others see a pixel from the pixel's
  // depth on its ray (K_q R_q R_p^T K_p^-1 composed in double), the weight function from its
  // point: with skew and an off-centre principal point both must agree in every overlap.
  auto scene = MakeScene("palace", 3, 120);
  for (size_t p = 0; p < scene->cameras.size(); ++p) {
    PinholeCamera& camera = scene->cameras[p];
    camera.skew = (p == 1 ? -0.04 : 0.06) * camera.fx;
    camera.cx = (0.3 + 0.2 * double(p)) * kWidth;
    scene->coverages[p] = ComputeCoverageRayCast(scene->caster, camera, scene->poses[p]);
  }
  BlendEvaluator evaluator;
  const BlendResult result = ComputeBlendWeights(scene->Projectors(), {}, &evaluator);
  size_t compared = 0;
  for (size_t p = 0; p < scene->cameras.size(); ++p) {
    const Coverage& cov = scene->coverages[p];
    for (size_t i = 0; i < cov.lit.size(); i += 3) {
      if (!cov.lit[i] || result.projectors[p].overlap_count.values()[i] < 2) continue;
      const auto w = evaluator.WeightsAt(cov.point_in_world[i].cast<double>(), cov.normal_in_world[i].cast<double>());
      ASSERT_NEAR(result.projectors[p].weight.values()[i], w[p], 1e-4) << "projector " << p << " pixel " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000u);
}

TEST(ComputeBlendWeightsInto, ReusingResultAndWorkspaceGivesTheSameWeights) {
  // One workspace and one result through scenes of different sizes and methods: every
  // image equals a fresh computation's, and an evaluator kept from an earlier call still
  // reads its own distance images (they are not overwritten in place).
  const auto palace = MakeScene("palace", 3, 120);
  const auto wall = MakeScene("wall_occluder", 2, 40);
  BlendWorkspace workspace;
  BlendResult reused;
  BlendEvaluator kept;
  ComputeBlendWeightsInto(palace->Projectors(), {}, &reused, &kept, &workspace);
  const Coverage& probe = palace->coverages[0];
  size_t probe_pixel = 0;
  while (!(probe.lit[probe_pixel] && reused.projectors[0].overlap_count.values()[probe_pixel] > 1)) ++probe_pixel;
  const std::vector<double> before = kept.WeightsAt(probe.point_in_world[probe_pixel].cast<double>(),
                                                    probe.normal_in_world[probe_pixel].cast<double>());
  for (int round = 0; round < 2; ++round) {
    for (const Scene* scene : {wall.get(), palace.get()}) {
      for (BlendMethod method : {BlendMethod::kPaper, BlendMethod::kAngle}) {
        BlendWeightOptions options;
        options.method = method;
        ComputeBlendWeightsInto(scene->Projectors(), options, &reused, nullptr, &workspace);
        const BlendResult fresh = ComputeBlendWeights(scene->Projectors(), options);
        ASSERT_EQ(reused.projectors.size(), fresh.projectors.size());
        for (size_t p = 0; p < fresh.projectors.size(); ++p) {
          EXPECT_EQ(reused.projectors[p].weight.values(), fresh.projectors[p].weight.values()) << scene->name;
          EXPECT_EQ(reused.projectors[p].overlap_count.values(), fresh.projectors[p].overlap_count.values());
          EXPECT_EQ(reused.projectors[p].discontinuity.values(), fresh.projectors[p].discontinuity.values());
          EXPECT_EQ(reused.projectors[p].distance == nullptr, method != BlendMethod::kPaper);
          if (method == BlendMethod::kPaper) {
            EXPECT_EQ(reused.projectors[p].distance->values(), fresh.projectors[p].distance->values());
          }
        }
        EXPECT_EQ(reused.stats.max_neighbour_change, fresh.stats.max_neighbour_change);
        EXPECT_EQ(reused.stats.p99_neighbour_change, fresh.stats.p99_neighbour_change);
      }
    }
  }
  EXPECT_EQ(kept.WeightsAt(probe.point_in_world[probe_pixel].cast<double>(), probe.normal_in_world[probe_pixel].cast<double>()),
            before);
}

}  // namespace
}  // namespace shaderlamps
