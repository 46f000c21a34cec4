#include "shaderlamps/render/projector_view.h"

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

}  // namespace
}  // namespace shaderlamps
