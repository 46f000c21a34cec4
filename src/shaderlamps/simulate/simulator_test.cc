#include "shaderlamps/simulate/simulator.h"

#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "shaderlamps/simulate/view_metrics.h"

namespace shaderlamps {
namespace {

// An axis-aligned box; `inward` turns its faces inside (a room seen from within).
TriangleMesh Box(const Vec3d& lo, const Vec3d& hi, bool inward = false) {
  TriangleMesh mesh;
  mesh.material_names = {"white"};
  for (int corner = 0; corner < 8; ++corner) {
    mesh.positions.emplace_back(float(corner & 1 ? hi.x() : lo.x()), float(corner & 2 ? hi.y() : lo.y()),
                                float(corner & 4 ? hi.z() : lo.z()));
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    Vec3i a(f[0], f[1], f[2]), b(f[0], f[2], f[3]);
    if (inward) {
      std::swap(a[1], a[2]);
      std::swap(b[1], b[2]);
    }
    mesh.triangles.push_back(a);
    mesh.triangles.push_back(b);
    mesh.material_ids.push_back(0);
    mesh.material_ids.push_back(0);
  }
  return mesh;
}

// A 2 x 2 m floor at z = 0.
TriangleMesh Floor() { return Box(Vec3d(-1, -1, -0.01), Vec3d(1, 1, 0)); }

TrueProjector Overhead(const Vec3d& centre, const Image16* frame, double intensity) {
  TrueProjector p;
  p.name = std::string(1, 'p');  // (assigning a literal trips a GCC 12 -Wrestrict false positive)
  p.camera.width = 64;
  p.camera.height = 48;
  p.camera.fx = p.camera.fy = 40;
  p.camera.cx = 32;
  p.camera.cy = 24;
  p.proj_from_world = LookAt(centre, Vec3d(0, 0, 0), Vec3d::UnitY());
  p.response.gamma = 1.0;
  p.response.max_intensity = intensity;
  p.frame = frame;
  return p;
}

SimulatedCamera ViewerAbove() {
  SimulatedCamera viewer;
  viewer.camera.width = 80;
  viewer.camera.height = 60;
  viewer.camera.fx = viewer.camera.fy = 70;
  viewer.camera.cx = 40;
  viewer.camera.cy = 30;
  viewer.cam_from_world = LookAt(Vec3d(0.3, -0.4, 1.5), Vec3d(0, 0, 0), Vec3d::UnitZ());
  return viewer;
}

// The point of the floor (z = 0) that a viewer pixel sees.
Vec3d FloorPoint(const SimulatedCamera& viewer, int x, int y) {
  const Rigid3d world_from_cam = viewer.cam_from_world.Inverse();
  const Vec3d d = world_from_cam.rotation * viewer.camera.Unproject(Vec2d(x + 0.5, y + 0.5));
  const Vec3d o = world_from_cam.translation;
  return o - o.z() / d.z() * d;
}

TEST(SimulatePerceived, LambertianPlaneUnderOneProjectorMatchesTheClosedForm) {
  RayCaster caster;
  caster.AddMesh(Floor());
  caster.Commit();
  const SimulationScene scene{&caster, {0.8}, {}};
  const Image16 white(64, 48, 3, 65535);
  const std::vector<TrueProjector> projectors = {Overhead(Vec3d(0.2, 0.1, 1.2), &white, 10.0)};
  const SimulatedCamera viewer = ViewerAbove();
  const SimulationResult result = SimulatePerceived(scene, projectors, viewer, {});
  const Vec3d centre = projectors[0].proj_from_world.InverseOrigin();
  int checked = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      const Vec3d p = FloorPoint(viewer, x, y);
      const auto pixel = projectors[0].camera.Project(projectors[0].proj_from_world * p);
      if (!pixel || !projectors[0].camera.InImage(*pixel) || std::abs(p.x()) > 0.99 || std::abs(p.y()) > 0.99) continue;
      // Keep away from the frustum's edge, where the ray's hit and the closed form differ in
      // which side of the boundary they fall.
      if (pixel->x() < 0.5 || pixel->y() < 0.5 || pixel->x() > 63.5 || pixel->y() > 47.5) continue;
      const double d = (centre - p).norm();
      const double cos_theta = (centre - p).z() / d;
      const double expected = 0.8 / kPi * 10.0 * cos_theta / (d * d);
      EXPECT_NEAR(result.image.at(x, y, 1), expected, 1e-3 * expected) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SimulatePerceived, AReflectanceTextureScalesTheReflectedLightPerChannel) {
  // A 2 x 2 m quad at z = 0 with UVs over [0, 1]^2 and a texture whose left half reflects
  // (0.8, 0.4, 0.2) and right half (0.2, 0.2, 0.2).
  TriangleMesh quad;
  quad.material_names = {"white"};
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  quad.material_ids = {0, 0};
  RayCaster caster;
  caster.AddMesh(quad);
  caster.Commit();
  auto texture = std::make_shared<ImageF>(64, 64, 3);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool left = x < 32;
      texture->at(x, y, 0) = left ? 0.8f : 0.2f;
      texture->at(x, y, 1) = left ? 0.4f : 0.2f;
      texture->at(x, y, 2) = 0.2f;
    }
  }
  const SimulationScene textured{&caster, {0.5}, {texture}};
  const SimulationScene constant{&caster, {0.5}, {}};
  const Image16 white(64, 48, 3, 65535);
  const std::vector<TrueProjector> projectors = {Overhead(Vec3d(0.0, 0.0, 1.2), &white, 10.0)};
  const SimulatedCamera viewer = ViewerAbove();
  const ImageF a = SimulatePerceived(textured, projectors, viewer, {}).image;
  const ImageF b = SimulatePerceived(constant, projectors, viewer, {}).image;
  int checked = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      const Vec3d p = FloorPoint(viewer, x, y);
      if (b.at(x, y, 0) <= 0 || std::abs(p.x()) > 0.95 || std::abs(p.y()) > 0.95 || std::abs(p.x()) < 0.05) continue;
      const double expected[3] = {p.x() < 0 ? 0.8 : 0.2, p.x() < 0 ? 0.4 : 0.2, 0.2};
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.at(x, y, c) / b.at(x, y, c), expected[c] / 0.5, 1e-5);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(SimulatePerceived, TwoOverlappingProjectorsAdd) {
  RayCaster caster;
  caster.AddMesh(Floor());
  caster.Commit();
  const SimulationScene scene{&caster, {0.7}, {}};
  Image16 frame_a(64, 48, 3, 40000), frame_b(64, 48, 3, 20000);
  for (int y = 0; y < 48; ++y) frame_b.at(5, y, 0) = 65535;  // some structure
  const TrueProjector a = Overhead(Vec3d(-0.3, 0.0, 1.2), &frame_a, 8.0);
  const TrueProjector b = Overhead(Vec3d(0.4, 0.2, 1.0), &frame_b, 12.0);
  const SimulatedCamera viewer = ViewerAbove();
  const ImageF only_a = SimulatePerceived(scene, {a}, viewer, {}).image;
  const ImageF only_b = SimulatePerceived(scene, {b}, viewer, {}).image;
  const ImageF both = SimulatePerceived(scene, {a, b}, viewer, {}).image;
  for (size_t i = 0; i < both.values().size(); ++i) {
    EXPECT_NEAR(both.values()[i], only_a.values()[i] + only_b.values()[i], 1e-6 * (1 + both.values()[i]));
  }
}

