// `shaderlamps blend`: coverage (CPU ray casting) and blend weights for every projector of a
// project, with every method compared. Writes into out_dir:
//   weight_<projector>.exr / .png   the chosen method's weights (float / 16-bit)
//   overlap_<projector>.png         how many projectors light each pixel's point (x 60)
//   scanline.csv / scanline.svg     the weights of all four methods along a horizontal line
//                                   (x, the surface's y there, then method_projector columns)
//                                   across the object's front at height scanline_z (paper
//                                   Figure 6 when the project is the wall with an occluder)
//   blend.json                      per method: smoothness figures and time
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/blending/blend.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

struct BlendJobOptions {
  std::string out_dir = "out/blend";
  BlendMethod method = BlendMethod::kPaper;
  // World height of the scanline, finite; default: 20 % up the objects' bounding box.
  std::optional<double> scanline_z;
  int scanline_samples = 400;
  int num_threads = 0;
};

struct BlendMethodSummary {
  BlendMethod method;
  BlendStats stats;
};

struct BlendJobReport {
  std::vector<std::string> projector_names;
  std::vector<size_t> lit_pixels, overlap_pixels;
  std::vector<BlendMethodSummary> methods;
  double coverage_seconds = 0;
  double scanline_z = 0;
};

BlendJobReport RunBlendJob(const Project& project, const BlendJobOptions& options);

// scanline.csv and scanline.svg in out_dir: the weights of the four methods (evaluators in
// AllBlendMethods() order) along the line at height z across the front of `bounds`, sampled
// by rays along +y.
void WriteMethodScanline(const RayCaster& caster, const Box3d& bounds, const std::vector<std::string>& projector_names,
                         const std::vector<BlendEvaluator>& evaluators, double z, int samples, const std::string& out_dir);

}  // namespace shaderlamps
