#include "shaderlamps/render/program_variants.h"

#include "shaderlamps/render/material_textures.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

GlProgram CompileProgram(const ProgramVariant& variant) {
  return GlProgram(variant.vertex_files, variant.fragment_files, variant.defines);
}

ProgramVariant AlbedoProgramVariant(bool has_texture) {
  return {{"mesh.vert"}, {"albedo.frag"}, {{"HAS_TEXTURE", has_texture}}};
}

ProgramVariant GeometryProgramVariant(bool has_texture, bool deferred_texture, bool cos_levels) {
  return {{"mesh.vert"},
          {"gbuffer.frag"},
          {{"HAS_TEXTURE", has_texture && !deferred_texture},
           {"DEFERRED_TEXTURE", deferred_texture},
           {"COS_LEVELS", cos_levels ? kCosLevels : 0}}};
}

// frame.frag unrolls its lights one call each and keeps their S factors in two targets (four
// channels at most past D's three).
static_assert(kMaxVirtualLights == 4, "frame.frag is written for 4 lights");

ProgramVariant FrameProgramVariant(const LightSetVariant& lights, bool specular, bool weights, bool encode, bool lut,
                                   int part_mode, unsigned stale_lights, int texture_groups, bool resolve_surface,
                                   bool stencil_leaves_unlit, bool output_buffer) {
  return {{"fullscreen.vert"},
          {"shading.glsl", "response.glsl", "frame.frag"},
          {{"MAX_LIGHTS", kMaxVirtualLights},
           {"NUM_LIGHTS", lights.num_lights},
           {"LIGHT_POINT_BITS", lights.point_bits},
           {"LIGHT_SHADOW_BITS", lights.shadow_bits},
           {"LIGHT_CUBE_BITS", lights.cube_bits},
           {"LIGHT_SPOT_BITS", lights.spot_bits},
           {"BILINEAR_SHADOWS", lights.bilinear_shadows},
           {"HAS_SPECULAR", specular},
           {"HAS_WEIGHTS", weights},
           {"ENCODE_OUTPUT", encode},
           {"RESPONSE_LUT", lut},
           {"PART_MODE", part_mode},
           {"STALE_LIGHT_BITS", static_cast<int>(stale_lights)},
           {"TEXTURE_GROUPS", texture_groups},
           {"RESOLVE_SURFACE", resolve_surface},
           {"STENCIL_LEAVES_UNLIT", stencil_leaves_unlit},
           {"OUTPUT_BUFFER", output_buffer},
           {"AT_FAR_PLANE", 1}}};
}

ProgramVariant EncodeProgramVariant(bool remap, bool lut, bool output_buffer) {
  return {{"fullscreen.vert"},
          {"shading.glsl", "response.glsl", "encode.frag"},
          {{"HAS_REMAP", remap}, {"RESPONSE_LUT", lut}, {"OUTPUT_BUFFER", output_buffer}}};
}

ProgramVariant CoverageProgramVariant() { return {{"mesh.vert"}, {"shading.glsl", "coverage.frag"}, {}}; }

ProgramVariant ShadowDepthProgramVariant() { return {{"mesh.vert"}, {"depth.frag"}, {}}; }

ProgramVariant PresentProgramVariant() { return {{"fullscreen.vert"}, {"present.frag"}, {}}; }

std::vector<ProgramVariant> EveryProgramVariant(const std::vector<LightSetVariant>& light_sets) {
  std::vector<ProgramVariant> variants;
  for (const LightSetVariant& lights : light_sets) {
    for (int bits = 0; bits < 16; ++bits) {
      for (int part_mode = 0; part_mode < 3; ++part_mode) {
        variants.push_back(FrameProgramVariant(lights, bits & 1, (bits >> 1) & 1, (bits >> 2) & 1, (bits >> 3) & 1, part_mode));
      }
      // Mode 3 (some light stale, not all) with the first light stale, and with the last.
      if (lights.num_lights < 2) continue;
      for (const int stale : {0, lights.num_lights - 1}) {
        variants.push_back(FrameProgramVariant(lights, bits & 1, (bits >> 1) & 1, (bits >> 2) & 1, (bits >> 3) & 1, 3, 1u << stale));
      }
    }
  }
  // Deferred texture groups: each branch of frame.frag's SampleDeferredTexture, with the first
  // light set's variants.
  for (int groups = 1; groups <= MaterialTextures::kMaxDeferredGroups; ++groups) {
    variants.push_back(FrameProgramVariant(light_sets.at(0), true, true, true, false, 0, 0, groups));
  }
  // A kept part's first frame resolving its surface (output 3): with the last light set, and
  // with each set of four lights (outputs 0..3).
  variants.push_back(FrameProgramVariant(light_sets.back(), true, true, true, false, 1, 0, 2, true));
  for (const LightSetVariant& lights : light_sets) {
    if (lights.num_lights > 3) variants.push_back(FrameProgramVariant(lights, true, true, true, false, 1, 0, 1, true));
  }
  // Modes 0 and 1 with the stencil test leaving out the unlit pixels (no early return).
  for (const int part_mode : {0, 1}) {
    variants.push_back(FrameProgramVariant(light_sets.back(), true, true, true, false, part_mode, 0, 1, false, true));
  }
  // Encoded frames written to a buffer, in each part mode (gamma and LUT), and with the stencil test.
  for (const int part_mode : {0, 1, 2, 3}) {
    for (const bool lut : {false, true}) {
      variants.push_back(FrameProgramVariant(light_sets.back(), true, true, true, lut, part_mode, part_mode == 3 ? 1u : 0u,
                                             part_mode == 2 ? 0 : 1, false, false, true));
    }
  }
  variants.push_back(FrameProgramVariant(light_sets.back(), true, true, true, false, 0, 0, 1, false, true, true));
  for (const bool texture : {false, true}) {
    for (const bool cos_levels : {false, true}) variants.push_back(GeometryProgramVariant(texture, false, cos_levels));
    variants.push_back(AlbedoProgramVariant(texture));
  }
  for (const bool cos_levels : {false, true}) variants.push_back(GeometryProgramVariant(true, true, cos_levels));
  for (const bool remap : {false, true}) {
    for (const bool lut : {false, true}) {
      for (const bool output_buffer : {false, true}) variants.push_back(EncodeProgramVariant(remap, lut, output_buffer));
    }
  }
  variants.push_back(CoverageProgramVariant());
  variants.push_back(ShadowDepthProgramVariant());
  variants.push_back(PresentProgramVariant());
  return variants;
}

}  // namespace shaderlamps
