#include "shaderlamps/geometry/pinhole_camera.h"

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

PinholeCamera ProjectorWithLensShift() {
  PinholeCamera camera;
  camera.width = 1024;
  camera.height = 768;
  camera.fx = 1500;
  camera.fy = 1490;
  camera.skew = 0.5;
  camera.cx = 530;
  camera.cy = 760;  // projectors throw upwards: principal point near the bottom edge
  return camera;
}

TEST(PinholeCamera, PrincipalPointIsWhereTheAxisLands) {
  const PinholeCamera camera = ProjectorWithLensShift();
  const auto pixel = camera.Project(Vec3d(0, 0, 3));
  ASSERT_TRUE(pixel.has_value());
  EXPECT_NEAR(pixel->x(), 530, 1e-12);
  EXPECT_NEAR(pixel->y(), 760, 1e-12);
  EXPECT_FALSE(camera.Project(Vec3d(0, 0, -1)).has_value());
}

TEST(PinholeCamera, PixelCentresAreAtHalfIntegers) {
  // A camera with cx = width / 2 puts the optical axis on the boundary between the two
  // middle columns, i.e. at x = 512.0, the corner of pixel 512.
  PinholeCamera camera;
  camera.width = 1024;
  camera.height = 768;
  camera.fx = camera.fy = 1000;
  camera.cx = 512;
  camera.cy = 384;
  const Vec3d ray = camera.Unproject(Vec2d(512.5, 384.5));  // centre of pixel (512, 384)
  EXPECT_NEAR(ray.x(), 0.5 / 1000, 1e-15);
  EXPECT_NEAR(ray.y(), 0.5 / 1000, 1e-15);
}

TEST(PinholeCamera, UnprojectInvertsProjectWithDistortion) {
  PinholeCamera camera = ProjectorWithLensShift();
  camera.distortion = {-0.12, 0.03, 0.001, -0.0015};
  for (double x = -0.3; x <= 0.3; x += 0.1) {
    for (double y = -0.5; y <= 0.05; y += 0.11) {
      const Vec3d point(x, y, 1.0);
      const auto pixel = camera.Project(point * 2.5);
      ASSERT_TRUE(pixel.has_value());
      const Vec3d ray = camera.Unproject(*pixel);
      EXPECT_NEAR(ray.x(), x, 1e-10);
      EXPECT_NEAR(ray.y(), y, 1e-10);
    }
  }
}

TEST(PinholeCamera, KRoundTrip) {
  const PinholeCamera camera = ProjectorWithLensShift();
  const PinholeCamera back = PinholeCamera::FromK(camera.K() * 3.0, 1024, 768);
  EXPECT_DOUBLE_EQ(back.fx, camera.fx);
  EXPECT_DOUBLE_EQ(back.skew, camera.skew);
  EXPECT_DOUBLE_EQ(back.cy, camera.cy);
}

TEST(PinholeCamera, ScaledProjectsToTheScaledPixel) {
  // Pixel coordinates scale with the image (origin at the top-left corner), distortion or not.
  PinholeCamera camera = ProjectorWithLensShift();
  camera.distortion = {-0.1, 0.02, 0.001, -0.002};
  const PinholeCamera scaled = camera.Scaled(2.5, 2560, 1920);
  EXPECT_EQ(scaled.width, 2560);
  EXPECT_EQ(scaled.height, 1920);
  for (const Vec3d& point : {Vec3d(0.1, -0.2, 1.5), Vec3d(-0.4, 0.3, 2.0), Vec3d(0, 0, 1)}) {
    EXPECT_LT((*scaled.Project(point) - 2.5 * *camera.Project(point)).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace shaderlamps
