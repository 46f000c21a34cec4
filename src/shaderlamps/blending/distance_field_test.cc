#include "shaderlamps/blending/distance_field.h"

#include <cmath>
#include <functional>
#include <queue>
#include <random>
#include <utility>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

struct Grid {
  int w, h;
  std::vector<uint8_t> source, region, right, down;
  Grid(int w_, int h_)
      : w(w_), h(h_), source(w_ * h_, 0), region(w_ * h_, 1), right(w_ * h_, 0), down(w_ * h_, 0) {}
  std::vector<float> Solve(const ObstacleDistanceOptions& options = {},
                           ObstacleDistanceReport* report = nullptr) const {
    return ComputeObstacleDistance(w, h, source, region, right, down, options, report);
  }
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

// A second code path: Dijkstra with a binary heap on the same graph (8-neighbours, costs 5
// and 7, a diagonal only where both L-shaped detours are open), on random obstacles and
// regions with many sources, inner ones included.
std::vector<float> ReferenceDijkstra(const Grid& g) {
  const int w = g.w, h = g.h;
  auto open = [&](int x0, int y0, int x1, int y1) {  // axial step between neighbours
    if (x1 < 0 || y1 < 0 || x1 >= w || y1 >= h) return false;
    const int a = y0 * w + x0, b = y1 * w + x1;
    if (!g.region[a] || !g.region[b]) return false;
    if (y0 == y1) return !g.right[std::min(a, b)];
    return !g.down[std::min(a, b)];
  };
  std::vector<int> dist(w * h, -1);
  using Entry = std::pair<int, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (int i = 0; i < w * h; ++i) {
    if (g.source[i] && g.region[i]) heap.push({0, i});
  }
  while (!heap.empty()) {
    const auto [d, i] = heap.top();
    heap.pop();
    if (dist[i] >= 0) continue;
    dist[i] = d;
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        bool ok;
        if (dx == 0 || dy == 0) {
          ok = open(x, y, x + dx, y + dy);
        } else {
          ok = open(x, y, x + dx, y) && open(x + dx, y, x + dx, y + dy) && open(x, y, x, y + dy) &&
               open(x, y + dy, x + dx, y + dy);
        }
        if (ok) heap.push({d + (dx == 0 || dy == 0 ? 5 : 7), (y + dy) * w + x + dx});
      }
    }
  }
  std::vector<float> out(w * h, kUnreachableDistance);
  for (int i = 0; i < w * h; ++i) {
    if (dist[i] >= 0) out[i] = dist[i] / 5.0f;
  }
  return out;
}

// Each solver on `grid` against the reference: Dial's algorithm alone, the sweeps to the end
// however long, the sweeps cut short and Dial's algorithm after them, and the default.
void ExpectEverySolverEqualsDijkstra(const Grid& grid, int trial) {
  const std::vector<float> expected = ReferenceDijkstra(grid);
  struct Solver {
    const char* name;
    int max_sweep_rows_per_row;
    bool dial;  // expected report.dial, if not the default
  };
  for (const Solver& solver :
       {Solver{"dial", 0, true}, Solver{"sweeps", 1 << 30, false},
        Solver{"sweeps cut short", 1, true}, Solver{"default", -1, false}}) {
    ObstacleDistanceOptions options;
    if (solver.max_sweep_rows_per_row >= 0)
      options.max_sweep_rows_per_row = solver.max_sweep_rows_per_row;
    ObstacleDistanceReport report;
    const std::vector<float> actual = grid.Solve(options, &report);
    if (solver.max_sweep_rows_per_row >= 0) {
      EXPECT_EQ(report.dial, solver.dial) << solver.name << " trial " << trial;
    }
    for (size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(actual[i], expected[i]) << solver.name << " trial " << trial << " pixel " << i;
    }
  }
}