TEST(SimulatePerceived, TheOccludersShadowIsWhereGeometryPutsIt) {
  RayCaster caster;
  caster.AddMesh(Floor());
  const Vec3d lo(-0.1, -0.1, 0.3), hi(0.1, 0.1, 0.4);
  caster.AddMesh(Box(lo, hi));
  caster.Commit();
  const SimulationScene scene{&caster, {0.8, 0.8}, {}};
  const Image16 white(64, 48, 3, 65535);
  const std::vector<TrueProjector> projectors = {Overhead(Vec3d(0.15, 0.05, 1.2), &white, 10.0)};
  const SimulatedCamera viewer = ViewerAbove();
  const SimulationResult result = SimulatePerceived(scene, projectors, viewer, {});
  const Vec3d centre = projectors[0].proj_from_world.InverseOrigin();
  const Rigid3d world_from_cam = viewer.cam_from_world.Inverse();
  int agree = 0, total = 0, shadowed = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) {
      // Floor pixels not hidden behind the box from the viewer.
      const Vec3d p = FloorPoint(viewer, x, y);
      if (std::abs(p.x()) > 0.99 || std::abs(p.y()) > 0.99) continue;  // beyond the floor
      const Vec3d eye = world_from_cam.translation;
      auto segment_hits_box = [&](const Vec3d& from, const Vec3d& to) {
        // Slab test of the segment against the box.
        double t0 = 0, t1 = 1;
        for (int k = 0; k < 3; ++k) {
          const double d = to[k] - from[k];
          if (std::abs(d) < 1e-12) {
            if (from[k] < lo[k] || from[k] > hi[k]) return false;
            continue;
          }
          double a = (lo[k] - from[k]) / d, b = (hi[k] - from[k]) / d;
          if (a > b) std::swap(a, b);
          t0 = std::max(t0, a);
          t1 = std::min(t1, b);
        }
        return t0 <= t1;
      };
      if (segment_hits_box(eye, p)) continue;
      const auto pixel = projectors[0].camera.Project(projectors[0].proj_from_world * p);
      if (!pixel || !projectors[0].camera.InImage(*pixel)) continue;
      const bool in_shadow = segment_hits_box(p, centre);
      const bool dark = result.image.at(x, y, 0) < 1e-9;
      shadowed += in_shadow;
      agree += in_shadow == dark;
      ++total;
    }
  }
  EXPECT_GT(shadowed, 50);
  EXPECT_GE(double(agree) / total, 0.999);
}

