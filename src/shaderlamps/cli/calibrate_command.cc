#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "shaderlamps/calibration/calibrate.h"
#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

int RunCalibrate(const CalibrateCommandOptions& options) {
  CheckPathGiven("--points", options.points_file);
  CheckPathGiven("--output", options.output_file);
  std::smatch match;
  const std::regex resolution_pattern(R"((\d{1,5})x(\d{1,5}))");
  if (!std::regex_match(options.resolution, match, resolution_pattern)) {
    throw InputError("--resolution", fmt::format("'{}' is not WIDTHxHEIGHT (e.g. 1024x768)", options.resolution));
  }
  const int width = std::stoi(match[1]), height = std::stoi(match[2]);
  if (width <= 0 || height <= 0) throw InputError("--resolution", "width and height must be > 0");

  if (!(std::isfinite(options.threshold_px) && options.threshold_px > 0)) {
    throw InputError("--threshold", fmt::format("expected a finite number of pixels > 0, found {}", options.threshold_px));
  }
  if (options.intrinsics_file) CheckPathGiven("--intrinsics", *options.intrinsics_file);
  // The name goes into the projector file, and from a project into file names.
  const std::string name = options.name.empty() ? std::filesystem::path(options.output_file).stem().string() : options.name;
  if (!IsUsableInFileNames(name)) {
    throw InputError(options.name.empty() ? "--output" : "--name",
                     fmt::format("the projector's name {} cannot be part of a file name ({}){}", nlohmann::json(name).dump(),
                                 kFileNameRule, options.name.empty() ? ": pass --name" : ""));
  }

  const std::vector<Correspondence> fiducials = ReadFiducialsCsv(options.points_file);
  CalibrationOptions calibration;
  calibration.fix_skew = options.fix_skew;
  calibration.fix_aspect_ratio = options.fix_aspect_ratio;
  calibration.fix_principal_point = options.fix_principal_point;
  calibration.estimate_distortion = options.distortion;
  calibration.use_ransac = !options.no_ransac;
  calibration.inlier_threshold_px = options.threshold_px;
  if (options.intrinsics_file) {
    // A projector object ({"intrinsics": {...}, ...}) or a bare intrinsics object.
    const nlohmann::json json = ReadJsonFile(*options.intrinsics_file);
    const JsonReader root(json, *options.intrinsics_file);
    root.ExpectObject();
    calibration.known_intrinsics = root.Has("intrinsics")
                                       ? IntrinsicsFromJson(root.Child("intrinsics"), width, height)
                                       : IntrinsicsFromJson(root, width, height);
  }
  const std::string problem = calibration.Check();
  if (!problem.empty()) throw InputError("calibrate", problem);

  const CalibrationResult result = CalibrateProjector(fiducials, width, height, calibration);
  // A failure is said once, on stderr, as every error is.
  if (!result.report.success) throw FileError(options.points_file, "calibration failed: " + result.report.failure);
  std::printf("%s", result.report.BriefReport().c_str());
  if (IsLogEnabled(LogLevel::kDebug)) {
    for (const FiducialResidual& p : result.report.points) {
      LogDebug("  {:>8} line {:>4}  residual {:8.3f} px {}", p.id, p.line, p.residual_px, p.inlier ? "" : "(outlier)");
    }
  }

  Projector projector;
  projector.name = name;
  projector.width = width;
  projector.height = height;
  projector.intrinsics = *result.camera;
  projector.proj_from_world = *result.proj_from_world;
  projector.fiducials_file = options.points_file;
  projector.report = result.report.ToJson();
  // What is written must be a projector a project can hold: a solution beyond ReadProject's
  // checks is a failed calibration, not a file no job can read.
  CheckCalibratedProjector(projector, options.output_file);
  WriteJsonFile(options.output_file, ProjectorToJson(projector));
  LogInfo("wrote {}", options.output_file);
  return 0;
}

}  // namespace shaderlamps
