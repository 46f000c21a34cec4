#include <cstdio>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/geometry/preview_render.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/image/procedural_texture.h"
#include "shaderlamps/pipeline/demo_projects.h"
#include "shaderlamps/pipeline/evaluate_job.h"
#include "shaderlamps/render/gl_context.h"

namespace shaderlamps {

void PrintEvaluation(const ProjectEvaluation& e) {
  std::printf("\n%s\n", e.name.c_str());
  for (const CalibrationSummary& c : e.calibration) {
    std::printf("  calibration %-12s %zu/%zu inliers, RMS %.3f px, max %.3f px, centre %.1f mm from the truth\n",
                c.projector.c_str(), c.num_inliers, c.num_points, c.rms_px, c.max_px, 1e3 * c.centre_error_m);
  }
  std::printf("  %-8s %-8s %8s %7s %8s %8s %8s %9s\n", "method", "viewer", "PSNR dB", "SSIM", "dE mean", "dE p95", "seam", "coverage");
  for (const MethodEvaluation& m : e.methods) {
    for (size_t v = 0; v < m.viewers.size(); ++v) {
      const ViewMetrics& vm = m.viewers[v];
      std::printf("  %-8s %-8s %8.2f %7.4f %8.3f %8.3f %8.4f %9.3f\n", BlendMethodName(m.method).c_str(), e.viewers[v].c_str(),
                  vm.psnr_db, vm.ssim, vm.delta_e_mean, vm.delta_e_p95, vm.seam_score, vm.coverage);
    }
  }
  std::fflush(stdout);
}

int RunDemo(const DemoOptions& options) {
  CheckPathGiven("--out", options.out_dir);
  // The main job renders: a GL device that is not there fails before the objects are written.
  ChooseEglDevice(ListEglDevices(), GlDeviceFromEnvironment());
  const std::filesystem::path out = options.out_dir;
  const std::filesystem::path objects_dir = out / "objects";
  std::error_code ec;
  std::filesystem::create_directories(objects_dir, ec);
  if (ec) throw FileError(objects_dir.string(), "cannot create directory: " + ec.message());

  const int width = options.quick ? 320 : 640, height = options.quick ? 240 : 480;
  std::printf("%-14s %9s %9s %22s %10s %8s %s\n", "object", "triangles", "vertices",
              "size (m)", "area (m²)", "closed", "material groups");
  for (const std::string& name : BuiltinObjectNames()) {
    Timer timer;
    const TriangleMesh mesh = *MakeBuiltinObject(name);
    ExportMesh((objects_dir / (name + ".ply")).string(), mesh);
    ExportMesh((objects_dir / (name + ".obj")).string(), mesh);

    std::map<std::string, ImageF> textures;
    for (const std::string& group : mesh.material_names) {
      if (auto texture = MakeProceduralTexture(group, 256)) textures.emplace(group, std::move(*texture));
    }
    PinholeCamera camera;
    Rigid3d cam_from_world;
    FramePreviewCamera(mesh.Bounds(), width, height, &camera, &cam_from_world);
    const ImageF preview = RenderPreview(mesh, camera, cam_from_world, textures);
    WritePng((objects_dir / (name + "_preview.png")).string(), EncodeSrgb8(preview));

    const MeshTopology topo = AnalyzeTopology(mesh);
    const Vec3d size = mesh.Bounds().sizes();
    const bool closed = topo.num_boundary_edges == 0 && topo.num_nonmanifold_edges == 0;
    std::printf("%-14s %9zu %9zu %6.3f x %5.3f x %5.3f %10.4f %8s %s\n", name.c_str(),
                mesh.num_triangles(), mesh.num_vertices(), size.x(), size.y(), size.z(),
                mesh.SurfaceArea(), closed ? "yes" : "no",
                fmt::format("{}", fmt::join(mesh.material_names, ", ")).c_str());
    LogDebug("{}: generated, exported and previewed in {:.3f} s", name, timer.ElapsedSeconds());
  }
  std::fflush(stdout);
  LogInfo("wrote {}/<object>.ply, .obj and _preview.png", objects_dir.string());

  // The main job on the built-in projects: calibrate, blend, render, simulate, report.
  Timer total;
  DemoProjectOptions demo;
  demo.work_dir = out.string();
  demo.interreflection_samples = options.quick ? 4 : 16;
  std::vector<ProjectEvaluation> evaluations;
  EvaluateOptions evaluate;
  evaluate.out_dir = out.string();
  if (options.quick) {
    evaluate.projector_width = 256;
    evaluate.viewer_width = 160;
  }
  for (Project& project : MakeDemoProjects(demo)) {
    Timer timer;
    evaluations.push_back(RunEvaluateJob(project, evaluate));
    PrintEvaluation(evaluations.back());
    LogInfo("{}: evaluated in {:.1f} s", project.name, timer.ElapsedSeconds());
  }
  WriteReport(out.string(), evaluations, "shaderlamps demo");
  LogInfo("demo finished in {:.1f} s; open {}/index.html", total.ElapsedSeconds(), out.string());
  return 0;
}

}  // namespace shaderlamps
