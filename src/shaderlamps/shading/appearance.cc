#include "shaderlamps/shading/appearance.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/image/procedural_texture.h"
#include "shaderlamps/image/texture_sampling.h"

namespace shaderlamps {

namespace {

// An EXR holds any float; a texture multiplies an albedo, so each value must be finite, at
// least 0 and within the renderer's half-float textures (65504).
void CheckAlbedoValues(const std::string& path, const ImageF& texture) {
  const int channels = texture.channels();
  for (size_t i = 0; i < texture.values().size(); ++i) {
    const float v = texture.values()[i];
    if (std::isfinite(v) && v >= 0.0f && v <= 65504.0f) continue;
    const size_t pixel = i / channels;
    throw FileError(path, fmt::format("pixel ({}, {}) channel {} is {}, expected a finite texture value in "
                                      "[0, 65504]",
                                      pixel % texture.width(), pixel / texture.width(), i % channels, v));
  }
}

// Refuses a texture of more than kMaxTextureSide texels per side, from its header's size.
void CheckTextureSize(const std::string& path, int width, int height) {
  if (width <= kMaxTextureSide && height <= kMaxTextureSide) return;
  throw FileError(path, fmt::format("is {}x{}, expected a texture of at most {} texels per side (what every OpenGL "
                                    "4.5 renderer holds): scale it down",
                                    width, height, kMaxTextureSide));
}

}  // namespace

std::shared_ptr<const ImageF> LoadTexture(const Project& project, const std::string& name, int builtin_size) {
  if (name.rfind("builtin:", 0) == 0) {
    return std::make_shared<ImageF>(*MakeProceduralTexture(name.substr(8), builtin_size));
  }
  const std::string path = project.Resolve(name);
  if (path.size() > 4 && path.substr(path.size() - 4) == ".exr") {
    const ExrHeader header = ReadExrHeader(path);
    CheckTextureSize(path, header.width, header.height);
    auto texture = std::make_shared<ImageF>(ReadExr(path));
    CheckAlbedoValues(path, *texture);
    return texture;
  }
  const PngHeader header = ReadPngHeader(path);
  CheckTextureSize(path, header.width, header.height);
  // Read at 16 bits: a 16-bit PNG keeps them (smooth gradients stay smooth in linear light);
  // an 8-bit one's codes come scaled by 257, which decode to the same values as code / 255.
  return std::make_shared<ImageF>(DecodeSrgb16(ReadPng16(path)));
}

ResolvedAppearance ResolveAppearance(const Project& project,
                                     const std::vector<std::vector<std::string>>& group_names,
                                     int builtin_texture_size) {
  ResolvedAppearance resolved;
  resolved.ambient = project.appearance.ambient;
  resolved.lights = project.appearance.lights;
  std::map<std::string, std::shared_ptr<const ImageF>> cache;
  auto load = [&](const std::string& name) {
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, LoadTexture(project, name, builtin_texture_size)).first;
    return it->second;
  };
  for (const std::vector<std::string>& groups : group_names) {
    std::vector<ResolvedMaterial> materials;
    for (const std::string& group : groups) {
      ResolvedMaterial m;
      m.group = group;
      for (const Material& given : project.appearance.materials) {
        if (given.group != group) continue;
        m.material.albedo = given.color;
        m.material.specular = given.specular;
        m.material.shininess = given.shininess;
        if (!given.texture.empty()) m.texture = load(given.texture);
      }
      materials.push_back(m);
    }
    resolved.materials.push_back(std::move(materials));
  }
  return resolved;
}

Vec3d AlbedoAt(const ResolvedMaterial& material, const Vec2d& uv) {
  if (!material.texture) return material.material.albedo;
  const auto texel = SampleTextureBilinear(*material.texture, uv.x(), uv.y());
  return material.material.albedo.cwiseProduct(Vec3d(texel[0], texel[1], texel[2]));
}

}  // namespace shaderlamps
