#include "shaderlamps/render/projector_view.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(MakeGlCameraMatrices, GlMatricesLandOnThePinholePixel) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double cy : {384.0, 700.0, 900.0, -150.0}) {  // far off-centre principal points too
    PinholeCamera camera;
    camera.width = 1024;
    camera.height = 768;
    camera.fx = 1500;
    camera.fy = 1480;
    camera.skew = 2.0;
    camera.cx = 530;
    camera.cy = cy;
    const Rigid3d cam_from_world = LookAt(Vec3d(0.3, -2.0, 0.8), Vec3d(0, 0, 0.2), Vec3d::UnitZ());
    const GlCameraMatrices m = MakeGlCameraMatrices(camera, cam_from_world, 0.5, 5.0);
    const Eigen::Matrix4f clip_from_world = m.ClipFromWorld().cast<float>();  // what GL gets
    for (int k = 0; k < 500; ++k) {
      const Vec3d point(0.5 * u(rng), 0.5 * u(rng), 0.2 + 0.4 * u(rng));
      const auto pixel = camera.Project(cam_from_world * point);
      ASSERT_TRUE(pixel.has_value());
      const Eigen::Vector4f clip = clip_from_world * point.cast<float>().homogeneous();
      const double ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
      // Viewport (0, 0, W, H): window x = u, window y (from the bottom) = H - v.
      const double window_u = 0.5 * (ndc_x + 1) * camera.width;
      const double window_v = camera.height - 0.5 * (ndc_y + 1) * camera.height;
      EXPECT_NEAR(window_u, pixel->x(), 1e-3);
      EXPECT_NEAR(window_v, pixel->y(), 1e-3);
      const double ndc_z = clip.z() / clip.w();
      EXPECT_GT(ndc_z, -1);
      EXPECT_LT(ndc_z, 1);
    }
  }
}

TEST(DepthRangeForBounds, EnclosesTheBox) {
  const Rigid3d cam_from_world = LookAt(Vec3d(0, -3, 1), Vec3d::Zero(), Vec3d::UnitZ());
  const Box3d box(Vec3d(-0.5, -0.5, 0), Vec3d(0.5, 0.5, 0.7));
  double near = 0, far = 0;
  DepthRangeForBounds(cam_from_world, box, &near, &far);
  for (int c = 0; c < 8; ++c) {
    const double z = (cam_from_world * box.corner(static_cast<Box3d::CornerType>(c))).z();
    EXPECT_GT(z, near);
    EXPECT_LT(z, far);
  }
}

// A point seen at window position (u, height - v) and camera depth z is rebuilt from the
// window ray, as frame.frag rebuilds the surface point from the geometry pass's depth.
TEST(WorldRayFromWindow, RebuildsThePointFromItsWindowPositionAndDepth) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  PinholeCamera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = 420;
  camera.fy = 410;
  camera.skew = 3.0;
  camera.cx = 150;
  camera.cy = 230;  // lens shift
  const Rigid3d cam_from_world = LookAt(Vec3d(0.3, -2.0, 0.8), Vec3d(0, 0, 0.2), Vec3d::UnitZ());
  const Mat3d world_ray = WorldRayFromWindow(camera, cam_from_world);
  const Vec3d centre = cam_from_world.InverseOrigin();
  for (int k = 0; k < 200; ++k) {
    const Vec3d point(0.5 * u(rng), 0.5 * u(rng), 0.2 + 0.4 * u(rng));
    const Vec3d in_cam = cam_from_world * point;
    const auto pixel = camera.Project(in_cam);
    ASSERT_TRUE(pixel.has_value());
    const Vec3d window(pixel->x(), camera.height - pixel->y(), 1.0);
    EXPECT_LT((centre + in_cam.z() * (world_ray * window) - point).norm(), 1e-9);
  }
}

// Every pixel a point of the box lands on lies in the rectangle, which is the projected
// corners' extent and a pixel or two more; a box around the camera gives the whole frame, a
// box beside the view an empty rectangle.
TEST(WindowRectOfBounds, HoldsEveryPixelTheBoxLandsOn) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  PinholeCamera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = 420;
  camera.fy = 410;
  camera.skew = 3.0;
  camera.cx = 150;
  const Box3d box(Vec3d(-0.3, -0.2, 0.0), Vec3d(0.25, 0.3, 0.5));
  for (double cy : {120.0, 230.0, -40.0}) {
    camera.cy = cy;
    for (const Vec3d& eye : {Vec3d(0.3, -2.0, 0.8), Vec3d(-1.0, 1.2, 0.4), Vec3d(0.05, -0.9, 0.3)}) {
      const Rigid3d cam_from_world = LookAt(eye, Vec3d(0, 0, 0.2), Vec3d::UnitZ());
      const WindowRect rect = WindowRectOfBounds(camera, cam_from_world, box);
      double u0 = 1e300, u1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int k = 0; k < 2000; ++k) {
        const Vec3d t(u(rng), u(rng), u(rng));
        Vec3d point = box.min() + t.cwiseProduct(box.sizes());
        if (k < 8) point = box.corner(static_cast<Box3d::CornerType>(k));
        const auto pixel = camera.Project(cam_from_world * point);
        ASSERT_TRUE(pixel.has_value());
        const double x = pixel->x(), y = camera.height - pixel->y();  // window coordinates
        u0 = std::min(u0, x), u1 = std::max(u1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        if (x < 0 || y < 0 || x > camera.width || y > camera.height) continue;
        EXPECT_GE(x, rect.x);
        EXPECT_LE(x, rect.x + rect.width);
        EXPECT_GE(y, rect.y);
        EXPECT_LE(y, rect.y + rect.height);
      }
      // Tight: a pixel or two beyond the extent, where the frame does not clip it.
      EXPECT_GE(rect.x, std::max(0.0, std::floor(u0) - 2));
      EXPECT_LE(rect.x + rect.width, std::min(double(camera.width), std::ceil(u1) + 2));
      EXPECT_GE(rect.y, std::max(0.0, std::floor(y0) - 2));
      EXPECT_LE(rect.y + rect.height, std::min(double(camera.height), std::ceil(y1) + 2));
      EXPECT_LT(rect.width * rect.height, camera.width * camera.height) << "the box should not fill the frame";
    }
  }
  const Rigid3d inside = LookAt(Vec3d(0, 0, 0.2), Vec3d(0, 1, 0.2), Vec3d::UnitZ());
  EXPECT_EQ(WindowRectOfBounds(camera, inside, box), (WindowRect{0, 0, camera.width, camera.height}));
  const Rigid3d beside = LookAt(Vec3d(-2, -2, 0.25), Vec3d(0, -2, 0.25), Vec3d::UnitZ());  // 45 degrees off
  const WindowRect away = WindowRectOfBounds(camera, beside, box);
  EXPECT_EQ(away.width * away.height, 0);
}

}  // namespace
}  // namespace shaderlamps
