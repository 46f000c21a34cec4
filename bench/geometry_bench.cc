// Geometry throughput: Embree ray casting against the palace (21k triangles) on 1 and 2
// threads, mesh repair of the real Taj Mahal STL, and what the renderer's back-face culling
// sets up per closed mesh (IsClosedAndOutward, the mesh's own RayCaster) and asks per view
// whose eye is inside the mesh's bounds (IsOutsideSolids); and ImportMesh with Assimp's reader
// in a child process (the default) against the reader in the caller, same run.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/geometry/preview_render.h"
#include "shaderlamps/geometry/ray_caster.h"

namespace shaderlamps {
namespace {

void BM_PalaceClosestHit1024x768(benchmark::State& state) {
  const TriangleMesh palace = MakePalace();
  RayCaster caster;
  caster.AddMesh(palace);
  caster.Commit();
  PinholeCamera camera;
  Rigid3d cam_from_world;
  FramePreviewCamera(palace.Bounds(), 1024, 768, &camera, &cam_from_world);
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  std::vector<Ray> rays(size_t(1024) * 768);
  for (int y = 0; y < 768; ++y) {
    for (int x = 0; x < 1024; ++x) {
      Ray& ray = rays[size_t(y) * 1024 + x];
      ray.origin = world_from_cam.translation.cast<float>();
      ray.direction = (world_from_cam.rotation * camera.Unproject(Vec2d(x + 0.5, y + 0.5))).cast<float>();
    }
  }
  std::vector<RayHit> hits(rays.size());
  for (auto _ : state) {
    caster.IntersectBatch(rays, hits, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
  state.counters["Mrays/s"] = benchmark::Counter(double(rays.size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PalaceClosestHit1024x768)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// ImportMesh of the Taj Mahal STL (5,330 triangles) and of the palace written as OBJ (21.6k
// triangles); range(1) = 1: Assimp's reader in a child process (`isolate_reader`), 0: in the
// caller.
void BM_ImportMesh(benchmark::State& state) {
  std::string path = SL_SHARED_DATA_DIR "/taj/tajmahal.stl";
  double unit_scale = 0.001;
  if (state.range(0) == 1) {
    path = (std::filesystem::temp_directory_path() / "shaderlamps_bench_palace.obj").string();
    if (!std::filesystem::exists(path)) ExportMesh(path, MakePalace());
    unit_scale = 1.0;
  }
  const MeshImportOptions options{.unit_scale = unit_scale, .isolate_reader = state.range(1) == 1};
  for (auto _ : state) benchmark::DoNotOptimize(ImportMesh(path, options));
  state.SetLabel(std::string(state.range(0) == 1 ? "palace.obj" : "tajmahal.stl") +
                 (options.isolate_reader ? ", reader in a child process" : ", reader in the caller"));
}
BENCHMARK(BM_ImportMesh)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RepairTajMahal(benchmark::State& state) {
  const TriangleMesh original = ImportMesh(SL_SHARED_DATA_DIR "/taj/tajmahal.stl", {.unit_scale = 0.001});
  for (auto _ : state) {
    TriangleMesh mesh = original;
    benchmark::DoNotOptimize(RepairMesh(&mesh));
  }
}
BENCHMARK(BM_RepairTajMahal)->Unit(benchmark::kMillisecond);

void BM_PalaceIsClosedAndOutward(benchmark::State& state) {
  const TriangleMesh palace = MakePalace();
  for (auto _ : state) benchmark::DoNotOptimize(IsClosedAndOutward(palace));
}
BENCHMARK(BM_PalaceIsClosedAndOutward)->Unit(benchmark::kMillisecond);

void BM_PalaceSolidRayCaster(benchmark::State& state) {
  const TriangleMesh palace = MakePalace();
  for (auto _ : state) {
    RayCaster caster;
    caster.AddMesh(palace);
    caster.Commit();
    benchmark::DoNotOptimize(caster);
  }
}
BENCHMARK(BM_PalaceSolidRayCaster)->Unit(benchmark::kMillisecond);

// A point on the plinth between the hall and the +x edge (render_bench's lamp): inside the
// palace's bounds, outside its solid.
void BM_PalaceIsOutsideSolids(benchmark::State& state) {
  const TriangleMesh palace = MakePalace();
  RayCaster caster;
  caster.AddMesh(palace);
  caster.Commit();
  const Vec3d lamp(0.24, -0.1, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(IsOutsideSolids(caster, lamp));
}
BENCHMARK(BM_PalaceIsOutsideSolids)->Unit(benchmark::kMicrosecond);

void BM_MakePalace(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(MakePalace());
}
BENCHMARK(BM_MakePalace)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shaderlamps
