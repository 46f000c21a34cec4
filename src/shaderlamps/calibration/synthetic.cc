#include "shaderlamps/calibration/synthetic.h"

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "shaderlamps/core/check.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/ray_caster.h"

namespace shaderlamps {

SyntheticRig MakeSyntheticRig(const SyntheticRigOptions& options) {
  const auto mesh = MakeBuiltinObject(options.object);
  SL_CHECK_MSG(mesh.has_value(), "unknown built-in object '{}'", options.object);
  SyntheticRig rig;
  PinholeCamera& camera = rig.camera;
  camera.width = options.width;
  camera.height = options.height;
  camera.fx = options.fx;
  camera.fy = options.fy;
  camera.skew = options.skew;
  camera.cx = options.cx;
  camera.cy = options.cy;
  camera.distortion = options.distortion;

  // Aim so that the object's centre lands at the image centre despite the lens shift: look
  // at it, then pitch by the angle between the optical axis and the central pixel's ray.
  const Box3d bounds = mesh->Bounds();
  const Vec3d centre = bounds.center();
  const Vec3d eye = centre + options.offset * bounds.sizes().norm();
  const Vec3d central_ray = camera.Unproject(Vec2d(0.5 * options.width, 0.5 * options.height)).normalized();
  const Eigen::Quaterniond pitch = Eigen::Quaterniond::FromTwoVectors(central_ray, Vec3d::UnitZ());
  const Rigid3d look = LookAt(eye, centre, Vec3d::UnitZ());
  rig.proj_from_world = Rigid3d(pitch.conjugate(), Vec3d::Zero()) * look;

  RayCaster caster;
  caster.AddMesh(*mesh);
  caster.Commit();
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const Rigid3d world_from_proj = rig.proj_from_world.Inverse();
  const Vec3d eye_in_world = world_from_proj.translation;
  int attempts = 0;
  while (static_cast<int>(rig.fiducials.size()) < options.num_fiducials) {
    SL_CHECK_MSG(++attempts < 200000, "the projector sees too little of '{}'", options.object);
    const Vec2d sample(u01(rng) * options.width, u01(rng) * options.height);
    Ray ray;
    ray.origin = eye_in_world.cast<float>();
    ray.direction = (world_from_proj.rotation * camera.Unproject(sample)).normalized().cast<float>();
    const RayHit hit = caster.Intersect(ray);
    if (!hit.hit) continue;
    const Vec3d point = (ray.origin + hit.t * ray.direction).cast<double>();
    const Vec3d normal = hit.geometric_normal.cast<double>();
    if (normal.dot((eye_in_world - point).normalized()) < options.min_cos_theta) continue;
    if (options.coplanar && !(std::abs(point.y()) < 1e-6 && normal.y() < -0.99)) continue;
    // The true pixel is the exact projection of the (double) point, not the sampled one.
    const auto pixel = camera.Project(rig.proj_from_world * point);
    if (!pixel || !camera.InImage(*pixel)) continue;
    Correspondence c;
    c.id = fmt::format("f{:02d}", rig.fiducials.size() + 1);
    c.point_in_world = options.coplanar ? Vec3d(point.x(), 0.0, point.z()) : point;
    const auto exact = camera.Project(rig.proj_from_world * c.point_in_world);
    rig.true_pixels.push_back(*exact);
    const double sigma = options.pixel_noise_px / std::sqrt(2.0);
    c.pixel = *exact + Vec2d(sigma * gauss(rng), sigma * gauss(rng));
    rig.fiducials.push_back(c);
  }
  // Mis-clicks on a fixed share of the fiducials, spread over the list.
  const int num_outliers = static_cast<int>(std::round(options.outlier_fraction * options.num_fiducials));
  rig.is_outlier.assign(rig.fiducials.size(), 0);
  for (int k = 0; k < num_outliers; ++k) {
    const size_t i = (size_t(k) * rig.fiducials.size()) / size_t(std::max(num_outliers, 1));
    const double angle = 2 * M_PI * u01(rng);
    const double magnitude = options.outlier_min_px + u01(rng) * (options.outlier_max_px - options.outlier_min_px);
    rig.fiducials[i].pixel += magnitude * Vec2d(std::cos(angle), std::sin(angle));
    rig.is_outlier[i] = 1;
  }
  return rig;
}

std::vector<Correspondence> MakeFiducialClicks(const RayCaster& scene, const PinholeCamera& camera,
                                               const Rigid3d& proj_from_world, const ClickOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const Rigid3d world_from_proj = proj_from_world.Inverse();
  const Vec3d eye = world_from_proj.translation;
  std::vector<Correspondence> fiducials;
  int attempts = 0;
  while (static_cast<int>(fiducials.size()) < options.num_fiducials) {
    SL_CHECK_MSG(++attempts < 200000, "the projector sees too little of the scene to place fiducials");
    const Vec2d sample(u01(rng) * camera.width, u01(rng) * camera.height);
    Ray ray;
    ray.origin = eye.cast<float>();
    ray.direction = (world_from_proj.rotation * camera.Unproject(sample)).normalized().cast<float>();
    const RayHit hit = scene.Intersect(ray);
    if (!hit.hit) continue;
    const Vec3d point = (ray.origin + hit.t * ray.direction).cast<double>();
    if (hit.geometric_normal.cast<double>().dot((eye - point).normalized()) < options.min_cos_theta) continue;
    const auto pixel = camera.Project(proj_from_world * point);
    if (!pixel || !camera.InImage(*pixel)) continue;
    Correspondence c;
    c.id = fmt::format("f{:02d}", fiducials.size() + 1);
    c.point_in_world = point;
    const double sigma = options.pixel_noise_px / std::sqrt(2.0);
    c.pixel = *pixel + Vec2d(sigma * gauss(rng), sigma * gauss(rng));
    fiducials.push_back(c);
  }
  for (int k = 0; k < options.num_misclicks && k < options.num_fiducials; ++k) {
    const size_t i = (size_t(k) * 7 + 3) % fiducials.size();
    const double angle = 2 * M_PI * u01(rng), magnitude = 20 + u01(rng) * 180;
    fiducials[i].pixel += magnitude * Vec2d(std::cos(angle), std::sin(angle));
  }
  return fiducials;
}

}  // namespace shaderlamps
