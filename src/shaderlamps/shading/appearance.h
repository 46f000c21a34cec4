// The virtual appearance of a project resolved for rendering: for each material group of
// each physical object, its SurfaceMaterial and texture image (linear RGB; built-in
// procedural textures or image files, sRGB-decoded). Shared by the GL renderer and the CPU
// reference, so both shade with the same inputs.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shaderlamps/image/image.h"
#include "shaderlamps/scene/project.h"
#include "shaderlamps/shading/shading.h"

namespace shaderlamps {

struct ResolvedMaterial {
  std::string group;
  SurfaceMaterial material;                 // albedo = the material's colour (texture multiplies it)
  std::shared_ptr<const ImageF> texture;    // null: no texture
};

struct ResolvedAppearance {
  // materials[object][material id of that object's mesh]
  std::vector<std::vector<ResolvedMaterial>> materials;
  Vec3d ambient = Vec3d::Zero();
  std::vector<VirtualLight> lights;
};

// The largest texture side a project may use: GL 4.5's least GL_MAX_TEXTURE_SIZE, so every
// renderer holds it. A larger image file is refused from its header, before its pixels are
// decoded (a 30000 x 30000 PNG would take 10 GB as floats first).
inline constexpr int kMaxTextureSide = 16384;

// A texture named as the project file names them: "builtin:<name>" (a procedural texture of
// `builtin_size` texels) or an image path relative to the project (EXR is linear, PNG sRGB at
// its own bit depth, 8 or 16).
// Throws InputError for unreadable files, for an image larger than kMaxTextureSide per side
// and for an EXR value that is not finite, negative or beyond 65504 (the renderer keeps
// textures as half floats), naming the pixel.
std::shared_ptr<const ImageF> LoadTexture(const Project& project, const std::string& name, int builtin_size = 256);

// `group_names[object]` are the material groups of each object's mesh. Groups without an
// entry in the project get the default material (albedo 0.8, no texture). Throws InputError
// for unreadable texture files.
ResolvedAppearance ResolveAppearance(const Project& project,
                                     const std::vector<std::vector<std::string>>& group_names,
                                     int builtin_texture_size = 256);

// The albedo at a surface point: colour times the texture at uv (image/texture_sampling.h,
// as GL samples it with GL_LINEAR and GL_REPEAT).
Vec3d AlbedoAt(const ResolvedMaterial& material, const Vec2d& uv);

}  // namespace shaderlamps
