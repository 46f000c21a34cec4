#include "shaderlamps/simulate/view_metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "shaderlamps/core/check.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/colormap.h"
#include "shaderlamps/image/metrics.h"

namespace shaderlamps {
namespace {

double Luminance(const ImageF& image, int x, int y) {
  return 0.2126 * image.at(x, y, 0) + 0.7152 * image.at(x, y, 1) + 0.0722 * image.at(x, y, 2);
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(p / 100.0 * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

// The white W: the 99th percentile of the target's luminance over the mask's pixels (1 if
// the mask is empty).
double TargetWhite(const ImageF& target, const Image8& mask) {
  std::vector<double> luminances;
  for (int y = 0; y < target.height(); ++y) {
    for (int x = 0; x < target.width(); ++x) {
      if (mask.at(x, y)) luminances.push_back(Luminance(target, x, y));
    }
  }
  return luminances.empty() ? 1.0 : std::max(Percentile(luminances, 99.0), 1e-12);
}

}  // namespace

nlohmann::json ViewMetricsToJson(const ViewMetrics& m) {
  return {{"psnr_db", std::isfinite(m.psnr_db) ? m.psnr_db : 999.0}, {"ssim", m.ssim},
          {"delta_e_mean", m.delta_e_mean}, {"delta_e_p95", m.delta_e_p95},
          {"seam_score", m.seam_score}, {"coverage", m.coverage}};
}

ViewMetrics CompareToTarget(const SimulationResult& perceived, const ImageF& target, ImageF* delta_e_heat_map,
                            ImageF* ratio_heat_map) {
  const ImageF& image = perceived.image;
  SL_CHECK(image.SameShape(target));
  const int w = image.width(), h = image.height();
  ViewMetrics m;
  for (uint8_t v : perceived.object_mask.values()) m.object_pixels += v != 0;
  if (m.object_pixels == 0) {  // nothing to compare: black heat maps
    if (delta_e_heat_map) *delta_e_heat_map = ImageF(w, h, 3, 0.f);
    if (ratio_heat_map) *ratio_heat_map = ImageF(w, h, 3, 0.f);
    return m;
  }
  const double white = m.white = TargetWhite(target, perceived.object_mask);

  ImageF a(w, h, 3), b(w, h, 3);
  for (size_t i = 0; i < a.values().size(); ++i) {
    a.values()[i] = static_cast<float>(std::max(0.0, image.values()[i] / white));
    b.values()[i] = static_cast<float>(std::max(0.0, target.values()[i] / white));
  }
  const Image8& mask = perceived.object_mask;
  ImageF a_srgb(w, h, 3), b_srgb(w, h, 3);
  for (size_t i = 0; i < a.values().size(); ++i) {
    a_srgb.values()[i] = static_cast<float>(LinearToSrgb(a.values()[i]));
    b_srgb.values()[i] = static_cast<float>(LinearToSrgb(b.values()[i]));
  }
  m.psnr_db = Psnr(a_srgb, b_srgb, &mask);
  m.ssim = Ssim(a_srgb, b_srgb, &mask);
  const ImageF delta_e = DeltaE2000Map(a, b, 1.0);
  std::vector<double> des;
  size_t lit = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!mask.at(x, y)) continue;
      des.push_back(delta_e.at(x, y));
      lit += perceived.lit_mask.at(x, y);
    }
  }
  double sum = 0;
  for (double d : des) sum += d;
  m.delta_e_mean = sum / double(des.size());
  m.delta_e_p95 = Percentile(des, 95.0);
  m.coverage = double(lit) / double(m.object_pixels);

  // Seam score over interior object pixels.
  const double eps = 0.01;
  ImageF log_ratio(w, h, 1, 0.f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      log_ratio.at(x, y) = static_cast<float>(std::log((Luminance(a, x, y) + eps) / (Luminance(b, x, y) + eps)));
    }
  }
  auto interior = [&](int x, int y) {
    if (x < 1 || y < 1 || x >= w - 1 || y >= h - 1) return false;
    const double d = perceived.depth.at(x, y);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (!mask.at(x + dx, y + dy)) return false;
        if (std::abs(perceived.depth.at(x + dx, y + dy) - d) > 0.02 * d) return false;
      }
    }
    return true;
  };
  std::vector<double> gradients;
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      if (!interior(x, y)) continue;
      const double gx = 0.5 * (log_ratio.at(x + 1, y) - log_ratio.at(x - 1, y));
      const double gy = 0.5 * (log_ratio.at(x, y + 1) - log_ratio.at(x, y - 1));
      gradients.push_back(std::hypot(gx, gy));
    }
  }
  m.seam_score = Percentile(gradients, 99.0);

  if (delta_e_heat_map) {
    *delta_e_heat_map = ImageF(w, h, 3, 0.f);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!mask.at(x, y)) continue;
        const auto c = RampColor(delta_e.at(x, y) / 10.0);
        for (int k = 0; k < 3; ++k) delta_e_heat_map->at(x, y, k) = static_cast<float>(SrgbToLinear(c[k]));
      }
    }
  }
  if (ratio_heat_map) {
    *ratio_heat_map = ImageF(w, h, 3, 0.f);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!mask.at(x, y)) continue;
        // log2 ratio -1 (half as bright: blue) .. 0 (white) .. +1 (twice: red).
        const double t = std::clamp(log_ratio.at(x, y) / std::log(2.0), -1.0, 1.0);
        const Vec3d c = t < 0 ? Vec3d(1 + t, 1 + t, 1) : Vec3d(1, 1 - t, 1 - t);
        for (int k = 0; k < 3; ++k) ratio_heat_map->at(x, y, k) = static_cast<float>(SrgbToLinear(c[k]));
      }
    }
  }
  return m;
}

}  // namespace shaderlamps
