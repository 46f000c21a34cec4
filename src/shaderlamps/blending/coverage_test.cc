#include "shaderlamps/blending/coverage.h"

#include <cmath>

#include <gtest/gtest.h>

#include "shaderlamps/geometry/builtin_objects.h"

namespace shaderlamps {
namespace {

TEST(ComputeCoverageRayCast, WallPixelsMatchTheClosedFormPlaneHit) {
  RayCaster scene;
  scene.AddMesh(MakeWallOccluder());
  scene.Commit();
  PinholeCamera camera;
  camera.width = 160;
  camera.height = 120;
  camera.fx = camera.fy = 200;
  camera.cx = 80;
  camera.cy = 110;  // lens shift
  const Rigid3d proj_from_world = LookAt(Vec3d(0.6, -2.0, 0.5), Vec3d(0, 0, 0.2), Vec3d::UnitZ());
  const Coverage coverage = ComputeCoverageRayCast(scene, camera, proj_from_world);
  const Vec3d centre = proj_from_world.InverseOrigin();
  const Rigid3d world_from_proj = proj_from_world.Inverse();
  int wall_pixels = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const size_t i = coverage.Index(x, y);
      // Closed form: the ray through the pixel centre meets the plane y = 0 at t = -c_y / d_y.
      const Vec3d d = world_from_proj.rotation * camera.Unproject(Vec2d(x + 0.5, y + 0.5));
      const double t = -centre.y() / d.y();
      const Vec3d on_plane = centre + t * d;
      const bool on_wall = std::abs(on_plane.x()) < 0.49 && on_plane.z() > 0.01 && on_plane.z() < 0.69;
      if (!on_wall || !coverage.Hit(i) || std::abs(coverage.point_in_world[i].y()) > 1e-5) continue;
      ++wall_pixels;
      EXPECT_LT((coverage.point_in_world[i].cast<double>() - on_plane).norm(), 1e-5);
      EXPECT_NEAR(coverage.depth[i], (proj_from_world * on_plane).z(), 1e-5);
      const double cos_theta = Vec3d(0, -1, 0).dot((centre - on_plane).normalized());
      EXPECT_NEAR(coverage.cos_theta[i], cos_theta, 1e-5);
      EXPECT_EQ(coverage.lit[i], cos_theta >= 0.5 ? 1 : 0);
    }
  }
  EXPECT_GT(wall_pixels, 4000);
}

TEST(ComputeCoverageRayCast, ObliqueSurfacesAreNotLit) {
  // Looking along the wall face at a grazing angle: hit, but beyond theta_max.
  RayCaster scene;
  scene.AddMesh(MakeWallOccluder());
  scene.Commit();
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 60;
  camera.cx = 32;
  camera.cy = 24;
  const Rigid3d proj_from_world = LookAt(Vec3d(-2.5, -0.4, 0.5), Vec3d(0.3, 0, 0.5), Vec3d::UnitZ());
  const Coverage coverage = ComputeCoverageRayCast(scene, camera, proj_from_world);
  size_t hits = 0, grazing = 0;
  for (size_t i = 0; i < coverage.lit.size(); ++i) {
    if (!coverage.Hit(i)) continue;
    ++hits;
    if (coverage.cos_theta[i] < 0.5) {
      ++grazing;
      EXPECT_EQ(coverage.lit[i], 0);
    }
  }
  EXPECT_GT(grazing, 30u);
}

}  // namespace
}  // namespace shaderlamps
