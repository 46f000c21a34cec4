// The GLSL programs of the renderer and the window, as variants (shader.h): each kind's stage
// files and preprocessor definitions are made by one function here, so that what
// ProjectorRenderer and GlWindow compile and what the check of every variant by the GLSL
// reference compiler (shader_test.cc) compiles are the same programs. The shader files list
// what each definition means (frame.frag's header for the frame pass).
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/render/shader.h"

namespace shaderlamps {

struct ProgramVariant {
  std::vector<std::string> vertex_files, fragment_files;  // stage files in order (shader.h)
  ShaderDefines defines;
};

// A GL program of the variant (GlProgram's errors).
GlProgram CompileProgram(const ProgramVariant& variant);

// The renderer's virtual lights as the frame pass sees them: how many (0..4), and bit i set
// for light i where it is positional (a point or spot light), casts shadows, casts them from
// a cube map (renderer.h's ShadowMapIsCube; a subset of both the others), or is a spot light
// (a subset of the positional ones).
struct LightSetVariant {
  int num_lights = 0;
  int point_bits = 0;
  int shadow_bits = 0;
  int cube_bits = 0;
  int spot_bits = 0;
  bool bilinear_shadows = false;  // the shadow filter (RendererOptions::shadow_filter) is ShadowFilter::kBilinear
};

// The bare textured render (albedo.frag) of a material group with or without a texture.
ProgramVariant AlbedoProgramVariant(bool has_texture);
// The levels per unit of cos theta_p of the stencil values the frame's geometry pass writes
// (gbuffer.frag's COS_LEVELS; renderer.cc's stencil reference): with 2 more for the back faces
// and the cosines up to 0, the 8 stencil bits.
constexpr int kCosLevels = 254;
// The frame's geometry pass (gbuffer.frag) of a material group with or without a texture,
// which the shading pass samples or not (MaterialTextures' deferred texturing), writing the
// stencil levels of cos theta_p (GL_ARB_shader_stencil_export) or not.
ProgramVariant GeometryProgramVariant(bool has_texture, bool deferred_texture, bool cos_levels);
// The frame's shading pass (frame.frag): the renderer's lights, whether some material has a
// specular colour, and the frame's weights, encoding in the same pass, response LUT, part
// mode (0..3), for mode 3 the lights whose S it shades anew (bit i for light i), the deferred
// texture groups it samples (0..MaterialTextures::kMaxDeferredGroups), for mode 1 whether it
// writes the surface texels resolved (their base colours), whether the stencil test leaves
// out the pixels that cannot be lit (the geometry pass's levels of cos theta_p), and whether
// it stores its drive values in a buffer (response.glsl's OUTPUT_BUFFER, with encoding).
ProgramVariant FrameProgramVariant(const LightSetVariant& lights, bool specular, bool weights, bool encode, bool lut,
                                   int part_mode, unsigned stale_lights = 0, int texture_groups = 0,
                                   bool resolve_surface = false, bool stencil_leaves_unlit = false,
                                   bool output_buffer = false);
// The encoding pass (encode.frag): lens pre-distortion or not, response LUT or gamma, into a
// buffer or output 0.
ProgramVariant EncodeProgramVariant(bool remap, bool lut, bool output_buffer);
// The coverage pass (coverage.frag).
ProgramVariant CoverageProgramVariant();
// The shadow maps' depth-only pass (depth.frag).
ProgramVariant ShadowDepthProgramVariant();
// GlWindow's presentation of a frame with dithering to the window's bits (present.frag).
ProgramVariant PresentProgramVariant();

// Every variant of every kind, the frame pass's for each of `light_sets` (the 341 sets of up
// to four lights would make 16368 frame programs).
std::vector<ProgramVariant> EveryProgramVariant(const std::vector<LightSetVariant>& light_sets);

}  // namespace shaderlamps
