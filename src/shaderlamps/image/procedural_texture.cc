#include "shaderlamps/image/procedural_texture.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include "shaderlamps/image/color.h"

namespace shaderlamps {
namespace {

constexpr double kTau = 2 * std::numbers::pi;

// Integer hash -> [0, 1).
double Hash(int x, int y, int seed) {
  uint32_t h = static_cast<uint32_t>(x) * 374761393u + static_cast<uint32_t>(y) * 668265263u +
               static_cast<uint32_t>(seed) * 2147483647u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return (h & 0xFFFFFF) / double(0x1000000);
}

// Tileable value noise with `period` cells across [0, 1).
double ValueNoise(double u, double v, int period, int seed) {
  const double x = u * period, y = v * period;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto wrap = [period](int i) { return ((i % period) + period) % period; };
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double a = Hash(wrap(x0), wrap(y0), seed), b = Hash(wrap(x0 + 1), wrap(y0), seed);
  const double c = Hash(wrap(x0), wrap(y0 + 1), seed), d = Hash(wrap(x0 + 1), wrap(y0 + 1), seed);
  const double sx = smooth(fx), sy = smooth(fy);
  return (a * (1 - sx) + b * sx) * (1 - sy) + (c * (1 - sx) + d * sx) * sy;
}

double Fbm(double u, double v, int base_period, int octaves, int seed) {
  double sum = 0, amplitude = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise(u, v, base_period << o, seed + o);
    norm += amplitude;
    amplitude *= 0.5;
  }
  return sum / norm;
}

struct Rgb {
  double r, g, b;
};

Rgb Mix(const Rgb& a, const Rgb& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// Colours below are given in sRGB-encoded [0, 1] for readability and linearised on output.
Rgb Marble(double u, double v) {
  const double turbulence = Fbm(u, v, 4, 5, 11);
  const double veins = 0.5 + 0.5 * std::sin(kTau * (2 * u + v + 3.0 * turbulence));
  const double vein = std::pow(1.0 - std::abs(veins * 2 - 1), 8);
  return Mix({0.93, 0.92, 0.89}, {0.55, 0.55, 0.58}, 0.8 * vein);
}

Rgb Sandstone(double u, double v) {
  // Red sandstone tiles with light mortar lines (8 x 8 tiles, running bond).
  const int row = static_cast<int>(std::floor(v * 8));
  const double shifted = u * 8 + (row % 2 ? 0.5 : 0.0);
  const double fu = shifted - std::floor(shifted), fv = v * 8 - row;
  const bool mortar = fu < 0.05 || fv < 0.08;
  const double grain = Fbm(u, v, 16, 3, 23);
  return mortar ? Rgb{0.85, 0.80, 0.72} : Mix({0.66, 0.33, 0.25}, {0.78, 0.45, 0.33}, grain);
}

Rgb Dome(double u, double v) {
  // White with faint ribs every 1/16 turn and a darker band near the base.
  const double rib = std::pow(0.5 + 0.5 * std::cos(kTau * 16 * u), 20);
  const Rgb base = Mix({0.95, 0.94, 0.90}, {0.80, 0.80, 0.82}, 0.6 * rib);
  return v < 0.08 ? Mix(base, {0.55, 0.45, 0.30}, 0.8) : base;
}

Rgb Minaret(double u, double v) {
  // Horizontal bands, black inlay lines between white courses.
  const double course = v * 12 - std::floor(v * 12);
  const double noise = Fbm(u, v, 8, 3, 37);
  const Rgb stone = Mix({0.92, 0.91, 0.87}, {0.82, 0.81, 0.78}, noise);
  return course < 0.06 ? Rgb{0.15, 0.14, 0.13} : stone;
}

Rgb Inlay(double u, double v) {
  // Pietra dura: a lattice of diamonds with coloured stones on white.
  const double x = u * 8 - std::floor(u * 8) - 0.5, y = v * 8 - std::floor(v * 8) - 0.5;
  const double diamond = std::abs(x) + std::abs(y);
  if (diamond < 0.18) return {0.65, 0.12, 0.12};                 // carnelian
  if (diamond < 0.26) return {0.16, 0.40, 0.24};                 // jade
  if (std::abs(diamond - 0.45) < 0.03) return {0.12, 0.18, 0.45};  // lapis line
  return Marble(u, v);
}

Rgb Glaze(double u, double v) {
  // Celadon glaze with a darker ring pattern, for the vase.
  const double ring = 0.5 + 0.5 * std::sin(kTau * (10 * v + 0.3 * Fbm(u, v, 4, 3, 51)));
  const Rgb base = Mix({0.45, 0.62, 0.55}, {0.30, 0.45, 0.40}, std::pow(ring, 4));
  const double leaf = std::pow(0.5 + 0.5 * std::sin(kTau * (6 * u + 2 * v)), 30);
  return Mix(base, {0.85, 0.72, 0.35}, 0.8 * leaf);
}

Rgb Plaster(double u, double v) {
  const double n = Fbm(u, v, 8, 4, 61);
  return Mix({0.80, 0.78, 0.74}, {0.92, 0.90, 0.86}, n);
}

Rgb Checker(double u, double v) {
  const int cu = static_cast<int>(std::floor(u * 8)), cv = static_cast<int>(std::floor(v * 8));
  return (cu + cv) % 2 ? Rgb{0.9, 0.9, 0.9} : Rgb{0.2, 0.2, 0.2};
}

using TextureFunction = Rgb (*)(double, double);

struct NamedTexture {
  const char* name;
  TextureFunction function;
};

constexpr NamedTexture kTextures[] = {
    {"marble", Marble}, {"sandstone", Sandstone}, {"dome", Dome},     {"minaret", Minaret},
    {"inlay", Inlay},   {"glaze", Glaze},         {"plaster", Plaster}, {"checker", Checker},
};

}  // namespace

std::vector<std::string> ProceduralTextureNames() {
  std::vector<std::string> names;
  for (const auto& t : kTextures) names.push_back(t.name);
  return names;
}

std::optional<ImageF> MakeProceduralTexture(const std::string& name, int size) {
  SL_CHECK_GE(size, 8);
  for (const auto& t : kTextures) {
    if (name != t.name) continue;
    ImageF image(size, size, 3);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        // Texture v runs bottom to top (OpenGL/glTF UV convention); row 0 is the top.
        const double u = (x + 0.5) / size, v = 1.0 - (y + 0.5) / size;
        const Rgb c = t.function(u, v);
        image.at(x, y, 0) = static_cast<float>(SrgbToLinear(c.r));
        image.at(x, y, 1) = static_cast<float>(SrgbToLinear(c.g));
        image.at(x, y, 2) = static_cast<float>(SrgbToLinear(c.b));
      }
    }
    return image;
  }
  return std::nullopt;
}

}  // namespace shaderlamps
