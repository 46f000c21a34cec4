// Blend weights with coverage given (the paper's method): 2 and 4 projectors around the wall
// with an occluder, at 1024x768 and 1920x1080, on 1 and 2 threads; one call as the `blend`
// command makes it, and repeated calls into the previous result with one workspace. The
// per_projector counter is the time divided by the projector count (in seconds). Issue
// target: at most 50 ms per 1920x1080 projector on one core.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "shaderlamps/blending/blend.h"
#include "shaderlamps/blending/distance_field.h"
#include "shaderlamps/geometry/builtin_objects.h"

namespace shaderlamps {
namespace {

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

struct Rig {
  RayCaster caster;
  std::vector<PinholeCamera> cameras;
  std::vector<Rigid3d> poses;
  std::vector<Coverage> coverages;
  std::vector<BlendProjector> projectors;
};

std::unique_ptr<Rig> MakeRig(int count, int width, int height) {
  auto rig = std::make_unique<Rig>();
  rig->caster.AddMesh(MakeWallOccluder());
  rig->caster.Commit();
  for (int p = 0; p < count; ++p) {
    const double x = count == 1 ? 0.0 : -0.8 + 1.6 * p / (count - 1);
    PinholeCamera camera;
    camera.width = width;
    camera.height = height;
    camera.fx = camera.fy = 1.37 * width;
    camera.cx = 0.5 * width;
    camera.cy = 0.78 * height;
    rig->cameras.push_back(camera);
    rig->poses.push_back(LookAt(Vec3d(x, -2.0, 0.5), Vec3d(0, 0, 0.2), Vec3d::UnitZ()));
  }
  for (int p = 0; p < count; ++p) rig->coverages.push_back(ComputeCoverageRayCast(rig->caster, rig->cameras[p], rig->poses[p]));
  for (int p = 0; p < count; ++p) rig->projectors.push_back({rig->cameras[p], rig->poses[p], &rig->coverages[p]});
  return rig;
}

// The rig of a benchmark's arguments: projectors, width (1024 or 1920, 4:3 or 16:9).
std::unique_ptr<Rig> MakeRig(const benchmark::State& state) {
  const int width = static_cast<int>(state.range(1));
  return MakeRig(static_cast<int>(state.range(0)), width, width == 1920 ? 1080 : 768);
}

// 2 and 4 projectors at 1024x768 and 1920x1080 on 1 and 2 threads.
void BlendArguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"projectors", "width", "threads"})
      ->ArgsProduct({{2, 4}, {1024, 1920}, {1, 2}})
      ->Unit(benchmark::kMillisecond)
      ->ComputeStatistics("min", Min)
      ->UseRealTime();
}

// One call as the `blend` command makes it: every buffer allocated afresh.
void BM_PaperWeights(benchmark::State& state) {
  const auto rig = MakeRig(state);
  const int count = int(rig->projectors.size());
  BlendWeightOptions options;
  options.num_threads = static_cast<int>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(ComputeBlendWeights(rig->projectors, options));
  state.counters["per_projector"] = benchmark::Counter(count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PaperWeights)->Apply(BlendArguments);

// Repeated calls with one BlendWorkspace into the previous result, as a runtime re-blending
// after a projector moved: no memory is allocated (or page-faulted) after the first call.
void BM_PaperWeightsReused(benchmark::State& state) {
  const auto rig = MakeRig(state);
  const int count = int(rig->projectors.size());
  BlendWeightOptions options;
  options.num_threads = static_cast<int>(state.range(2));
  BlendWorkspace workspace;
  BlendResult result;
  ComputeBlendWeightsInto(rig->projectors, options, &result, nullptr, &workspace);
  {
    // How much of each framebuffer is lit, and lit with overlap (reported as fractions).
    double lit = 0, overlap = 0;
    for (const ProjectorBlend& b : result.projectors) {
      for (uint8_t c : b.overlap_count.values()) {
        lit += c > 0;
        overlap += c > 1;
      }
    }
    const double pixels = double(count) * rig->cameras[0].width * rig->cameras[0].height;
    state.counters["lit"] = lit / pixels;
    state.counters["overlap"] = overlap / pixels;
  }
  double visibility = 0, distance = 0, weights = 0;
  for (auto _ : state) {
    ComputeBlendWeightsInto(rig->projectors, options, &result, nullptr, &workspace);
    benchmark::DoNotOptimize(result.projectors[0].weight.data());
    visibility += result.stats.visibility_seconds;
    distance += result.stats.distance_seconds;
    weights += result.stats.weights_seconds;
  }
  // The steps' share of an iteration, in seconds (BlendStats' step timers).
  for (const auto& [name, seconds] : {std::pair{"visibility", visibility}, {"distance", distance}, {"weights", weights}}) {
    state.counters[name] = benchmark::Counter(seconds, benchmark::Counter::kAvgIterations);
  }
  state.counters["per_projector"] = benchmark::Counter(count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PaperWeightsReused)->Apply(BlendArguments);

void BM_DistanceField1080p(benchmark::State& state) {
  const auto rig = MakeRig(2, 1920, 1080);
  const BlendResult result = ComputeBlendWeights(rig->projectors, {});
  const Coverage& c = rig->coverages[0];
  std::vector<uint8_t> source(c.lit.size());
  for (size_t i = 0; i < source.size(); ++i) source[i] = c.lit[i] && result.projectors[0].overlap_count.values()[i] == 1;
  const std::vector<uint8_t> no_blocks(c.lit.size(), 0);
  const std::vector<uint8_t> cells = MakeObstacleCells(1920, 1080, source, c.lit, no_blocks, no_blocks);
  std::vector<float> distance(cells.size());
  ObstacleDistanceWorkspace workspace;
  ObstacleDistanceOptions options;
  options.max_sweep_rows_per_row = static_cast<int>(state.range(0));
  ObstacleDistanceReport report;
  for (auto _ : state) {
    ComputeObstacleDistance(1920, 1080, cells.data(), distance.data(), &workspace, options, &report);
    benchmark::DoNotOptimize(distance.data());
  }
  state.counters["passes"] = report.passes;
  state.counters["rows"] = double(report.rows_processed);
  state.counters["dial"] = report.dial;
}
// The default solver (sweeps) and Dial's algorithm alone.
BENCHMARK(BM_DistanceField1080p)->ArgName("max_sweep_rows_per_row")->Arg(ObstacleDistanceOptions().max_sweep_rows_per_row)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shaderlamps
