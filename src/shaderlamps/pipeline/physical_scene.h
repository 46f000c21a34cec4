// The physical side of a project as geometry: every object's mesh (built-in or imported,
// repaired, placed by world_from_object) in one RayCaster, and each projector as a camera
// and pose. Shared by the jobs (blend, and later render, simulate, evaluate).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "shaderlamps/blending/blend.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/scene/project.h"
#include "shaderlamps/shading/appearance.h"
#include "shaderlamps/simulate/simulator.h"

namespace shaderlamps {

struct PhysicalScene {
  std::vector<TriangleMesh> meshes;  // in the world frame; index = RayCaster mesh id
  std::vector<double> reflectance;   // k_u per mesh
  std::vector<std::shared_ptr<const ImageF>> reflectance_textures;  // the true k_u texture, or null
  std::unique_ptr<RayCaster> caster;
  Box3d bounds;
};

// A texture the project puts on a mesh without texture coordinates (an STL file, say), which
// the jobs leave out so that the renderer, the CPU reference and the digital twin all shade
// that surface with the plain colour or reflectance: a material group's texture, or (group
// empty) the object's reflectance_texture. `warning` says so, naming the object: the one
// wording of the jobs' warnings and `inspect`'s.
struct UnusableTexture {
  std::string group;
  std::string warning;
};
// Object `object` of the project with its mesh: the textures it cannot show, in the order of
// the mesh's groups, then the reflectance texture; none when the mesh has texture coordinates.
std::vector<UnusableTexture> UnusableTextures(const Project& project, size_t object, const TriangleMesh& mesh);

// The project's materials whose group no object's mesh has (`group_names[object]`: the
// groups of each object's mesh, as ResolveAppearance takes them), in project order, as
// warnings in the words of the jobs and `inspect`: such a material shades nothing, and a
// misspelt group gets the default material instead of it.
std::vector<std::string> MaterialsOnNoObject(const Project& project,
                                             const std::vector<std::vector<std::string>>& group_names);

// Warnings for the project's spot lights whose outer cone misses the objects' bounding sphere
// (of `bounds`, the placed objects' bounds), so lights none of them (aimed the wrong way, or
// too narrow): in project order, in the words of the jobs and `inspect`. A cone that reaches
// the sphere but not the objects says nothing.
std::vector<std::string> SpotLightsMissingTheObjects(const Project& project, const Box3d& bounds);

// Loads and places every object. Throws InputError for unreadable meshes or textures. A
// reflectance texture on a mesh without texture coordinates is dropped with its
// UnusableTextures warning.
PhysicalScene BuildPhysicalScene(const Project& project);

// The project's appearance for the scene's meshes: ResolveAppearance with each mesh's
// material groups. A material's texture on a mesh without texture coordinates is dropped
// with its UnusableTextures warning, so that the renderer, the CPU reference and the digital
// twin all shade that group with the material's colour alone; a material on no object is
// reported with its MaterialsOnNoObject warning, a spot light lighting none of the objects
// with its SpotLightsMissingTheObjects one.
ResolvedAppearance ResolveSceneAppearance(const Project& project, const PhysicalScene& scene);

// The scene as the digital twin sees it (true reflectance textures included).
SimulationScene ToSimulationScene(const PhysicalScene& scene);

// The cameras and poses of the project's calibrated projectors; InputError naming the
// projector if one is not calibrated yet.
std::vector<PinholeCamera> ProjectorCameras(const Project& project);
std::vector<Rigid3d> ProjectorPoses(const Project& project);

// Warnings for the projectors whose coverage (`coverages[p]` for project.projectors[p]) lights
// no pixel: no surface of the objects faces them within theta_max in their frame (a pose or
// intrinsics far off). Their frames come out black; the jobs say so rather than only count it.
std::vector<std::string> ProjectorsLightingNothing(const Project& project, const std::vector<Coverage>& coverages);

// The blending options a project asks for, with the given method.
BlendWeightOptions BlendWeightOptionsFor(const Project& project, BlendMethod method);

}  // namespace shaderlamps
