#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <regex>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/pipeline/render_job.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

int RunRender(const RenderCommandOptions& options) {
  CheckPathGiven("--out", options.out_dir);
  RenderJobOptions job;
  job.out_dir = options.out_dir;
  job.brightness = options.brightness;
  if (options.brightness && !BrightnessInRange(*options.brightness)) {
    throw InputError("--brightness", fmt::format("expected {}, found {:g}", kBrightnessRange, *options.brightness));
  }
  if (!options.viewer.empty()) {
    const std::regex number(R"(\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*)");
    std::smatch m;
    if (!std::regex_match(options.viewer, m, number)) {
      throw InputError("--viewer", fmt::format("'{}' is not x,y,z (metres)", options.viewer));
    }
    try {
      job.viewer_position = Vec3d(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
    } catch (const std::exception&) {
      throw InputError("--viewer", fmt::format("'{}' is not x,y,z (metres)", options.viewer));
    }
    if (!IsWorldPosition(*job.viewer_position)) {
      throw InputError("--viewer", fmt::format("expected a position within {:g} m of the origin, found '{}'",
                                               kMaxWorldDistance, options.viewer));
    }
  }
  if (options.frame_bits && *options.frame_bits != 8 && *options.frame_bits != 16) {
    throw InputError("--frame-bits", fmt::format("expected 8 or 16, found {}", *options.frame_bits));
  }
  const std::optional<ShadowFilter> filter = ShadowFilterFromName(options.shadow_filter);
  if (!options.shadow_filter.empty() && !filter) {
    throw InputError("--shadow-filter", fmt::format("expected one of: {}, found '{}'", fmt::join(ShadowFilterNames(), ", "),
                                                    options.shadow_filter));
  }
  Project project = ReadProject(options.project_file);
  if (options.frame_bits) project.render.frame_bits = *options.frame_bits;
  if (filter) project.render.shadow_filter = *filter;
  const RenderJobReport report = RunRenderJob(project, job);
  std::printf("global brightness s = %.6g (%s)\n", report.brightness,
              report.automatic_brightness ? fmt::format("automatic, {}th percentile fits", project.render.clip_percentile).c_str() : "set");
  const bool any_shadows = std::any_of(project.appearance.lights.begin(), project.appearance.lights.end(),
                                       [](const VirtualLight& light) { return light.shadows; });
  if (any_shadows) {
    std::printf("shadow maps %d x %d texels (%s), %s filter\n", report.shadow_map_size, report.shadow_map_size,
                project.render.shadow_map_size ? "set" : "automatic, edges one pixel of the finest projector",
                ShadowFilterName(project.render.shadow_filter).c_str());
    for (const int light : report.cube_shadow_lights) {
      std::printf("light %d is among the objects: a cube map, 6 faces of %d x %d texels\n", light,
                  report.shadow_map_size, report.shadow_map_size);
    }
  }
  std::printf("%-16s %12s %16s\n", "projector", "lit pixels", "clipped pixels");
  for (const ProjectorFrame& f : report.frames) {
    std::printf("%-16s %12zu %9zu (%.2f%%)\n", f.name.c_str(), f.lit_pixels, f.clipped_pixels,
                100.0 * f.clipped_pixels / std::max<size_t>(f.lit_pixels, 1));
  }
  LogInfo("wrote {}/frame_<projector>.png, linear_<projector>.exr, weight_<projector>.exr, render.json ({})",
          options.out_dir, report.gl_description);
  return 0;
}

}  // namespace shaderlamps
