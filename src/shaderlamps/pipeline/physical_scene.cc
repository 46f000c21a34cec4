#include "shaderlamps/pipeline/physical_scene.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/shading/shading.h"

namespace shaderlamps {

std::vector<UnusableTexture> UnusableTextures(const Project& project, size_t object, const TriangleMesh& mesh) {
  std::vector<UnusableTexture> unusable;
  if (mesh.has_uvs()) return unusable;
  const PhysicalObject& o = project.objects.at(object);
  for (const std::string& group : mesh.material_names) {
    const bool textured = std::any_of(project.appearance.materials.begin(), project.appearance.materials.end(),
                                      [&](const Material& m) { return m.group == group && !m.texture.empty(); });
    if (!textured) continue;
    unusable.push_back({group, fmt::format("object '{}' has no texture coordinates: the texture of its material '{}' "
                                           "is ignored",
                                           o.name, group)});
  }
  if (!o.reflectance_texture.empty()) {
    unusable.push_back({"", fmt::format("object '{}' has no texture coordinates: its reflectance_texture '{}' is ignored",
                                        o.name, o.reflectance_texture)});
  }
  return unusable;
}

std::vector<std::string> MaterialsOnNoObject(const Project& project,
                                             const std::vector<std::vector<std::string>>& group_names) {
  std::vector<std::string> groups;  // each once, in the objects' order
  for (const std::vector<std::string>& object_groups : group_names) {
    for (const std::string& group : object_groups) {
      if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    }
  }
  std::vector<std::string> warnings;
  const auto& materials = project.appearance.materials;
  for (size_t i = 0; i < materials.size(); ++i) {
    if (std::find(groups.begin(), groups.end(), materials[i].group) != groups.end()) continue;
    warnings.push_back(fmt::format("material group '{}' (/appearance/materials/{}) is on no object (the objects' "
                                   "groups: {})",
                                   materials[i].group, i, fmt::join(groups, ", ")));
  }
  return warnings;
}

PhysicalScene BuildPhysicalScene(const Project& project) {
  PhysicalScene scene;
  scene.caster = std::make_unique<RayCaster>();
  for (size_t o = 0; o < project.objects.size(); ++o) {
    const PhysicalObject& object = project.objects[o];
    TriangleMesh mesh;
    if (!object.builtin.empty()) {
      mesh = *MakeBuiltinObject(object.builtin);
    } else {
      mesh = ImportMesh(project.Resolve(object.mesh_file), object.import);
      RepairMesh(&mesh, {.closed_pieces_inward = object.closed_pieces_inward});
    }
    mesh.Transform(object.world_from_object);
    scene.bounds.extend(mesh.Bounds());
    scene.caster->AddMesh(mesh);
    scene.reflectance.push_back(object.reflectance);
    std::shared_ptr<const ImageF> reflectance_texture;
    if (!object.reflectance_texture.empty()) {
      reflectance_texture = LoadTexture(project, object.reflectance_texture);
      for (const UnusableTexture& unusable : UnusableTextures(project, o, mesh)) {
        if (!unusable.group.empty()) continue;
        LogWarning("{}", unusable.warning);
        reflectance_texture = nullptr;
      }
    }
    scene.reflectance_textures.push_back(std::move(reflectance_texture));
    scene.meshes.push_back(std::move(mesh));
  }
  scene.caster->Commit();
  return scene;
}

std::vector<std::string> SpotLightsMissingTheObjects(const Project& project, const Box3d& bounds) {
  std::vector<std::string> warnings;
  const Vec3d centre = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm();
  const std::vector<VirtualLight>& lights = project.appearance.lights;
  for (size_t l = 0; l < lights.size(); ++l) {
    const VirtualLight& light = lights[l];
    if (light.type != VirtualLight::Type::kSpot) continue;
    const Vec3d to_centre = centre - light.position;
    const double distance = to_centre.norm();
    if (distance <= radius) continue;  // among the objects
    // The angle from the axis to the nearest direction into the sphere.
    const double off_axis = std::acos(std::clamp(to_centre.dot(light.direction.normalized()) / distance, -1.0, 1.0));
    const double sphere_half_angle = std::asin(radius / distance);
    if (off_axis - sphere_half_angle <= light.outer_cone_deg * kPi / 180.0) continue;
    const Vec3d p = light.position + Vec3d::Zero(), d = light.direction + Vec3d::Zero();  // -0 printed as 0
    warnings.push_back(fmt::format(
        "spot light /appearance/lights/{} at [{:g}, {:g}, {:g}] lights none of the objects: its {:g}-degree cone about "
        "[{:.3g}, {:.3g}, {:.3g}] passes {:.1f} degrees beside them",
        l, p.x(), p.y(), p.z(), light.outer_cone_deg, d.x(), d.y(), d.z(),
        (off_axis - sphere_half_angle) * 180.0 / kPi - light.outer_cone_deg));
  }
  return warnings;
}

ResolvedAppearance ResolveSceneAppearance(const Project& project, const PhysicalScene& scene) {
  std::vector<std::vector<std::string>> groups;
  for (const TriangleMesh& mesh : scene.meshes) groups.push_back(mesh.material_names);
  ResolvedAppearance appearance = ResolveAppearance(project, groups);
  for (const std::string& warning : MaterialsOnNoObject(project, groups)) LogWarning("{}", warning);
  for (const std::string& warning : SpotLightsMissingTheObjects(project, scene.bounds)) LogWarning("{}", warning);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    for (const UnusableTexture& unusable : UnusableTextures(project, m, scene.meshes[m])) {
      if (unusable.group.empty()) continue;
      LogWarning("{}", unusable.warning);
      for (ResolvedMaterial& material : appearance.materials[m]) {
        if (material.group == unusable.group) material.texture = nullptr;
      }
    }
  }
  return appearance;
}

