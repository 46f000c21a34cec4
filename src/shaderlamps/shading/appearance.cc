#include "shaderlamps/shading/appearance.h"

#include <algorithm>
#include <cmath>

#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/image/procedural_texture.h"
#include "shaderlamps/image/texture_sampling.h"

namespace shaderlamps {

ResolvedAppearance ResolveAppearance(const Project& project,
                                     const std::vector<std::vector<std::string>>& group_names,
                                     int builtin_texture_size) {
  ResolvedAppearance resolved;
  resolved.ambient = project.appearance.ambient;
  resolved.lights = project.appearance.lights;
  std::map<std::string, std::shared_ptr<const ImageF>> cache;
  auto load = [&](const std::string& name) -> std::shared_ptr<const ImageF> {
    auto it = cache.find(name);
    if (it != cache.end()) return it->second;
    std::shared_ptr<const ImageF> image;
    if (name.rfind("builtin:", 0) == 0) {
      image = std::make_shared<ImageF>(*MakeProceduralTexture(name.substr(8), builtin_texture_size));
    } else {
      const std::string path = project.Resolve(name);
      if (path.size() > 4 && path.substr(path.size() - 4) == ".exr") {
        image = std::make_shared<ImageF>(ReadExr(path));
      } else {
        image = std::make_shared<ImageF>(DecodeSrgb8(ReadPng8(path)));
      }
    }
    cache.emplace(name, image);
    return image;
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
