#include "shaderlamps/calibration/refine.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

namespace shaderlamps::internal {
namespace {

// The automatic derivatives of the reprojection residual agree with central differences.
TEST(ReprojectionResidual, DerivativesPassGradientChecker) {
  for (bool square : {false, true}) {
    auto* functor = new ReprojectionResidual{Vec3d(0.1, -0.2, 1.3), Vec2d(600, 420), 1.0, square};
    ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 7, 3, 3> cost(functor);
    double intrinsics[7] = {1500, 1490, 512, 700, 0.7, -0.05, 0.01};
    double rotation[3] = {0.1, -0.2, 0.05};
    double translation[3] = {0.02, 0.1, 0.4};
    std::vector<const double*> parameters = {intrinsics, rotation, translation};
    ceres::NumericDiffOptions numeric;
    const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
    ceres::GradientChecker checker(&cost, no_manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters.data(), 1e-6, &results)) << results.error_log;
  }
}

}  // namespace
}  // namespace shaderlamps::internal
