#include "shaderlamps/pipeline/blend_job.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/blending/coverage.h"
#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/progress.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/pipeline/svg_plot.h"

namespace shaderlamps {

void WriteMethodScanline(const RayCaster& caster, const Box3d& bounds, const std::vector<std::string>& projector_names,
                         const std::vector<BlendEvaluator>& evaluators, double z, int samples, const std::string& out_dir) {
  SL_CHECK_EQ(evaluators.size(), 4u);
  const std::filesystem::path out = out_dir;
  const size_t num = projector_names.size();
  std::vector<double> xs;
  std::vector<std::vector<std::vector<double>>> weights(4, std::vector<std::vector<double>>(num));
  std::string csv = "x,y";
  for (BlendMethod method : AllBlendMethods()) {
    for (const std::string& name : projector_names) csv += "," + BlendMethodName(method) + "_" + name;
  }
  csv += "\n";
  for (int k = 0; k < samples; ++k) {
    const double x = bounds.min().x() + (k + 0.5) / samples * bounds.sizes().x();
    Ray ray;
    ray.origin = Vec3f(float(x), float(bounds.min().y() - 1.0), float(z));
    ray.direction = Vec3f::UnitY();
    const RayHit hit = caster.Intersect(ray);
    xs.push_back(x);
    csv += fmt::format("{:.6f}", x) + (hit.hit ? fmt::format(",{:.6f}", ray.origin.y() + hit.t) : ",");
    for (size_t m = 0; m < 4; ++m) {
      std::vector<double> w(num, std::nan(""));
      if (hit.hit) w = evaluators[m].WeightsAt((ray.origin + hit.t * ray.direction).cast<double>(), hit.normal.cast<double>());
      for (size_t p = 0; p < num; ++p) {
        weights[m][p].push_back(w[p]);
        csv += std::isfinite(w[p]) ? fmt::format(",{:.6f}", w[p]) : ",";
      }
    }
    csv += "\n";
  }
  WriteFileAtomically((out / "scanline.csv").string(), csv);
  static const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::vector<PlotPanel> panels;
  for (size_t m = 0; m < 4; ++m) {
    PlotPanel panel;
    panel.title = fmt::format("{} weights along z = {:.3f} m", BlendMethodName(AllBlendMethods()[m]), z);
    panel.x_label = "x (m)";
    panel.y_label = "weight";
    panel.y_min = 0;
    panel.y_max = 1.05;
    for (size_t p = 0; p < num; ++p) panel.series.push_back({projector_names[p], xs, weights[m][p], kColors[p % 6], false});
    panels.push_back(std::move(panel));
  }
  WriteFileAtomically((out / "scanline.svg").string(), RenderSvgPlot(panels));
}

BlendJobReport RunBlendJob(const Project& project, const BlendJobOptions& options) {
  SL_CHECK_MSG(!options.scanline_z || std::isfinite(*options.scanline_z), "RunBlendJob: a non-finite scanline_z");
  const std::filesystem::path out = options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw FileError(out.string(), "cannot create directory: " + ec.message());
  if (project.projectors.empty()) throw FileError(project.file, "has no projectors to blend");

  BlendJobReport report;
  const PhysicalScene scene = BuildPhysicalScene(project);
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);

  // Step 1: coverage of every projector.
  Timer timer;
  std::vector<Coverage> coverages;
  {
    ProgressReporter progress("coverage", static_cast<int64_t>(cameras.size()));
    CoverageOptions coverage_options;
    coverage_options.theta_max_deg = project.render.theta_max_deg;
    coverage_options.num_threads = options.num_threads;
    for (size_t p = 0; p < cameras.size(); ++p) {
      coverages.push_back(ComputeCoverageRayCast(*scene.caster, cameras[p], poses[p], coverage_options));
      progress.Advance();
    }
  }
  for (const std::string& warning : ProjectorsLightingNothing(project, coverages)) LogWarning("{}", warning);
  report.coverage_seconds = timer.ElapsedSeconds();
  std::vector<BlendProjector> projectors;
  for (size_t p = 0; p < cameras.size(); ++p) {
    projectors.push_back({cameras[p], poses[p], &coverages[p]});
    report.projector_names.push_back(project.projectors[p].name);
  }

  // Step 2: every method, keeping each one's weight function for the scanline.
  std::vector<BlendEvaluator> evaluators;
  ProgressReporter progress("weights", 4);
  for (BlendMethod method : AllBlendMethods()) {
    BlendWeightOptions blend_options = BlendWeightOptionsFor(project, method);
    blend_options.num_threads = options.num_threads;
    BlendEvaluator evaluator;
    const BlendResult result = ComputeBlendWeights(projectors, blend_options, &evaluator);
    report.methods.push_back({method, result.stats});
    if (method == options.method) {
      WriteWeightImages(out.string(), report.projector_names, result);
      for (size_t p = 0; p < projectors.size(); ++p) {
        const ProjectorBlend& b = result.projectors[p];
        Image8 overlap(b.overlap_count.width(), b.overlap_count.height(), 1);
        size_t lit = 0, shared = 0;
        for (size_t i = 0; i < overlap.values().size(); ++i) {
          const uint8_t count = b.overlap_count.values()[i];
          overlap.values()[i] = static_cast<uint8_t>(std::min(255, 60 * count));
          lit += count > 0;
          shared += count > 1;
        }
        report.lit_pixels.push_back(lit);
        report.overlap_pixels.push_back(shared);
        WritePng((out / ("overlap_" + report.projector_names[p] + ".png")).string(), overlap);
      }
    }
    evaluators.push_back(std::move(evaluator));
    progress.Advance();
  }
  progress.Finish();

  // Step 3: the scanline across the front.
  report.scanline_z = options.scanline_z.value_or(scene.bounds.min().z() + 0.2 * scene.bounds.sizes().z());
  WriteMethodScanline(*scene.caster, scene.bounds, report.projector_names, evaluators, report.scanline_z,
                      options.scanline_samples, out.string());

  nlohmann::json summary;
  summary["coverage_seconds"] = report.coverage_seconds;
  summary["scanline_z"] = report.scanline_z;
  for (const BlendMethodSummary& m : report.methods) {
    summary["methods"][BlendMethodName(m.method)] = {{"max_neighbour_change", m.stats.max_neighbour_change},
                                                     {"p99_neighbour_change", m.stats.p99_neighbour_change},
                                                     {"seconds", m.stats.seconds}};
  }
  for (size_t p = 0; p < report.lit_pixels.size(); ++p) {
    summary["projectors"][report.projector_names[p]] = {{"lit_pixels", report.lit_pixels[p]}, {"overlap_pixels", report.overlap_pixels[p]}};
  }
  WriteJsonFile((out / "blend.json").string(), summary);
  return report;
}

}  // namespace shaderlamps
