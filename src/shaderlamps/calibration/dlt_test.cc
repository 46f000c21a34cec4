#include "shaderlamps/calibration/dlt.h"

#include <gtest/gtest.h>

#include "shaderlamps/calibration/synthetic.h"
#include "shaderlamps/geometry/projection_matrix.h"

namespace shaderlamps {
namespace {

TEST(EstimateProjectionMatrixDlt, RecoversNoiseFreeProjectorTo1e8) {
  SyntheticRigOptions options;
  options.skew = 1.5;
  const SyntheticRig rig = MakeSyntheticRig(options);
  const DltResult dlt = EstimateProjectionMatrixDlt(rig.fiducials);
  ASSERT_TRUE(dlt.P.has_value()) << dlt.failure;
  const auto decomposed = DecomposeProjectionMatrix(*dlt.P);
  ASSERT_TRUE(decomposed.has_value());
  const Mat3d K = rig.camera.K();
  EXPECT_LT((decomposed->K - K).norm() / K.norm(), 1e-8);
  const Vec3d centre = decomposed->cam_from_world.InverseOrigin();
  const Vec3d true_centre = rig.proj_from_world.InverseOrigin();
  EXPECT_LT((centre - true_centre).norm() / true_centre.norm(), 1e-8);
}

TEST(EstimateProjectionMatrixDlt, RefusesDegenerateInputWithAReason) {
  SyntheticRigOptions options;
  const SyntheticRig rig = MakeSyntheticRig(options);
  std::vector<Correspondence> five(rig.fiducials.begin(), rig.fiducials.begin() + 5);
  DltResult dlt = EstimateProjectionMatrixDlt(five);
  EXPECT_FALSE(dlt.P.has_value());
  EXPECT_EQ(dlt.failure, "no solution, because there are 5 correspondences and DLT needs at least 6");

  SyntheticRigOptions planar;
  planar.object = "wall_occluder";
  planar.coplanar = true;
  planar.offset = Vec3d(0.3, -1.5, 0.3);
  const SyntheticRig wall = MakeSyntheticRig(planar);
  dlt = EstimateProjectionMatrixDlt(wall.fiducials);
  EXPECT_FALSE(dlt.P.has_value());
  EXPECT_NE(dlt.failure.find("lie (nearly) on a plane"), std::string::npos) << dlt.failure;
  EXPECT_LT(dlt.point_spread_ratio, 1e-3);

  std::vector<Correspondence> line = rig.fiducials;
  for (size_t i = 0; i < line.size(); ++i) line[i].point_in_world = Vec3d(0.01 * i, 0.02 * i, 0.5);
  dlt = EstimateProjectionMatrixDlt(line);
  EXPECT_NE(dlt.failure.find("on a line"), std::string::npos) << dlt.failure;

  std::vector<Correspondence> pixels_on_line = rig.fiducials;
  for (size_t i = 0; i < pixels_on_line.size(); ++i) pixels_on_line[i].pixel = Vec2d(10.0 * i, 5.0 * i + 3);
  dlt = EstimateProjectionMatrixDlt(pixels_on_line);
  EXPECT_NE(dlt.failure.find("pixels lie (nearly) on a line"), std::string::npos) << dlt.failure;
}

}  // namespace
}  // namespace shaderlamps