TEST(IrradianceAt, ClosedWhiteRoomConvergesToTheGeometricSeries) {
  // Furnace-style: inside a closed room of reflectance rho every reflected watt lands on the
  // room again, so the area-averaged irradiance after N bounces is E_direct * sum rho^k.
  const double rho = 0.5;
  RayCaster caster;
  const Vec3d lo(-1, -1, 0), hi(1, 1, 1.5);
  caster.AddMesh(Box(lo, hi, /*inward=*/true));
  caster.Commit();
  const SimulationScene scene{&caster, {rho}, {}};
  const Image16 white(64, 48, 3, 65535);
  TrueProjector p = Overhead(Vec3d(0.1, 0.2, 1.4), &white, 5.0);
  p.camera.fx = p.camera.fy = 12;  // wide: lights the floor and the walls' lower parts
  const std::vector<TrueProjector> projectors = {p};
  // Area-uniform points on the 6 inner faces.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0, 1);
  const Vec3d size = hi - lo;
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const double total_area = 2 * (areas[0] + areas[1] + areas[2]);
  std::vector<double> direct_sum(4, 0.0);
  const int kPoints = 4000;
  for (int k = 0; k < kPoints; ++k) {
    double pick = u01(rng) * total_area;
    int axis = 0;
    while (pick > 2 * areas[axis]) pick -= 2 * areas[axis++];
    const bool high = pick > areas[axis];
    Vec3d point(lo.x() + u01(rng) * size.x(), lo.y() + u01(rng) * size.y(), lo.z() + u01(rng) * size.z());
    point[axis] = high ? hi[axis] : lo[axis];
    Vec3d normal = Vec3d::Zero();
    normal[axis] = high ? -1 : 1;  // into the room
    uint64_t state = 1000 + k;
    for (int bounces = 0; bounces <= 3; ++bounces) {
      direct_sum[bounces] += IrradianceAt(scene, projectors, point, normal, bounces, 64, Vec3d::Zero(), &state).y();
    }
  }
  const double direct = direct_sum[0] / kPoints;
  for (int bounces = 1; bounces <= 3; ++bounces) {
    double series = 0;
    for (int k = 0; k <= bounces; ++k) series += std::pow(rho, k);
    const double average = direct_sum[bounces] / kPoints;
    std::printf("bounces %d: average irradiance %.5f, expected %.5f (direct %.5f x %.4f)\n", bounces, average,
                direct * series, direct, series);
    EXPECT_NEAR(average / direct, series, 0.03 * series) << bounces << " bounces";
  }
}

TEST(CompareToTarget, IdenticalImagesArePerfectAndAScaledHalfIsASeam) {
  RayCaster caster;
  caster.AddMesh(Floor());
  caster.Commit();
  const SimulationScene scene{&caster, {0.8}, {}};
  const Image16 white(64, 48, 3, 65535);
  const std::vector<TrueProjector> projectors = {Overhead(Vec3d(0.0, 0.0, 1.2), &white, 10.0)};
  const SimulatedCamera viewer = ViewerAbove();
  SimulationResult perceived = SimulatePerceived(scene, projectors, viewer, {});
  const ImageF target = perceived.image;
  ViewMetrics same = CompareToTarget(perceived, target);
  EXPECT_TRUE(std::isinf(same.psnr_db));
  EXPECT_NEAR(same.ssim, 1.0, 1e-9);
  EXPECT_NEAR(same.delta_e_mean, 0.0, 1e-9);
  EXPECT_NEAR(same.seam_score, 0.0, 1e-9);
  EXPECT_GT(same.coverage, 0.5);
  // Dim the left half by 20 %: a seam down the middle.
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 40; ++x) {
      for (int c = 0; c < 3; ++c) perceived.image.at(x, y, c) *= 0.8f;
    }
  }
  ImageF heat, ratio;
  const ViewMetrics seam = CompareToTarget(perceived, target, &heat, &ratio);
  EXPECT_LT(seam.psnr_db, 40);
  EXPECT_GT(seam.delta_e_mean, 0.5);
  // Central differences across the step: |log 0.8| / 2 per pixel at the seam's columns.
  EXPECT_GT(seam.seam_score, 0.5 * std::abs(std::log(0.8)) * 0.9);
  EXPECT_EQ(heat.width(), 80);
}

}  // namespace
}  // namespace shaderlamps
