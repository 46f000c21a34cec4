// The materials' textures on the GL, as the frame's passes and the bare render read them.
//
// A textured material's base colour, its albedo times its texture's rgb (a gray (1-channel) or
// gray + alpha (2-channel) image's gray in all three, as shading/'s SampleTextureBilinear
// has it), is one layer of a 2D array texture holding the layers of its size (RGBA16F: 11
// bits of precision, finer than an 8-bit PNG's steps in linear light, at half the memory of
// RGBA32F; bilinear, repeating, no mipmaps), made once for all materials of the same texture
// and albedo. The passes that sample a layer so take no albedo from elsewhere.
//
// Deferred texturing: the textures of the first `max_deferred_groups` sizes (in the order the
// materials first use them) are sampled by the frame's shading pass, once per covered pixel,
// from the texture coordinates the geometry pass stores (gbuffer.frag, frame.frag); the
// geometry pass draws every fragment of the overlapping surfaces (2.6 per covered pixel on
// the palace from its projectors) and so would sample them 2.6 times as often. The rest are
// sampled in the geometry pass as the bare render samples every texture: each layer also has
// a GL_TEXTURE_2D view sharing its storage, which those passes bind as a sampler2D. On a CPU
// driver the shading pass samples every deferred size's array at each pixel (both sides of a
// branch run under a mask), so a scene whose textures share a few sizes is cheapest there.
//
// Needs a current OpenGL 4.5 core context for its whole life.
#pragma once

#include <cstddef>
#include <vector>

#include "shaderlamps/image/image.h"
#include "shaderlamps/render/gl.h"
#include "shaderlamps/render/gl_objects.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

class MaterialTextures {
 public:
  // Where one material's texture is.
  struct Placement {
    int group = -1;         // its array (-1: the material has no texture)
    int layer = 0;          // its layer in that array
    bool deferred = false;  // sampled by the shading pass (group < num_deferred_groups())
    GLuint view = 0;        // the layer as a GL_TEXTURE_2D (0: no texture)
  };

  // `materials[m][i]`: material i of mesh m (its texture uploaded here, not kept). Textures of
  // at most `max_deferred_groups` sizes are deferred (0: none; clamped to what the fragment
  // stage's texture units leave, MaxDeferredGroups). Throws GlResourceError where the GL
  // cannot hold an array.
  MaterialTextures(const std::vector<std::vector<const ResolvedMaterial*>>& materials, int max_deferred_groups);

  const Placement& Of(size_t mesh, size_t material) const { return placements_[mesh][material]; }
  int num_groups() const { return static_cast<int>(groups_.size()); }
  int num_deferred_groups() const { return num_deferred_groups_; }
  // Binds deferred group g's array to texture unit first_unit + g, for every deferred group.
  void BindDeferredGroups(GLuint first_unit) const;
  // Group g's array (tests read it back).
  GLuint ArrayOf(int group) const { return groups_[group].array.id(); }

  // Texture units from which the shading pass's deferred arrays are bound (frame.frag's other
  // samplers take units 1..15), and how many groups the GL's fragment stage leaves room for:
  // GL_MAX_TEXTURE_IMAGE_UNITS - kFirstDeferredUnit, at most kMaxDeferredGroups (0 on a GL
  // with 16 units, the least GL 4.5 allows).
  static constexpr GLuint kFirstDeferredUnit = 16;
  static constexpr int kMaxDeferredGroups = 8;  // frame.frag unrolls this many
  static int MaxDeferredGroups();

 private:
  struct Group {
    int width = 0, height = 0;
    std::vector<const ResolvedMaterial*> layers;  // until uploaded
    GlTextureArray array;
  };
  std::vector<Group> groups_;
  std::vector<std::vector<Placement>> placements_;
  std::vector<GlTextureView> views_;  // one per layer
  int num_deferred_groups_ = 0;
};

}  // namespace shaderlamps
