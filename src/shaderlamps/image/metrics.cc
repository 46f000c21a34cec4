#include "shaderlamps/image/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "shaderlamps/image/color.h"

namespace shaderlamps {
namespace {

void CheckInputs(const ImageF& a, const ImageF& b, const Image8* mask) {
  SL_CHECK_MSG(a.SameShape(b), "images {}x{}x{} and {}x{}x{} differ in shape", a.width(),
               a.height(), a.channels(), b.width(), b.height(), b.channels());
  if (mask != nullptr) {
    SL_CHECK(mask->width() == a.width() && mask->height() == a.height() && mask->channels() == 1);
  }
}

bool InMask(const Image8* mask, int x, int y) { return mask == nullptr || mask->at(x, y) != 0; }

// Separable Gaussian blur with clamped borders of one channel.
std::vector<double> Blur(const std::vector<double>& in, int width, int height) {
  constexpr int kRadius = 5;
  constexpr double kSigma = 1.5;
  double kernel[2 * kRadius + 1];
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) {
    kernel[i + kRadius] = std::exp(-0.5 * i * i / (kSigma * kSigma));
    sum += kernel[i + kRadius];
  }
  for (double& k : kernel) k /= sum;
  std::vector<double> tmp(in.size()), out(in.size());
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -kRadius; i <= kRadius; ++i) {
        const int xx = std::clamp(x + i, 0, width - 1);
        acc += kernel[i + kRadius] * in[size_t(y) * width + xx];
      }
      tmp[size_t(y) * width + x] = acc;
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -kRadius; i <= kRadius; ++i) {
        const int yy = std::clamp(y + i, 0, height - 1);
        acc += kernel[i + kRadius] * tmp[size_t(yy) * width + x];
      }
      out[size_t(y) * width + x] = acc;
    }
  }
  return out;
}

}  // namespace

double Psnr(const ImageF& a, const ImageF& b, const Image8* mask, double peak) {
  CheckInputs(a, b, mask);
  double sum_sq = 0;
  size_t count = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      if (!InMask(mask, x, y)) continue;
      for (int c = 0; c < a.channels(); ++c) {
        const double d = double(a.at(x, y, c)) - double(b.at(x, y, c));
        sum_sq += d * d;
        ++count;
      }
    }
  }
  SL_CHECK_MSG(count > 0, "PSNR over an empty mask");
  const double mse = sum_sq / double(count);
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

double Ssim(const ImageF& a, const ImageF& b, const Image8* mask, double peak) {
  CheckInputs(a, b, mask);
  const double c1 = (0.01 * peak) * (0.01 * peak);
  const double c2 = (0.03 * peak) * (0.03 * peak);
  const int w = a.width(), h = a.height();
  const size_t n = a.num_pixels();
  double total = 0;
  size_t count = 0;
  for (int c = 0; c < a.channels(); ++c) {
    std::vector<double> va(n), vb(n), aa(n), bb(n), ab(n);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * w + x;
        va[i] = a.at(x, y, c);
        vb[i] = b.at(x, y, c);
        aa[i] = va[i] * va[i];
        bb[i] = vb[i] * vb[i];
        ab[i] = va[i] * vb[i];
      }
    }
    const auto mu_a = Blur(va, w, h), mu_b = Blur(vb, w, h);
    const auto s_aa = Blur(aa, w, h), s_bb = Blur(bb, w, h), s_ab = Blur(ab, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!InMask(mask, x, y)) continue;
        const size_t i = size_t(y) * w + x;
        const double var_a = s_aa[i] - mu_a[i] * mu_a[i];
        const double var_b = s_bb[i] - mu_b[i] * mu_b[i];
        const double cov = s_ab[i] - mu_a[i] * mu_b[i];
        total += ((2 * mu_a[i] * mu_b[i] + c1) * (2 * cov + c2)) /
                 ((mu_a[i] * mu_a[i] + mu_b[i] * mu_b[i] + c1) * (var_a + var_b + c2));
        ++count;
      }
    }
  }
  SL_CHECK_MSG(count > 0, "SSIM over an empty mask");
  return total / double(count);
}

ImageF DeltaE2000Map(const ImageF& a, const ImageF& b, double white) {
  CheckInputs(a, b, nullptr);
  SL_CHECK_EQ(a.channels(), 3);
  ImageF out(a.width(), a.height(), 1);
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const Lab la = LinearSrgbToLab(a.at(x, y, 0), a.at(x, y, 1), a.at(x, y, 2), white);
      const Lab lb = LinearSrgbToLab(b.at(x, y, 0), b.at(x, y, 1), b.at(x, y, 2), white);
      out.at(x, y) = static_cast<float>(DeltaE2000(la, lb));
    }
  }
  return out;
}

}  // namespace shaderlamps
