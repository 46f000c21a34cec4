#include "shaderlamps/geometry/rigid3.h"

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(Rigid3d, ComposeAndInverse) {
  const Rigid3d b_from_a(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3d(1, 2, 3).normalized())),
                         Vec3d(0.1, -0.2, 0.3));
  const Rigid3d c_from_b(Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Vec3d::UnitZ())), Vec3d(1, 0, 0));
  const Vec3d p(0.4, 0.5, -0.6);
  EXPECT_LT(((c_from_b * b_from_a) * p - c_from_b * (b_from_a * p)).norm(), 1e-12);
  EXPECT_LT((b_from_a.Inverse() * (b_from_a * p) - p).norm(), 1e-12);
  const auto back = Rigid3d::FromMatrix4(b_from_a.ToMatrix4());
  ASSERT_TRUE(back.has_value());
  EXPECT_LT((back->ToMatrix4() - b_from_a.ToMatrix4()).norm(), 1e-12);
}

TEST(Rigid3d, FromMatrixRejectsNonRigid) {
  Mat4d m = Mat4d::Identity();
  m(0, 0) = 2;
  EXPECT_FALSE(Rigid3d::FromMatrix4(m).has_value());
  m = Mat4d::Identity();
  m(0, 0) = -1;  // a mirror
  EXPECT_FALSE(Rigid3d::FromMatrix4(m).has_value());
}

TEST(LookAt, CameraAxesFollowComputerVisionConvention) {
  // A camera at -y looking at the origin with z up: image right is +x, image down is -z.
  const Rigid3d cam_from_world = LookAt(Vec3d(0, -2, 0), Vec3d::Zero(), Vec3d::UnitZ());
  EXPECT_LT((cam_from_world * Vec3d::Zero() - Vec3d(0, 0, 2)).norm(), 1e-12);
  EXPECT_GT((cam_from_world * Vec3d(1, 0, 0)).x(), 0);
  EXPECT_GT((cam_from_world * Vec3d(0, 0, -1)).y(), 0);
  EXPECT_LT((cam_from_world.InverseOrigin() - Vec3d(0, -2, 0)).norm(), 1e-12);
  EXPECT_NEAR(cam_from_world.RotationMatrix().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace shaderlamps
