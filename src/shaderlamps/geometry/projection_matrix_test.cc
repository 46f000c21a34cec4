#include "shaderlamps/geometry/projection_matrix.h"

#include <random>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(DecomposeProjectionMatrix, RoundTripsRandomCamerasToRelative1e9) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Mat3d K;
    K << 800 + 800 * (u(rng) + 1), 2 * u(rng), 512 + 400 * u(rng), 0, 800 + 800 * (u(rng) + 1),
        384 + 500 * u(rng), 0, 0, 1;
    const Rigid3d cam_from_world(
        Eigen::Quaterniond(Eigen::AngleAxisd(3 * u(rng), Vec3d(u(rng), u(rng), u(rng)).normalized())),
        Vec3d(u(rng), u(rng), 2 + u(rng)));
    const Mat34d P = ComposeProjectionMatrix(K, cam_from_world);
    // Any nonzero scale, including negative, is the same camera.
    const double scale = (trial % 2 ? -1 : 1) * (0.01 + std::abs(u(rng)) * 100);
    const auto decomposed = DecomposeProjectionMatrix(scale * P);
    ASSERT_TRUE(decomposed.has_value());
    EXPECT_LT((decomposed->K - K).norm() / K.norm(), 1e-9) << trial;
    EXPECT_GT(decomposed->K(0, 0), 0);
    EXPECT_GT(decomposed->K(1, 1), 0);
    EXPECT_NEAR(decomposed->cam_from_world.RotationMatrix().determinant(), 1.0, 1e-12);
    const Mat34d again = ComposeProjectionMatrix(decomposed->K, decomposed->cam_from_world);
    EXPECT_LT((again - P).norm() / P.norm(), 1e-9) << trial;
    const auto centre = ProjectionCenter(P);
    ASSERT_TRUE(centre.has_value());
    EXPECT_LT((*centre - cam_from_world.InverseOrigin()).norm(), 1e-9);
  }
}

TEST(DecomposeProjectionMatrix, RejectsSingularAndNonFinite) {
  Mat34d P = Mat34d::Zero();
  P(0, 0) = P(1, 1) = 1;  // rank-2 left block
  EXPECT_FALSE(DecomposeProjectionMatrix(P).has_value());
  P(2, 2) = std::nan("");
  EXPECT_FALSE(DecomposeProjectionMatrix(P).has_value());
}

}  // namespace
}  // namespace shaderlamps