SimulationScene ToSimulationScene(const PhysicalScene& scene) {
  return SimulationScene{scene.caster.get(), scene.reflectance, scene.reflectance_textures};
}

namespace {
const Projector& Calibrated(const Project& project, const Projector& p) {
  if (!p.IsCalibrated()) {
    throw FileError(project.file, fmt::format("projector '{}' has no intrinsics and pose yet: run `shaderlamps calibrate` on its fiducials", p.name));
  }
  return p;
}
}  // namespace

std::vector<std::string> ProjectorsLightingNothing(const Project& project, const std::vector<Coverage>& coverages) {
  std::vector<std::string> warnings;
  for (size_t p = 0; p < coverages.size(); ++p) {
    const Coverage& c = coverages[p];
    if (c.NumLit() > 0) continue;
    size_t hits = 0;
    for (size_t i = 0; i < c.object_id.size(); ++i) hits += c.Hit(i);
    const std::string seen =
        hits == 0 ? fmt::format("none of its {}x{} pixels sees them", c.width, c.height)
                  : fmt::format("{} of its {}x{} pixels see a surface, none facing it within theta_max {:g} degrees", hits,
                                c.width, c.height, project.render.theta_max_deg);
    warnings.push_back(fmt::format("projector '{}' lights none of the objects ({}): check its pose and intrinsics",
                                   project.projectors.at(p).name, seen));
  }
  return warnings;
}

BlendWeightOptions BlendWeightOptionsFor(const Project& project, BlendMethod method) {
  BlendWeightOptions options;
  options.method = method;
  options.theta_max_deg = project.render.theta_max_deg;
  options.discontinuity_ratio = project.blend.discontinuity_ratio;
  return options;
}

std::vector<PinholeCamera> ProjectorCameras(const Project& project) {
  std::vector<PinholeCamera> cameras;
  for (const Projector& p : project.projectors) cameras.push_back(*Calibrated(project, p).intrinsics);
  return cameras;
}

std::vector<Rigid3d> ProjectorPoses(const Project& project) {
  std::vector<Rigid3d> poses;
  for (const Projector& p : project.projectors) poses.push_back(*Calibrated(project, p).proj_from_world);
  return poses;
}

}  // namespace shaderlamps
