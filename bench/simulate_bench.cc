// The digital twin at 640x480 with 2 projectors (1024x768 frames) on the palace, on 2
// threads: direct light only, and with one interreflection bounce at 16 samples per pixel.
// Issue targets: at most 1 s and at most 10 s.
#include <benchmark/benchmark.h>

#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/simulate/simulator.h"

namespace shaderlamps {
namespace {

void BM_SimulatePalace640x480(benchmark::State& state) {
  RayCaster caster;
  caster.AddMesh(MakePalace());
  caster.Commit();
  const SimulationScene scene{&caster, {0.8}, {}};
  const Image16 frame(1024, 768, 3, 40000);
  std::vector<TrueProjector> projectors;
  for (double x : {-1.3, 1.4}) {
    TrueProjector p;
    p.camera.width = 1024;
    p.camera.height = 768;
    p.camera.fx = p.camera.fy = 1500;
    p.camera.cx = 512;
    p.camera.cy = 384;
    p.proj_from_world = LookAt(Vec3d(x, -1.6, 1.2), Vec3d(0, 0, 0.1), Vec3d::UnitZ());
    p.response.max_intensity = 20;
    p.frame = &frame;
    projectors.push_back(p);
  }
  SimulatedCamera viewer;
  viewer.camera.width = 640;
  viewer.camera.height = 480;
  viewer.camera.fx = viewer.camera.fy = 900;
  viewer.camera.cx = 320;
  viewer.camera.cy = 240;
  viewer.cam_from_world = LookAt(Vec3d(0.3, -1.8, 0.9), Vec3d(0, 0, 0.12), Vec3d::UnitZ());
  SimulationOptions options;
  options.bounces = static_cast<int>(state.range(0));
  options.samples_per_pixel = 16;
  options.num_threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(SimulatePerceived(scene, projectors, viewer, options));
}
BENCHMARK(BM_SimulatePalace640x480)->ArgName("bounces")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace shaderlamps
