#include "shaderlamps/blending/distance_field.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

struct Grid {
  int w, h;
  std::vector<uint8_t> source, region, right, down;
  Grid(int w_, int h_) : w(w_), h(h_), source(w_ * h_, 0), region(w_ * h_, 1), right(w_ * h_, 0), down(w_ * h_, 0) {}
  std::vector<float> Solve() const { return ComputeObstacleDistance(w, h, source, region, right, down); }
};

TEST(ComputeObstacleDistance, OpenGroundIsWithinTheStatedBoundOfEuclidean) {
  Grid grid(101, 81);
  grid.source[40 * 101 + 50] = 1;
  const std::vector<float> d = grid.Solve();
  double lo = 10, hi = 0;
  for (int y = 0; y < 81; ++y) {
    for (int x = 0; x < 101; ++x) {
      const double euclid = std::hypot(x - 50, y - 40);
      if (euclid == 0) {
        EXPECT_EQ(d[y * 101 + x], 0.f);
        continue;
      }
      lo = std::min(lo, d[y * 101 + x] / euclid);
      hi = std::max(hi, d[y * 101 + x] / euclid);
    }
  }
  EXPECT_GE(lo, 0.9899);  // 7/5 / sqrt 2 on the diagonal
  EXPECT_LE(hi, 1.078);
  EXPECT_FLOAT_EQ(d[40 * 101 + 60], 10.f);  // axial: exact
}

TEST(ComputeObstacleDistance, PathsGoAroundAWallAndNotThroughIt) {
  // A vertical wall between columns 9 and 10 from row 0 to row 14 of a 20 x 20 grid; the
  // source is at (5, 0). The pixel (14, 0) just across the wall is reached around its end.
  Grid grid(20, 20);
  grid.source[5] = 1;
  for (int y = 0; y < 15; ++y) grid.right[y * 20 + 9] = 1;
  const std::vector<float> d = grid.Solve();
  // Around the end: the shortest path through pixel centres goes (5,0) -> (9,15) -> (10,15)
  // -> (14,0); the chamfer metric measures it within its bounds.
  const double around = 2 * std::hypot(4.0, 15.0) + 1.0;
  EXPECT_GE(d[14], 0.9899 * around);
  EXPECT_LE(d[14], 1.078 * around);
  EXPECT_FLOAT_EQ(d[9], 4.f);  // same side: straight
}

TEST(ComputeObstacleDistance, UnreachableAndOutsideRegionGetTheConstant) {
  Grid grid(10, 10);
  grid.source[0] = 1;
  for (int y = 0; y < 10; ++y) grid.right[y * 10 + 4] = 1;  // a full wall
  grid.region[99] = 0;
  const std::vector<float> d = grid.Solve();
  EXPECT_EQ(d[5], kUnreachableDistance);
  EXPECT_EQ(d[99], kUnreachableDistance);
  EXPECT_FLOAT_EQ(d[4], 4.f);
}

TEST(ComputeObstacleDistance, DiagonalsDoNotSlipThroughCorners) {
  // A diagonal line of blocked steps: (x, x) is cut from its right and lower neighbours.
  Grid grid(8, 8);
  grid.source[0] = 1;
  for (int i = 0; i < 8; ++i) {
    grid.right[i * 8 + i] = 1;
    grid.down[i * 8 + i] = 1;
  }
  const std::vector<float> d = grid.Solve();
  // Pixel (1, 0) is right of (0,0), across a blocked step, and every other way is cut too.
  EXPECT_EQ(d[1], kUnreachableDistance);
}

}  // namespace
}  // namespace shaderlamps
