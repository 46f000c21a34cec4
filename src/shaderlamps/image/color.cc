#include "shaderlamps/image/color.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shaderlamps {
namespace {

constexpr double kPi = std::numbers::pi;

double Degrees(double radians) { return radians * 180.0 / kPi; }
double Radians(double degrees) { return degrees * kPi / 180.0; }

bool IsAlphaChannel(int channels, int c) {
  return (channels == 2 && c == 1) || (channels == 4 && c == 3);
}

}  // namespace

double SrgbToLinear(double encoded) {
  const double v = std::clamp(encoded, 0.0, 1.0);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double LinearToSrgb(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

Lab LinearSrgbToLab(double r, double g, double b, double white_luminance) {
  // sRGB (D65) -> XYZ, IEC 61966-2-1.
  const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  // D65 reference white, Y = 1.
  constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;
  auto f = [](double t) {
    constexpr double kDelta = 6.0 / 29.0;
    return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
  };
  const double fx = f(x / (kXn * white_luminance));
  const double fy = f(y / (kYn * white_luminance));
  const double fz = f(z / (kZn * white_luminance));
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

double DeltaE2000(const Lab& lab1, const Lab& lab2) {
  // Step 1: C'_i and h'_i (Sharma et al. eq. 2-7).
  const double c1 = std::hypot(lab1.a, lab1.b);
  const double c2 = std::hypot(lab2.a, lab2.b);
  const double c_mean = 0.5 * (c1 + c2);
  const double c_mean7 = std::pow(c_mean, 7);
  const double g = 0.5 * (1.0 - std::sqrt(c_mean7 / (c_mean7 + std::pow(25.0, 7))));
  const double a1p = (1.0 + g) * lab1.a;
  const double a2p = (1.0 + g) * lab2.a;
  const double c1p = std::hypot(a1p, lab1.b);
  const double c2p = std::hypot(a2p, lab2.b);
  auto hue = [](double b, double ap) {
    if (b == 0 && ap == 0) return 0.0;
    double h = Degrees(std::atan2(b, ap));
    return h < 0 ? h + 360.0 : h;
  };
  const double h1p = hue(lab1.b, a1p);
  const double h2p = hue(lab2.b, a2p);

  // Step 2: ΔL', ΔC', ΔH' (eq. 8-12).
  const double delta_lp = lab2.L - lab1.L;
  const double delta_cp = c2p - c1p;
  double delta_hp = 0;
  if (c1p * c2p != 0) {
    delta_hp = h2p - h1p;
    if (delta_hp > 180) delta_hp -= 360;
    else if (delta_hp < -180) delta_hp += 360;
  }
  const double delta_big_hp = 2.0 * std::sqrt(c1p * c2p) * std::sin(Radians(delta_hp / 2.0));

  // Step 3: the weighting functions (eq. 13-22).
  const double lp_mean = 0.5 * (lab1.L + lab2.L);
  const double cp_mean = 0.5 * (c1p + c2p);
  double hp_mean = h1p + h2p;
  if (c1p * c2p != 0) {
    if (std::abs(h1p - h2p) <= 180) hp_mean = 0.5 * (h1p + h2p);
    else if (h1p + h2p < 360) hp_mean = 0.5 * (h1p + h2p + 360);
    else hp_mean = 0.5 * (h1p + h2p - 360);
  }
  const double t = 1.0 - 0.17 * std::cos(Radians(hp_mean - 30)) +
                   0.24 * std::cos(Radians(2 * hp_mean)) +
                   0.32 * std::cos(Radians(3 * hp_mean + 6)) -
                   0.20 * std::cos(Radians(4 * hp_mean - 63));
  const double delta_theta = 30.0 * std::exp(-std::pow((hp_mean - 275.0) / 25.0, 2));
  const double cp_mean7 = std::pow(cp_mean, 7);
  const double r_c = 2.0 * std::sqrt(cp_mean7 / (cp_mean7 + std::pow(25.0, 7)));
  const double l50 = (lp_mean - 50) * (lp_mean - 50);
  const double s_l = 1.0 + 0.015 * l50 / std::sqrt(20.0 + l50);
  const double s_c = 1.0 + 0.045 * cp_mean;
  const double s_h = 1.0 + 0.015 * cp_mean * t;
  const double r_t = -std::sin(Radians(2 * delta_theta)) * r_c;

  const double dl = delta_lp / s_l, dc = delta_cp / s_c, dh = delta_big_hp / s_h;
  return std::sqrt(dl * dl + dc * dc + dh * dh + r_t * dc * dh);
}

Image8 EncodeSrgb8(const ImageF& linear) {
  Image8 out(linear.width(), linear.height(), linear.channels());
  const int channels = linear.channels();
  for (size_t i = 0; i < linear.values().size(); ++i) {
    const double v = linear.values()[i];
    const double encoded = IsAlphaChannel(channels, static_cast<int>(i % channels))
                               ? std::clamp(v, 0.0, 1.0)
                               : LinearToSrgb(std::isfinite(v) ? v : 0.0);
    out.values()[i] = static_cast<uint8_t>(std::lround(encoded * 255.0));
  }
  return out;
}

Image8 EncodeSrgb8(const ImageF& linear, double scale) {
  ImageF scaled = linear;
  const int channels = linear.channels();
  for (size_t i = 0; i < scaled.values().size(); ++i) {
    if (!IsAlphaChannel(channels, static_cast<int>(i % channels))) scaled.values()[i] = static_cast<float>(scaled.values()[i] * scale);
  }
  return EncodeSrgb8(scaled);
}

namespace {
// sRGB code values of `max_code` full scale to linear; alpha channels linearly.
template <typename T>
ImageF DecodeSrgb(const Image<T>& encoded, double max_code) {
  ImageF out(encoded.width(), encoded.height(), encoded.channels());
  const int channels = encoded.channels();
  for (size_t i = 0; i < encoded.values().size(); ++i) {
    const double v = encoded.values()[i] / max_code;
    out.values()[i] = static_cast<float>(
        IsAlphaChannel(channels, static_cast<int>(i % channels)) ? v : SrgbToLinear(v));
  }
  return out;
}
}  // namespace

ImageF DecodeSrgb8(const Image8& encoded) { return DecodeSrgb(encoded, 255.0); }
ImageF DecodeSrgb16(const Image16& encoded) { return DecodeSrgb(encoded, 65535.0); }

Image8 RoundTo8Bit(const Image16& image) {
  Image8 out(image.width(), image.height(), image.channels());
  // (v + 128) / 257 in integers is round(v / 257): v / 257 is never exactly half way.
  for (size_t i = 0; i < out.values().size(); ++i) out.values()[i] = static_cast<uint8_t>((image.values()[i] + 128u) / 257u);
  return out;
}

Image8 DitherTo8Bit(const Image16& image) {
  static constexpr unsigned kBayer[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  Image8 out(image.width(), image.height(), image.channels());
  const int channels = image.channels();
  for (int y = 0; y < image.height(); ++y) {
    const uint16_t* from = image.row(y);
    uint8_t* to = out.row(y);
    for (int x = 0; x < image.width(); ++x) {
      // floor(v / 257 + (2b + 1) / 32) in integers: the threshold (b + 1/2) / 16 of the cell.
      const unsigned offset = 257u * (2u * kBayer[y % 4][x % 4] + 1u);
      for (int c = 0; c < channels; ++c) {
        to[x * channels + c] = static_cast<uint8_t>((32u * from[x * channels + c] + offset) / 8224u);
      }
    }
  }
  return out;
}

Image16 WidenTo16Bit(const Image8& image) {
  Image16 out(image.width(), image.height(), image.channels());
  for (size_t i = 0; i < out.values().size(); ++i) out.values()[i] = static_cast<uint16_t>(image.values()[i] * 257u);
  return out;
}

}  // namespace shaderlamps
