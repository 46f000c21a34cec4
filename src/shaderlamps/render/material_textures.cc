#include "shaderlamps/render/material_textures.h"

#include <algorithm>
#include <map>
#include <string>
#include <tuple>

#include <fmt/format.h>

namespace shaderlamps {
namespace {

// Uploads `material`'s base colour (its albedo times its texture) into `layer` of `array` (of
// the texture's size): the image's bottom row at t = 0. One call per row, as GL has no
// negative row stride, through a row of RGB floats.
void UploadLayer(const ResolvedMaterial& material, GLuint array, int layer) {
  const ImageF& image = *material.texture;
  const Vec3d& albedo = material.material.albedo;
  std::vector<float> row(static_cast<size_t>(image.width()) * 3);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      for (int c = 0; c < 3; ++c) {
        row[3 * x + c] = static_cast<float>(albedo[c] * image.at(x, y, image.channels() < 3 ? 0 : c));
      }
    }
    glTextureSubImage3D(array, 0, 0, image.height() - 1 - y, layer, image.width(), 1, 1, GL_RGB, GL_FLOAT, row.data());
  }
}

void SetFiltering(GLuint texture) {
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_REPEAT);
}

}  // namespace

int MaterialTextures::MaxDeferredGroups() {
  GLint units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
  return std::clamp(units - static_cast<int>(kFirstDeferredUnit), 0, kMaxDeferredGroups);
}

MaterialTextures::MaterialTextures(const std::vector<std::vector<const ResolvedMaterial*>>& materials,
                                   int max_deferred_groups) {
  GLint max_layers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  // Each distinct (texture, albedo)'s group and layer, groups by size in the order of first
  // use (a size with more layers than an array holds takes several groups).
  using Key = std::tuple<const ImageF*, double, double, double>;
  std::map<Key, Placement> layer_of;
  // Each material's entry of layer_of (map values stay where they are), null for none.
  std::vector<std::vector<const Placement*>> layer_of_material(materials.size());
  for (size_t m = 0; m < materials.size(); ++m) {
    for (const ResolvedMaterial* material : materials[m]) {
      const Placement* placement = nullptr;
      const ImageF* image = material->texture.get();
      if (image != nullptr) {
        const Vec3d& albedo = material->material.albedo;
        const Key key{image, albedo.x(), albedo.y(), albedo.z()};
        auto it = layer_of.find(key);
        if (it == layer_of.end()) {
          auto group = std::find_if(groups_.begin(), groups_.end(), [&](const Group& g) {
            return g.width == image->width() && g.height == image->height() && static_cast<GLint>(g.layers.size()) < max_layers;
          });
          if (group == groups_.end()) {
            groups_.emplace_back();
            groups_.back().width = image->width();
            groups_.back().height = image->height();
            group = groups_.end() - 1;
          }
          group->layers.push_back(material);
          Placement fresh;
          fresh.group = static_cast<int>(group - groups_.begin());
          fresh.layer = static_cast<int>(group->layers.size()) - 1;
          it = layer_of.emplace(key, fresh).first;
        }
        placement = &it->second;
      }
      layer_of_material[m].push_back(placement);
    }
  }
  num_deferred_groups_ = std::clamp(std::min(max_deferred_groups, MaxDeferredGroups()), 0, num_groups());

  for (Group& group : groups_) {
    const GLsizei layers = static_cast<GLsizei>(group.layers.size());
    glTextureStorage3D(group.array.id(), 1, GL_RGBA16F, group.width, group.height, layers);
    const std::string what = fmt::format("texture array of {} layers", layers);
    CheckTextureStorage(group.array.id(), what.c_str(), group.width, group.height);
    SetFiltering(group.array.id());
    for (GLsizei layer = 0; layer < layers; ++layer) UploadLayer(*group.layers[layer], group.array.id(), layer);
    group.layers.clear();
  }
  // Each layer's view; then each material's placement.
  for (auto& [key, placement] : layer_of) {
    views_.emplace_back();
    placement.view = views_.back().id();
    glTextureView(placement.view, GL_TEXTURE_2D, groups_[placement.group].array.id(), GL_RGBA16F, 0, 1,
                  static_cast<GLuint>(placement.layer), 1);
    SetFiltering(placement.view);
    placement.deferred = placement.group < num_deferred_groups_;
  }
  placements_.resize(materials.size());
  for (size_t m = 0; m < materials.size(); ++m) {
    for (const Placement* placement : layer_of_material[m]) placements_[m].push_back(placement ? *placement : Placement());
  }
}

void MaterialTextures::BindDeferredGroups(GLuint first_unit) const {
  for (int g = 0; g < num_deferred_groups_; ++g) glBindTextureUnit(first_unit + static_cast<GLuint>(g), groups_[g].array.id());
}

}  // namespace shaderlamps
