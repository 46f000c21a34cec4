#include "shaderlamps/render/material_textures.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "shaderlamps/render/gl_context_testing.h"

namespace shaderlamps {
namespace {

// A w x h image of `channels` channels whose every value differs.
std::shared_ptr<ImageF> Ramp(int w, int h, int channels, float offset) {
  auto image = std::make_shared<ImageF>(w, h, channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) image->at(x, y, c) = offset + 0.05f * float(x + w * y) + 0.01f * float(c);
    }
  }
  return image;
}

ResolvedMaterial Textured(std::shared_ptr<ImageF> image, double albedo) {
  ResolvedMaterial material;
  material.material.albedo = Vec3d(albedo, 0.5 * albedo, 0.25 * albedo);
  material.texture = std::move(image);
  return material;
}

// Layer `layer` of `texture` (an array, or a 2D texture for layer 0), RGBA, rows as GL holds them.
std::vector<float> ReadLayer(GLuint texture, int w, int h, int layer) {
  std::vector<float> rgba(static_cast<size_t>(w) * h * 4);
  glGetTextureSubImage(texture, 0, 0, 0, layer, w, h, 1, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(float)),
                       rgba.data());
  return rgba;
}

// Textures are grouped by size in the order materials first use them, one layer per image and
// albedo; a layer holds the albedo times the image's rgb (a gray image's gray in all three),
// the image's bottom row first, to half-float rounding; its view reads the same; the first
// `max_deferred_groups` groups are deferred.
TEST(MaterialTextures, OneLayerPerImageAndAlbedoInArraysBySize) {
  TestGlContext();
  const auto a = Ramp(4, 2, 3, 0.1f);
  const auto gray = Ramp(4, 2, 1, 0.2f);
  const auto tall = Ramp(3, 5, 4, 0.3f);
  ResolvedMaterial untextured;
  const std::vector<std::vector<ResolvedMaterial>> materials = {
      {Textured(a, 1.0), untextured, Textured(gray, 0.5)},
      {Textured(tall, 1.0), Textured(a, 1.0), Textured(a, 0.5)}};
  std::vector<std::vector<const ResolvedMaterial*>> pointers;
  for (const auto& mesh : materials) {
    pointers.emplace_back();
    for (const ResolvedMaterial& material : mesh) pointers.back().push_back(&material);
  }
  const MaterialTextures textures(pointers, 1);
  EXPECT_EQ(textures.num_groups(), 2);
  EXPECT_EQ(textures.num_deferred_groups(), 1);
  struct Expected {
    size_t mesh, material;
    int group, layer;
  };
  for (const Expected& e : {Expected{0, 0, 0, 0}, Expected{0, 2, 0, 1}, Expected{1, 0, 1, 0}, Expected{1, 1, 0, 0},
                            Expected{1, 2, 0, 2}}) {
    const MaterialTextures::Placement& placement = textures.Of(e.mesh, e.material);
    EXPECT_EQ(placement.group, e.group) << e.mesh << " " << e.material;
    EXPECT_EQ(placement.layer, e.layer) << e.mesh << " " << e.material;
    EXPECT_EQ(placement.deferred, e.group == 0);
    EXPECT_NE(placement.view, 0u);
    const ResolvedMaterial& material = materials[e.mesh][e.material];
    const ImageF& image = *material.texture;
    const std::vector<float> layer = ReadLayer(textures.ArrayOf(e.group), image.width(), image.height(), e.layer);
    EXPECT_EQ(ReadLayer(placement.view, image.width(), image.height(), 0), layer);
    double worst = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        for (int c = 0; c < 3; ++c) {
          const double expected = material.material.albedo[c] * image.at(x, image.height() - 1 - y, image.channels() < 3 ? 0 : c);
          const double texel = layer[4 * (x + image.width() * y) + c];
          worst = std::max(worst, std::abs(texel - expected) / expected);
        }
      }
    }
    EXPECT_LT(worst, 1.0 / 2048) << e.mesh << " " << e.material;  // half floats: 11 significant bits
  }
  EXPECT_EQ(textures.Of(0, 0).view, textures.Of(1, 1).view);
  EXPECT_NE(textures.Of(0, 0).view, textures.Of(1, 2).view);
  EXPECT_EQ(textures.Of(0, 1).group, -1);
  EXPECT_EQ(textures.Of(0, 1).view, 0u);
  EXPECT_FALSE(textures.Of(0, 1).deferred);
}

// The deferred groups are at most what the GL's texture units leave (llvmpipe has 32: 8), and
// none where none are asked for.
TEST(MaterialTextures, DeferredGroupsAreWhatTheTextureUnitsLeave) {
  TestGlContext();
  GLint units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
  EXPECT_EQ(MaterialTextures::MaxDeferredGroups(), std::min(units - 16, MaterialTextures::kMaxDeferredGroups));
  std::vector<ResolvedMaterial> materials;
  for (int size = 1; size <= 10; ++size) materials.push_back(Textured(Ramp(size, 1, 3, 0.1f), 1.0));
  std::vector<std::vector<const ResolvedMaterial*>> pointers(1);
  for (const ResolvedMaterial& material : materials) pointers[0].push_back(&material);
  const MaterialTextures all(pointers, 100);
  EXPECT_EQ(all.num_groups(), 10);
  EXPECT_EQ(all.num_deferred_groups(), MaterialTextures::MaxDeferredGroups());
  EXPECT_TRUE(all.Of(0, 0).deferred);
  EXPECT_FALSE(all.Of(0, 9).deferred);
  EXPECT_EQ(MaterialTextures(pointers, 0).num_deferred_groups(), 0);
}

}  // namespace
}  // namespace shaderlamps
