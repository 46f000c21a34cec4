// How close the perceived image is to the target, over the object pixels the viewer sees.
// Both images are divided by the target's white W (the 99th percentile of its luminance over
// the object), then:
//   psnr_db, ssim      on the sRGB-encoded images (clamped to [0, 1]), object pixels only;
//   delta_e_mean/p95   CIEDE2000 per pixel (CIELAB with W as L* = 100);
//   coverage           share of the object pixels that some projector lights above black;
//   seam_score         the 99th percentile, over object pixels at least one pixel away from a
//                      geometric edge (background, another object, or a depth jump above 2 %),
//                      of |grad log((Y_p + e) / (Y_t + e))| per pixel (central differences,
//                      e = 0.01 W): how sharply the perceived/target ratio changes across the
//                      surface, which blend seams and misregistration raise.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "shaderlamps/image/image.h"
#include "shaderlamps/simulate/simulator.h"

namespace shaderlamps {

struct ViewMetrics {
  double psnr_db = 0, ssim = 0, delta_e_mean = 0, delta_e_p95 = 0, seam_score = 0, coverage = 0;
  size_t object_pixels = 0;
  double white = 1.0;  // W (1 if no object pixel is seen), for previews at the same scale
};

// The six figures as metrics.json writes them (an infinite PSNR, for identical images, as 999).
nlohmann::json ViewMetricsToJson(const ViewMetrics& metrics);

// Optionally fills colour-mapped heat maps (ΔE 0..10, and log2 of the ratio -1..1). Where the
// view holds no object pixel the figures are 0 (object_pixels says so) and the maps black.
ViewMetrics CompareToTarget(const SimulationResult& perceived, const ImageF& target, ImageF* delta_e_heat_map = nullptr,
                            ImageF* ratio_heat_map = nullptr);

}  // namespace shaderlamps