TEST(ComputeObstacleDistance, EqualsDijkstraOnRandomObstacles) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Grid grid(37 + trial, 23 + 2 * trial);
    std::bernoulli_distribution wall(0.15 + 0.01 * trial), hole(0.05),
        source(trial % 2 ? 0.002 : 0.05);
    std::uniform_int_distribution<int> blob(0, grid.w * grid.h - 1);
    for (size_t i = 0; i < grid.source.size(); ++i) {
      grid.right[i] = wall(rng);
      grid.down[i] = wall(rng);
      grid.region[i] = !hole(rng);
      grid.source[i] = source(rng) && grid.region[i];
    }
    // A few blocks of sources, so that some sources are surrounded by sources.
    for (int k = 0; k < 3; ++k) {
      const int c = blob(rng);
      for (int dy = 0; dy < 4; ++dy) {
        for (int dx = 0; dx < 4; ++dx) {
          const int x = c % grid.w + dx, y = c / grid.w + dy;
          if (x < grid.w && y < grid.h && grid.region[y * grid.w + x])
            grid.source[y * grid.w + x] = 1;
        }
      }
    }
    ExpectEverySolverEqualsDijkstra(grid, trial);
  }
}

TEST(ComputeObstacleDistance, EqualsDijkstraOnSparseObstacles) {
  // Few walls and sources on small grids: long paths that turn rarely, so that the later
  // sweeps change only a few pixels of a row (a sweep that skipped the pixels beside such a
  // change, one diagonal step away, fails here).
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    Grid grid(17 + trial % 50, 13 + (trial * 7) % 40);
    std::bernoulli_distribution wall(0.02 + 0.003 * (trial % 100)), hole(0.02 * (trial % 3)),
        source(trial % 2 ? 0.002 : 0.03);
    for (size_t i = 0; i < grid.source.size(); ++i) {
      grid.right[i] = wall(rng);
      grid.down[i] = wall(rng);
      grid.region[i] = !hole(rng);
      grid.source[i] = source(rng) && grid.region[i];
    }
    ExpectEverySolverEqualsDijkstra(grid, trial);
  }
}

// A spiral corridor: every turn sends the shortest paths back the way the sweeps came, so
// they need a pass per turn; to the end or handing over to Dial's algorithm, the result is
// exact.
TEST(ComputeObstacleDistance, SpiralNeedsManySweepsAndStaysExact) {
  Grid grid(61, 61);
  // Walls on the rings of a square spiral, with a gap at alternating ends.
  for (int ring = 1; ring < 30; ring += 2) {
    const int lo = ring, hi = 60 - ring;
    for (int k = lo; k <= hi; ++k) {
      grid.down[(lo - 1) * 61 + k] = 1;  // above the ring's top row
      grid.down[hi * 61 + k] = 1;        // below its bottom row
      grid.right[k * 61 + lo - 1] = 1;   // left of its left column
      grid.right[k * 61 + hi] = 1;       // right of its right column
    }
    // One gap per ring, alternately top-left and bottom-right.
    if ((ring / 2) % 2 == 0) {
      grid.down[(lo - 1) * 61 + lo + 1] = 0;
    } else {
      grid.down[hi * 61 + hi - 1] = 0;
    }
  }
  grid.source[0] = 1;
  const std::vector<float> expected = ReferenceDijkstra(grid);
  ObstacleDistanceReport sweeps, cut_short;
  ObstacleDistanceOptions unlimited, small_budget;
  unlimited.max_sweep_rows_per_row = 1 << 30;
  small_budget.max_sweep_rows_per_row = 4;
  EXPECT_EQ(grid.Solve(unlimited, &sweeps), expected);
  EXPECT_FALSE(sweeps.dial);
  EXPECT_GT(sweeps.passes, 10);
  EXPECT_GT(sweeps.rows_processed, 4u * 61) << sweeps.passes << " passes";
  EXPECT_EQ(grid.Solve(small_budget, &cut_short), expected);
  EXPECT_TRUE(cut_short.dial);
  EXPECT_EQ(grid.Solve(), expected);
  EXPECT_LT(expected[30 * 61 + 30], kUnreachableDistance)
      << "the centre should be reachable through the gaps";
}

}  // namespace
}  // namespace shaderlamps
