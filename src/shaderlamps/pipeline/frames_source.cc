#include "shaderlamps/pipeline/frames_source.h"

#include <utility>

#include <fmt/format.h>

#include "shaderlamps/core/digest.h"
#include "shaderlamps/pipeline/physical_scene.h"

namespace shaderlamps {

namespace {

std::string SceneDigest(const PhysicalScene& scene) {
  Digest64 digest;
  digest.AddVector(scene.reflectance);
  digest.Add(static_cast<uint64_t>(scene.meshes.size()));
  for (const TriangleMesh& mesh : scene.meshes) {
    digest.AddVector(mesh.positions);
    digest.AddVector(mesh.normals);
    digest.AddVector(mesh.uvs);
    digest.AddVector(mesh.triangles);
    digest.AddVector(mesh.material_ids);
    digest.Add(static_cast<uint64_t>(mesh.material_names.size()));
    for (const std::string& name : mesh.material_names) digest.AddString(name);
  }
  return digest.Hex();
}

// `appearance_json`: ProjectToJson's "appearance" of the project `appearance` was resolved for.
std::string AppearanceDigest(const nlohmann::json& appearance_json, const ResolvedAppearance& appearance) {
  Digest64 digest;
  digest.AddString(appearance_json.dump());
  for (const std::vector<ResolvedMaterial>& materials : appearance.materials) {
    for (const ResolvedMaterial& material : materials) {
      const ImageF* texture = material.texture.get();
      digest.Add(texture ? texture->width() : 0);
      digest.Add(texture ? texture->height() : 0);
      digest.Add(texture ? texture->channels() : 0);
      if (texture) digest.AddVector(texture->values());
    }
  }
  return digest.Hex();
}

// A projector's record, in the order it is checked, and how the message says it differs.
constexpr std::pair<const char*, const char*> kProjectorParts[] = {{"resolution", "at another resolution"},
                                                                   {"intrinsics", "with other intrinsics"},
                                                                   {"proj_from_world", "from another pose"},
                                                                   {"response", "for another response"}};

// The record's digests, in the order they are checked, and what each is of, for the message.
constexpr std::pair<const char*, const char*> kDigests[] = {
    {"scene", "meshes or reflectance"}, {"appearance", "appearance (materials, textures, lights or ambient)"}};

}  // namespace

nlohmann::json FramesSource(const Project& project, const PhysicalScene& scene, const ResolvedAppearance& appearance) {
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);
  nlohmann::json projectors = nlohmann::json::object();
  for (size_t p = 0; p < project.projectors.size(); ++p) {
    Projector rendered = project.projectors[p];
    rendered.intrinsics = cameras[p];
    rendered.proj_from_world = poses[p];
    nlohmann::json json = ProjectorToJson(rendered);
    for (const char* key : {"name", "fiducials", "report"}) json.erase(key);
    projectors[rendered.name] = json;
  }
  const nlohmann::json json = ProjectToJson(project);
  return {{"projectors", projectors},
          {"scene", SceneDigest(scene)},
          {"appearance", AppearanceDigest(json.at("appearance"), appearance)},
          {"settings", {{"render", json.at("render")}, {"blend", json.at("blend")}}}};
}

void CheckFramesSource(const JsonReader& recorded, const nlohmann::json& expected, const Project& project) {
  const std::string again = fmt::format("render the frames again from {}", project.file.empty() ? "this project" : project.file);
  recorded.ExpectObject();
  const JsonReader projectors = recorded.Child("projectors");
  projectors.ExpectObject();
  for (const auto& [name, value] : expected.at("projectors").items()) {
    if (!projectors.Has(name)) {
      projectors.Fail(fmt::format("has no projector '{}': the frames are of another project's projectors; {}", name, again));
    }
    const JsonReader projector = projectors.Child(name);
    projector.ExpectObject();
    for (const auto& [key, what] : kProjectorParts) {
      const nlohmann::json& part = value.at(key);
      if (!projector.Has(key) || projector.Child(key).json() != part) {
        const JsonReader at = projector.Has(key) ? projector.Child(key) : projector;
        at.Fail(fmt::format("the frames were rendered {} than projector '{}' has now (expected {}); {}", what, name,
                            part.dump(), again));
      }
    }
  }
  for (const auto& [name, value] : projectors.json().items()) {
    if (!expected.at("projectors").contains(name)) {
      projectors.Child(name).Fail(fmt::format("the project has no projector '{}': the frames are of another project; {}",
                                              name, again));
    }
  }
  for (const auto& [key, what] : kDigests) {
    const std::string digest = recorded.GetString(key);
    if (digest != expected.at(key).get<std::string>()) {
      recorded.Child(key).Fail(fmt::format("the frames were rendered from other {} than the project has now (digest {}, "
                                           "expected {}); {}",
                                           what, digest, expected.at(key).get<std::string>(), again));
    }
  }
}

}  // namespace shaderlamps
