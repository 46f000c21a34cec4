// The subcommands of the `shaderlamps` binary. Each returns the process exit code and throws
// InputError for bad input (main() prints it as one line and exits 1).
#pragma once

#include <optional>
#include <string>

#include "shaderlamps/geometry/mesh_io.h"

namespace shaderlamps {

struct InspectOptions {
  std::string path;  // a mesh file or a project .json
  bool json = false;
  MeshImportOptions import;
  bool closed_pieces_inward = false;  // a mesh's repair turns its closed pieces inward (a project's "closed_pieces")
};

struct DemoOptions {
  std::string out_dir = "out/demo";
  bool quick = false;
};

struct CalibrateCommandOptions {
  std::string points_file;
  std::string resolution = "1024x768";
  std::optional<std::string> intrinsics_file;  // pose only when given
  std::string output_file;
  bool fix_skew = false;
  bool fix_aspect_ratio = false;
  bool fix_principal_point = false;
  bool distortion = false;
  bool no_ransac = false;
  double threshold_px = 6.0;
  std::string name;
};

struct BlendCommandOptions {
  std::string project_file;
  std::string method = "paper";
  std::string out_dir = "out/blend";
  std::optional<double> scanline_z;
};

struct RenderCommandOptions {
  std::string project_file;
  std::string out_dir = "out/frames";
  std::string viewer;  // "x,y,z", empty: the project's first viewer
  std::optional<double> brightness;
  std::optional<int> frame_bits;  // 8 or 16; empty: the project's render.frame_bits
  std::string shadow_filter;      // tent or bilinear; empty: the project's render.shadow_filter
};

struct SimulateCommandOptions {
  std::string project_file;
  std::string frames_dir = "out/frames";
  std::string out_dir = "out/sim";
  bool any_frames = false;  // --any-frames: SimulateJobOptions::check_source off
};

struct EvaluateCommandOptions {
  std::string project_file;
  std::string out_dir = "out/evaluate";
  bool quick = false;
};

int RunInspect(const InspectOptions& options);
int RunEvaluate(const EvaluateCommandOptions& options);
int RunSimulate(const SimulateCommandOptions& options);
int RunRender(const RenderCommandOptions& options);
int RunBlend(const BlendCommandOptions& options);
int RunCalibrate(const CalibrateCommandOptions& options);
int RunDemo(const DemoOptions& options);

}  // namespace shaderlamps
