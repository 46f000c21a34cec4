// The `shaderlamps` command line: one binary, one subcommand per job. Bad input is reported
// as one line "error: <file>[:line | : at /json/path]: <what was expected>" with exit code 1.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/logging.h"

int main(int argc, char** argv) {
  using namespace shaderlamps;
  CLI::App app{"shaderlamps: projectors as shader lamps (Raskar et al. 2001)", "shaderlamps"};
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages");
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors, no progress");

  InspectOptions inspect;
  std::string up_axis = "auto";
  CLI::App* inspect_cmd = app.add_subcommand("inspect", "Validate and summarise a mesh or a project.json");
  inspect_cmd->add_option("path", inspect.path, "Mesh file (OBJ, PLY, STL, glTF, ...) or project .json")->required();
  inspect_cmd->add_flag("--json", inspect.json, "Print the summary as JSON");
  inspect_cmd->add_option("--unit-scale", inspect.import.unit_scale, "Scale applied to mesh coordinates (0.001 for mm)");
  inspect_cmd->add_option("--up-axis", up_axis, "The file's up axis (auto: y for glTF/GLB, z otherwise)")
      ->check(CLI::IsMember({"auto", "z", "y"}));
  std::string closed_pieces = "outward";
  inspect_cmd
      ->add_option("--closed-pieces", closed_pieces,
                   "A mesh's closed pieces repaired to face outward, or inward (a room seen from inside), as a project "
                   "object's \"closed_pieces\"")
      ->check(CLI::IsMember({"outward", "inward"}));

  CalibrateCommandOptions calibrate;
  CLI::App* calibrate_cmd = app.add_subcommand("calibrate", "Calibrate a projector from fiducial clicks");
  calibrate_cmd->add_option("--points", calibrate.points_file, "Fiducials CSV (id,x,y,z,u,v[,weight])")->required();
  calibrate_cmd->add_option("--resolution", calibrate.resolution, "Projector resolution WIDTHxHEIGHT")->capture_default_str();
  calibrate_cmd->add_option("--intrinsics", calibrate.intrinsics_file, "Known intrinsics (JSON): estimate the pose only");
  calibrate_cmd->add_flag("--fix-skew", calibrate.fix_skew, "Keep skew at 0");
  calibrate_cmd->add_flag("--fix-aspect", calibrate.fix_aspect_ratio, "Square pixels (fy = fx)");
  calibrate_cmd->add_flag("--fix-principal-point", calibrate.fix_principal_point, "Do not refine cx, cy");
  calibrate_cmd->add_flag("--distortion", calibrate.distortion, "Estimate radial distortion k1, k2");
  calibrate_cmd->add_flag("--no-ransac", calibrate.no_ransac, "Use every fiducial in the linear estimate");
  calibrate_cmd->add_option("--threshold", calibrate.threshold_px, "Outlier threshold in pixels")->capture_default_str();
  calibrate_cmd->add_option("--name", calibrate.name, "Projector name (default: output file stem)");
  calibrate_cmd->add_option("-o,--output", calibrate.output_file, "Projector JSON to write")->required();

  BlendCommandOptions blend;
  CLI::App* blend_cmd = app.add_subcommand("blend", "Blend weights for every projector of a project");
  blend_cmd->add_option("project", blend.project_file, "Project .json")->required();
  blend_cmd->add_option("--method", blend.method, "paper | hard | edge | angle")->capture_default_str();
  blend_cmd->add_option("--out", blend.out_dir, "Output directory")->capture_default_str();
  blend_cmd->add_option("--scanline-z", blend.scanline_z, "Height (m) of the method-comparison scanline");

  RenderCommandOptions render;
  CLI::App* render_cmd = app.add_subcommand("render", "Render every projector's frame (OpenGL)");
  render_cmd->add_option("project", render.project_file, "Project .json")->required();
  render_cmd->add_option("--out", render.out_dir, "Output directory")->capture_default_str();
  render_cmd->add_option("--viewer", render.viewer, "Viewer position x,y,z (the shading view)");
  render_cmd->add_option("--brightness", render.brightness, "Global brightness s (default: automatic)");
  render_cmd->add_option("--frame-bits", render.frame_bits, "Bits per channel of the frames, 8 or 16 (default: the project's, 16)");
  render_cmd->add_option("--shadow-filter", render.shadow_filter,
                         "Shadow edges: tent or bilinear (one lookup, a coarser map; default: the project's, tent)");

  SimulateCommandOptions simulate;
  CLI::App* simulate_cmd = app.add_subcommand("simulate", "The digital twin: what the viewers see, against the target");
  simulate_cmd->add_option("project", simulate.project_file, "Project .json (its \"reality\" section is the true setup)")->required();
  simulate_cmd->add_option("--frames", simulate.frames_dir, "Frames from `shaderlamps render`")->capture_default_str();
  simulate_cmd->add_option("--out", simulate.out_dir, "Output directory")->capture_default_str();
  simulate_cmd->add_flag("--any-frames", simulate.any_frames,
                         "Measure the frames even where render.json says they were made from another project or "
                         "before an edit of this one");

  EvaluateCommandOptions evaluate;
  CLI::App* evaluate_cmd = app.add_subcommand("evaluate", "The whole pipeline with a report: calibrate, blend, render, simulate");
  evaluate_cmd->add_option("project", evaluate.project_file, "Project .json")->required();
  evaluate_cmd->add_option("--out", evaluate.out_dir, "Output directory (index.html, metrics.json)")->capture_default_str();
  evaluate_cmd->add_flag("--quick", evaluate.quick, "Reduced resolutions");

  DemoOptions demo;
  CLI::App* demo_cmd = app.add_subcommand("demo", "Run the main job on the built-in objects");
  demo_cmd->add_option("--out", demo.out_dir, "Output directory")->capture_default_str();
  demo_cmd->add_flag("--quick", demo.quick, "Reduced resolutions");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  SetLogLevel(quiet ? LogLevel::kWarning : verbose ? LogLevel::kDebug : LogLevel::kInfo);
  inspect.import.up_axis = *UpAxisFromName(up_axis);  // checked by IsMember above
  inspect.closed_pieces_inward = closed_pieces == "inward";

  try {
    if (*inspect_cmd) return RunInspect(inspect);
    if (*calibrate_cmd) return RunCalibrate(calibrate);
    if (*blend_cmd) return RunBlend(blend);
    if (*render_cmd) return RunRender(render);
    if (*simulate_cmd) return RunSimulate(simulate);
    if (*evaluate_cmd) return RunEvaluate(evaluate);
    if (*demo_cmd) return RunDemo(demo);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const CheckError& e) {
    std::fprintf(stderr, "internal error (please report): %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
