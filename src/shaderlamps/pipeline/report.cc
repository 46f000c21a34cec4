// The static report of `shaderlamps evaluate` and `shaderlamps demo`: index.html with the
// images beside it (no scripts, no network), and metrics.json with the same figures.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/pipeline/evaluate_job.h"

namespace shaderlamps {
namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string Figure(const std::string& src, const std::string& caption) {
  // onload/onerror mark each image in the DOM, so a headless browser can tell they loaded.
  return fmt::format("<figure><img src=\"{}\" alt=\"{}\" onload=\"this.dataset.loaded=1\" "
                     "onerror=\"this.dataset.failed=1\"><figcaption>{}</figcaption></figure>\n",
                     Escape(src), Escape(caption), Escape(caption));
}

}  // namespace

void WriteReport(const std::string& out_dir, const std::vector<ProjectEvaluation>& evaluations, const std::string& title) {
  std::string html = fmt::format(R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{0}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1400px; color: #222; }}
h1 {{ font-size: 1.6em; }} h2 {{ border-bottom: 1px solid #ccc; margin-top: 2em; }} h3 {{ margin-top: 1.4em; }}
figure {{ display: inline-block; margin: 0 1em 1em 0; vertical-align: top; }}
figure img {{ max-width: 420px; border: 1px solid #ddd; background: #000; display: block; }}
figure.wide img {{ max-width: 760px; background: #fff; }}
figcaption {{ font-size: 0.85em; color: #555; }}
table {{ border-collapse: collapse; margin: 0.5em 0; }} td, th {{ border: 1px solid #ccc; padding: 3px 8px; text-align: right; }}
th {{ background: #f3f3f3; }} td:first-child, th:first-child {{ text-align: left; }}
.legend {{ display: inline-block; width: 240px; height: 14px; background: linear-gradient(to right, rgb(13,13,89), rgb(26,153,140), rgb(250,230,38)); vertical-align: middle; border: 1px solid #999; }}
.best {{ font-weight: bold; }}
</style></head><body>
<h1>{0}</h1>
<p>Each projector is calibrated from clicked fiducials, its frame is rendered (virtual appearance with the viewer as the
shading view, radiance adjustment, blend weights), and a physically based digital twin of the real set-up (the true
projectors, a 10&nbsp;% gain mismatch, interreflection) shows what a viewer sees, compared with the intended appearance.
Lower seam score and &Delta;E are better; higher PSNR and SSIM are better.</p>
)", Escape(title));
  nlohmann::json metrics;
  for (const ProjectEvaluation& e : evaluations) {
    const std::string d = e.dir + "/";
    html += fmt::format("<section id=\"{0}\"><h2>{0}</h2>\n<h3>Calibration</h3>\n<table><tr><th>projector</th><th>fiducials</th>"
                        "<th>inliers</th><th>RMS (px)</th><th>max (px)</th><th>centre error (mm)</th></tr>\n", Escape(e.name));
    nlohmann::json jscene;
    for (const CalibrationSummary& c : e.calibration) {
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{}</td></tr>\n", Escape(c.projector),
                          c.num_points, c.num_inliers, c.rms_px, c.max_px,
                          c.centre_error_m >= 0 ? fmt::format("{:.1f}", 1e3 * c.centre_error_m) : "-");
      jscene["calibration"][c.projector] = {{"rms_px", c.rms_px}, {"max_px", c.max_px}, {"num_points", c.num_points},
                                            {"num_inliers", c.num_inliers}, {"centre_error_m", c.centre_error_m}};
    }
    html += "</table>\n<h3>Projector frames (paper's blending, first viewer)</h3>\n";
    for (const std::string& p : e.projectors) html += Figure(d + "frame_" + p + ".png", "frame of " + p);
    html += "<h3>Blend weights (paper's method)</h3>\n<p>0 <span class=\"legend\"></span> 1</p>\n";
    for (const std::string& p : e.projectors) html += Figure(d + "weight_" + p + ".png", "weights of " + p);
    html += "<h3>Perceived versus target</h3>\n";
    for (const std::string& v : e.viewers) {
      html += Figure(d + "target_" + v + ".png", "target, viewer " + v);
      html += Figure(d + "perceived_paper_" + v + ".png", "perceived (paper), viewer " + v);
      html += Figure(d + "delta_e_" + v + ".png", "CIEDE2000, viewer " + v + " (0 to 10)");
      html += "<br>\n";
    }
    if (e.viewers.size() >= 2) {
      html += "<h3>The highlight follows the viewer</h3>\n";
      for (const std::string& v : e.viewers) html += Figure(d + "perceived_paper_" + v + ".png", "frames rendered for viewer " + v);
    }
    html += fmt::format("<h3>Blending methods along a scanline (z = {:.3f} m)</h3>\n", e.scanline_z);
    html += "<figure class=\"wide\"><img src=\"" + Escape(d + "scanline.svg") + "\" alt=\"scanline of the four methods\" "
            "onload=\"this.dataset.loaded=1\" onerror=\"this.dataset.failed=1\"><figcaption>"
            "weights of the four methods along a horizontal line across the front</figcaption></figure>\n";
    html += "<h3>Metrics per blending method</h3>\n<table><tr><th>method</th><th>viewer</th><th>PSNR (dB)</th><th>SSIM</th>"
            "<th>&Delta;E mean</th><th>&Delta;E p95</th><th>seam score</th><th>coverage</th><th>blend (s)</th>"
            "<th>render (s)</th><th>simulate (s)</th></tr>\n";
    for (const MethodEvaluation& m : e.methods) {
      const std::string method = BlendMethodName(m.method);
      for (size_t v = 0; v < m.viewers.size(); ++v) {
        const ViewMetrics& vm = m.viewers[v];
        html += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.2f}</td><td>{:.4f}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.4f}</td>"
                            "<td>{:.3f}</td><td>{:.2f}</td><td>{:.2f}</td><td>{:.2f}</td></tr>\n",
                            method, Escape(e.viewers[v]), vm.psnr_db, vm.ssim, vm.delta_e_mean, vm.delta_e_p95, vm.seam_score,
                            vm.coverage, m.blend_seconds, m.render_seconds, m.simulate_seconds);
        jscene["methods"][method]["viewers"][e.viewers[v]] = ViewMetricsToJson(vm);
      }
      jscene["methods"][method]["blend_seconds"] = m.blend_seconds;
      jscene["methods"][method]["render_seconds"] = m.render_seconds;
      jscene["methods"][method]["simulate_seconds"] = m.simulate_seconds;
      jscene["methods"][method]["max_neighbour_change"] = m.max_neighbour_change;
    }
    html += fmt::format("</table>\n<p>Calibration {:.2f} s, coverage {:.2f} s.</p>\n</section>\n", e.calibration_seconds,
                        e.coverage_seconds);
    jscene["calibration_seconds"] = e.calibration_seconds;
    jscene["coverage_seconds"] = e.coverage_seconds;
    metrics["scenes"][e.name] = jscene;
  }
  html += "</body></html>\n";
  WriteFileAtomically((std::filesystem::path(out_dir) / "index.html").string(), html);
  WriteJsonFile((std::filesystem::path(out_dir) / "metrics.json").string(), metrics);
}

}  // namespace shaderlamps
