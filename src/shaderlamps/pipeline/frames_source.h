// What a render's frames were made from, recorded in render.json under "source" so that
// `simulate` tells frames of its project from another project's, or from this project's
// before an edit, instead of measuring them against a target they were not made for:
//   projectors.<name>  resolution, intrinsics, proj_from_world and response as rendered
//                      (ProjectorToJson's)
//   scene              digest of the meshes in the world frame (positions, normals, texture
//                      coordinates, triangles, material groups) and their reflectance k_u
//   appearance         digest of the project's appearance (materials, lights, ambient) and of
//                      the texels of the textures it resolved to
//   settings           the render and blend settings the frames were made with (ProjectToJson's
//                      "render" and "blend", after the render command's flags)
// Digests are core/digest.h's XXH3-64 as 16 hex digits. The check compares the projectors,
// the scene and the appearance, which the twin and its target are made of. Frames made with
// other settings (blend method, theta_max, frame bits, shadow map size) are still frames for
// this project, as `render --frame-bits 8` makes them, and are measured as they are. Left out,
// since no frame depends on them: the viewers (the shading view is render.json's "viewer"),
// the project's name and reality block (what the twin varies) and the objects' true
// reflectance textures.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "shaderlamps/core/json.h"
#include "shaderlamps/scene/project.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

struct PhysicalScene;  // pipeline/physical_scene.h

// The record for `project`'s frames: `scene` and `appearance` are what the render job built
// and resolved for it (BuildPhysicalScene, ResolveSceneAppearance).
nlohmann::json FramesSource(const Project& project, const PhysicalScene& scene, const ResolvedAppearance& appearance);

// Compares the record read from render.json (`recorded`: its "source" object) with the one
// `project` gives now (`expected`, FramesSource's) and throws an InputError naming the file,
// the JSON path of the first entry that differs and what to do ("render the frames again
// from <project file>"): a projector missing from either, another resolution, intrinsics, pose
// or response, a scene or appearance digest that differs.
void CheckFramesSource(const JsonReader& recorded, const nlohmann::json& expected, const Project& project);

}  // namespace shaderlamps
