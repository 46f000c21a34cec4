#include "shaderlamps/scene/project.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/image/procedural_texture.h"

namespace shaderlamps {

bool IsWorldPosition(const Vec3d& v) { return v.norm() <= kMaxWorldDistance; }

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d ReadVec3(const JsonReader& reader, const std::string& key) {
  const std::vector<double> v = reader.GetDoubleArray(key, 3);
  return Vec3d(v[0], v[1], v[2]);
}

Vec3d ReadVec3(const JsonReader& reader, const std::string& key, const Vec3d& fallback) {
  return reader.Has(key) ? ReadVec3(reader, key) : fallback;
}


// reader[key] as a world position (IsWorldPosition).
Vec3d ReadPosition(const JsonReader& reader, const std::string& key) {
  const Vec3d v = ReadVec3(reader, key);
  if (!IsWorldPosition(v)) {
    reader.Child(key).Fail(fmt::format("expected a position within {:g} m of the origin, found [{}, {}, {}]",
                                       kMaxWorldDistance, v.x(), v.y(), v.z()));
  }
  return v;
}
Vec3d ReadPosition(const JsonReader& reader, const std::string& key, const Vec3d& fallback) {
  return reader.Has(key) ? ReadPosition(reader, key) : fallback;
}

nlohmann::json Vec3ToJson(const Vec3d& v) { return {v.x(), v.y(), v.z()}; }

// Whether `up` gives a view along `forward` (nonzero, finite positions) its roll: nonzero and
// not parallel to it, at any scale (directions compared as unit vectors).
bool IsUpForView(const Vec3d& up, const Vec3d& forward) {
  if (!up.allFinite() || !(up.cwiseAbs().maxCoeff() > 0)) return false;
  return up.stableNormalized().cross(forward.normalized()).norm() > 1e-9;
}

// A 4x4 row-major rigid transform.
Rigid3d ReadRigid(const JsonReader& reader, const std::string& key) {
  const JsonReader child = reader.Child(key);
  const std::vector<double> v = child.AsDoubleArray(16);
  Mat4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
  }
  const auto rigid = Rigid3d::FromMatrix4(m, 1e-5);
  if (!rigid) {
    child.Fail("expected a rigid transform: 16 numbers, row-major, orthonormal rotation with "
               "det +1 and last row 0 0 0 1");
  }
  if (!IsWorldPosition(rigid->translation)) {
    child.Fail(fmt::format("expected a translation within {:g} m of the origin", kMaxWorldDistance));
  }
  return *rigid;
}

nlohmann::json RigidToJson(const Rigid3d& rigid) {
  const Mat4d m = rigid.ToMatrix4();
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) j.push_back(m(r, c));
  }
  return j;
}

void ReadResolution(const JsonReader& reader, int* width, int* height) {
  const JsonReader child = reader.Child("resolution");
  child.ExpectArray();
  if (child.size() != 2) child.Fail("expected [width, height]");
  const int64_t w = child.At(0).AsInt(), h = child.At(1).AsInt();
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384) {
    child.Fail(fmt::format("expected a resolution of 1..16384 pixels per side, found {}x{}", w, h));
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
}

double Positive(const JsonReader& reader, const std::string& key, double fallback) {
  const double value = reader.GetDouble(key, fallback);
  if (!(value > 0)) reader.Child(key).Fail(fmt::format("expected a number > 0, found {}", value));
  return value;
}

// A number > 0 within kMaxScale's range.
double Scale(const JsonReader& reader, const std::string& key, double fallback) {
  const double value = Positive(reader, key, fallback);
  if (!(value >= 1.0 / kMaxScale && value <= kMaxScale)) {
    reader.Child(key).Fail(fmt::format("expected a number in [{:g}, {:g}], found {:g}", 1.0 / kMaxScale, kMaxScale, value));
  }
  return value;
}

// A response's gamma: in (0, 10], which holds every display and projector curve (1.8 to 2.6
// typically) and leaves out a misplaced decimal point (22 for 2.2).
constexpr double kMaxGamma = 10.0;
double Gamma(const JsonReader& reader, double fallback) {
  const double value = reader.GetDouble("gamma", fallback);
  if (!(value > 0 && value <= kMaxGamma)) {
    reader.Child("gamma").Fail(fmt::format("expected a gamma in (0, {}], found {}", kMaxGamma, value));
  }
  return value;
}

// reader[key] (required without `fallback`) as an int in [lo, hi]: checked as read, before it
// is narrowed to int (a cast first would wrap 2^32 + 1 to 1).
int IntInRange(const JsonReader& reader, const std::string& key, std::optional<int64_t> fallback, int64_t lo,
               int64_t hi, const std::string& expected) {
  const int64_t value = fallback ? reader.GetInt(key, *fallback) : reader.GetInt(key);
  if (value < lo || value > hi) reader.Child(key).Fail(fmt::format("expected {}, found {}", expected, value));
  return static_cast<int>(value);
}

std::string ResolveAgainst(const std::string& base_dir, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

void ExpectFile(const JsonReader& reader, const std::string& key, const std::string& base_dir) {
  const std::string path = ResolveAgainst(base_dir, reader.GetString(key));
  const std::string problem = RegularFileProblem(path, "a file");
  if (!problem.empty()) reader.Child(key).Fail(fmt::format("'{}' {}", path, problem));
}

PhysicalObject ReadObject(const JsonReader& reader, const std::string& base_dir) {
  reader.ExpectObject();
  PhysicalObject object;
  object.name = reader.GetString("name", "");
  const bool has_builtin = reader.Has("builtin"), has_mesh = reader.Has("mesh");
  if (has_builtin == has_mesh) reader.Fail("expected exactly one of \"builtin\" or \"mesh\"");
  if (has_builtin) {
    object.builtin = reader.GetString("builtin");
    const auto names = BuiltinObjectNames();
    if (std::find(names.begin(), names.end(), object.builtin) == names.end()) {
      reader.Child("builtin").Fail(fmt::format("unknown built-in object '{}' (expected one of: {})",
                                               object.builtin, fmt::join(names, ", ")));
    }
  } else {
    object.mesh_file = reader.GetString("mesh");
    ExpectFile(reader, "mesh", base_dir);
  }
  object.import.unit_scale = Scale(reader, "unit_scale", 1.0);
  const std::optional<UpAxis> up_axis = UpAxisFromName(reader.GetString("up_axis", "auto"));
  if (!up_axis) reader.Child("up_axis").Fail("expected \"auto\", \"z\" or \"y\"");
  object.import.up_axis = *up_axis;
  if (reader.Has("closed_pieces")) {
    const std::string closed = reader.GetString("closed_pieces");
    if (closed != "outward" && closed != "inward") {
      reader.Child("closed_pieces").Fail(fmt::format("expected \"outward\" or \"inward\", found \"{}\"", closed));
    }
    if (has_builtin) reader.Child("closed_pieces").Fail("applies to mesh files (a built-in object is closed and outward)");
    object.closed_pieces_inward = closed == "inward";
  }
  if (reader.Has("world_from_object")) object.world_from_object = ReadRigid(reader, "world_from_object");
  object.reflectance = reader.GetDouble("reflectance", 0.8);
  if (!(object.reflectance > 0 && object.reflectance <= 1)) {
    reader.Child("reflectance").Fail(fmt::format("expected a reflectance k_u in (0, 1], found {}", object.reflectance));
  }
  object.reflectance_texture = reader.GetString("reflectance_texture", "");
  if (object.reflectance_texture.rfind("builtin:", 0) == 0) {
    if (!MakeProceduralTexture(object.reflectance_texture.substr(8), 8).has_value()) {
      reader.Child("reflectance_texture").Fail(fmt::format("unknown built-in texture '{}' (expected one of: {})",
                                                           object.reflectance_texture.substr(8), fmt::join(ProceduralTextureNames(), ", ")));
    }
  } else if (!object.reflectance_texture.empty()) {
    ExpectFile(reader, "reflectance_texture", base_dir);
  }
  if (object.name.empty()) object.name = has_builtin ? object.builtin : std::filesystem::path(object.mesh_file).stem().string();
  reader.Finish();
  return object;
}

Vec3d NonNegativeColor(const JsonReader& reader, const std::string& key, const Vec3d& fallback) {
  const Vec3d v = ReadVec3(reader, key, fallback);
  if (v.minCoeff() < 0) reader.Child(key).Fail("expected non-negative values");
  if (v.maxCoeff() > kMaxScale) reader.Child(key).Fail(fmt::format("expected values of at most {:g}", kMaxScale));
  return v;
}

// Per-channel gains: each > 0 within kMaxScale's range.
Vec3d Gains(const JsonReader& reader, const std::string& key, const Vec3d& fallback) {
  const Vec3d v = ReadVec3(reader, key, fallback);
  if (!(v.minCoeff() > 0)) reader.Child(key).Fail("expected gains > 0");
  if (!(v.minCoeff() >= 1.0 / kMaxScale && v.maxCoeff() <= kMaxScale)) {
    reader.Child(key).Fail(fmt::format("expected gains in [{:g}, {:g}]", 1.0 / kMaxScale, kMaxScale));
  }
  return v;
}

Material ReadMaterial(const JsonReader& reader, const std::string& base_dir) {
  reader.ExpectObject();
  Material material;
  material.group = reader.GetString("group");
  material.color = NonNegativeColor(reader, "color", material.color);
  material.texture = reader.GetString("texture", "");
  if (material.texture.rfind("builtin:", 0) == 0) {
    const std::string name = material.texture.substr(8);
    if (!MakeProceduralTexture(name, 8).has_value()) {
      reader.Child("texture").Fail(fmt::format("unknown built-in texture '{}' (expected one of: {})",
                                               name, fmt::join(ProceduralTextureNames(), ", ")));
    }
  } else if (!material.texture.empty()) {
    ExpectFile(reader, "texture", base_dir);
  }
  material.specular = NonNegativeColor(reader, "specular", material.specular);
  material.shininess = Scale(reader, "shininess", material.shininess);
  reader.Finish();
  return material;
}

VirtualLight ReadLight(const JsonReader& reader) {
  reader.ExpectObject();
  VirtualLight light;
  const std::string type = reader.GetString("type");
  if (type == "point") {
    light.type = VirtualLight::Type::kPoint;
    light.position = ReadPosition(reader, "position");
  } else if (type == "directional" || type == "spot") {
    light.type = type == "spot" ? VirtualLight::Type::kSpot : VirtualLight::Type::kDirectional;
    if (light.type == VirtualLight::Type::kSpot) light.position = ReadPosition(reader, "position");
    light.direction = ReadVec3(reader, "direction");
    if (!(light.direction.cwiseAbs().maxCoeff() > 0)) reader.Child("direction").Fail("expected a nonzero direction");
    light.direction = light.direction.stableNormalized();  // at any scale: normalize() overflows at 1e300
  } else {
    reader.Child("type").Fail(fmt::format("expected \"point\", \"directional\" or \"spot\", found \"{}\"", type));
  }
  if (light.type == VirtualLight::Type::kSpot) {
    light.outer_cone_deg = reader.GetDouble("outer_cone_deg", light.outer_cone_deg);
    if (!(light.outer_cone_deg > 0 && light.outer_cone_deg <= 90)) {
      reader.Child("outer_cone_deg").Fail(fmt::format("expected degrees in (0, 90], found {}", light.outer_cone_deg));
    }
    light.inner_cone_deg = reader.GetDouble("inner_cone_deg", light.inner_cone_deg);
    if (!(light.inner_cone_deg >= 0 && light.inner_cone_deg < light.outer_cone_deg)) {
      reader.Child("inner_cone_deg")
          .Fail(fmt::format("expected degrees in [0, outer_cone_deg = {}), found {}", light.outer_cone_deg,
                            light.inner_cone_deg));
    }
  }
  light.intensity = NonNegativeColor(reader, "intensity", light.intensity);
  light.shadows = reader.GetBool("shadows", true);
  reader.Finish();
  return light;
}

ProjectorResponse ReadResponse(const JsonReader& reader) {
  reader.ExpectObject();
  ProjectorResponse response;
  response.gamma = Gamma(reader, response.gamma);
  if (reader.Has("lut")) {
    const JsonReader lut = reader.Child("lut");
    lut.ExpectArray();
    if (lut.size() < 2) lut.Fail("expected at least 2 rows of [r, g, b]");
    for (size_t i = 0; i < lut.size(); ++i) {
      const std::vector<double> row = lut.At(i).AsDoubleArray(3);
      for (int c = 0; c < 3; ++c) {
        if (row[c] < 0 || row[c] > 1) lut.At(i).Fail("expected emitted fractions in [0, 1]");
        if (i > 0 && row[c] < response.lut.back()[c]) lut.At(i).Fail("expected a non-decreasing response");
      }
      response.lut.push_back({row[0], row[1], row[2]});
    }
  }
  response.gain = Gains(reader, "gain", response.gain);
  response.black_level = reader.GetDouble("black_level", 0.0);
  if (!(response.black_level >= 0 && response.black_level < 1)) {
    reader.Child("black_level").Fail("expected a black level in [0, 1)");
  }
  response.max_intensity = Scale(reader, "max_intensity", response.max_intensity);
  reader.Finish();
  return response;
}

nlohmann::json ResponseToJson(const ProjectorResponse& response) {
  nlohmann::json j;
  j["gamma"] = response.gamma;
  if (!response.lut.empty()) {
    j["lut"] = nlohmann::json::array();
    for (const auto& row : response.lut) j["lut"].push_back({row[0], row[1], row[2]});
  }
  j["gain"] = Vec3ToJson(response.gain);
  j["black_level"] = response.black_level;
  j["max_intensity"] = response.max_intensity;
  return j;
}

// reader["name"] (empty when not given), checked with IsUsableInFileNames when given.
std::string FileNameSafeName(const JsonReader& reader) {
  const std::string name = reader.GetString("name", "");
  if (reader.Has("name") && !IsUsableInFileNames(name)) {
    reader.Child("name").Fail(fmt::format("expected a name that can be part of a file name ({}), found {}", kFileNameRule,
                                          nlohmann::json(name).dump()));
  }
  return name;
}

// Fails at list[i]/name when an earlier entry of `list` has the same name: the jobs write one
// file per name, so the later would overwrite the earlier.
template <typename T>
void CheckNameIsNew(const JsonReader& list, size_t i, const std::vector<T>& earlier, const std::string& name) {
  for (size_t j = 0; j < earlier.size(); ++j) {
    if (earlier[j].name != name) continue;
    const JsonReader entry = list.At(i);
    (entry.Has("name") ? entry.Child("name") : entry)
        .Fail(fmt::format("'{}' is named already at {}", name, JsonPathJoin(list.path(), std::to_string(j))));
  }
}

Viewer ReadViewer(const JsonReader& reader) {
  reader.ExpectObject();
  Viewer viewer;
  viewer.name = FileNameSafeName(reader);
  viewer.position = ReadPosition(reader, "position");
  viewer.target = ReadPosition(reader, "target", viewer.target);
  viewer.up = ReadVec3(reader, "up", viewer.up);
  if (!((viewer.target - viewer.position).norm() > 0)) reader.Child("target").Fail("expected a target different from the position");
  if (!IsUpForView(viewer.up, viewer.target - viewer.position)) reader.Child("up").Fail("expected an up direction not parallel to the view direction");
  viewer.up = viewer.up.stableNormalized();
  viewer.fov_deg = reader.GetDouble("fov_deg", viewer.fov_deg);
  if (!(viewer.fov_deg > 0 && viewer.fov_deg < 170)) reader.Child("fov_deg").Fail("expected a field of view in (0, 170) degrees");
  if (reader.Has("resolution")) ReadResolution(reader, &viewer.width, &viewer.height);
  reader.Finish();
  return viewer;
}

}  // namespace

PinholeCamera Viewer::Camera() const {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fy = camera.fx = 0.5 * height / std::tan(0.5 * fov_deg * kPi / 180.0);
  camera.cx = 0.5 * width;
  camera.cy = 0.5 * height;
  return camera;
}

Rigid3d Viewer::CamFromWorld() const { return LookAt(position, target, up); }

void Projector::Resize(int new_width) {
  SL_CHECK_GT(new_width, 0);
  const double s = double(new_width) / width;
  width = new_width;
  height = std::max(1, static_cast<int>(std::lround(height * s)));
  if (intrinsics) intrinsics = intrinsics->Scaled(s, width, height);
}

bool IsUsableInFileNames(const std::string& name) {
  const auto unsafe = [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f || std::string_view("/\\:*?\"<>|").find(c) != std::string_view::npos;
  };
  return !name.empty() && name != "." && name != ".." && std::none_of(name.begin(), name.end(), unsafe);
}

std::string Project::Resolve(const std::string& path) const { return ResolveAgainst(base_dir, path); }

std::vector<std::string> ShadowFilterNames() { return {"tent", "bilinear"}; }

std::string ShadowFilterName(ShadowFilter filter) { return ShadowFilterNames().at(static_cast<size_t>(filter)); }

std::optional<ShadowFilter> ShadowFilterFromName(const std::string& name) {
  const std::vector<std::string> names = ShadowFilterNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<ShadowFilter>(it - names.begin());
}

std::vector<std::string> BlendMethodNames() { return {"paper", "hard", "edge", "angle"}; }

PinholeCamera IntrinsicsFromJson(const JsonReader& reader, int width, int height) {
  reader.ExpectObject();
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = Positive(reader, "fx", 0);
  camera.fy = Positive(reader, "fy", 0);
  camera.cx = reader.GetDouble("cx");
  camera.cy = reader.GetDouble("cy");
  camera.skew = reader.GetDouble("skew", 0.0);
  // What a projector's lens can be: a field of view under 170 degrees on each axis, the
  // principal point within 10 frame sizes of the frame's centre (lens shift is at most about
  // one), the pixel axes at least 45 degrees apart; beyond these a pixel's ray is not finite.
  const double tan_half_fov = std::tan(85.0 * kPi / 180.0);
  for (const auto& [key, focal, pixels] : {std::tuple("fx", camera.fx, width), std::tuple("fy", camera.fy, height)}) {
    if (!(focal >= 0.5 * pixels / tan_half_fov)) {
      reader.Child(key).Fail(fmt::format("expected a focal length of at least {:.4g} px (a field of view under 170 "
                                         "degrees across {} px), found {}",
                                         0.5 * pixels / tan_half_fov, pixels, focal));
    }
    if (focal > kMaxScale) {
      reader.Child(key).Fail(fmt::format("expected a focal length of at most {:g} px, found {:g}", kMaxScale, focal));
    }
  }
  for (const auto& [key, centre, pixels] : {std::tuple("cx", camera.cx, width), std::tuple("cy", camera.cy, height)}) {
    if (!(std::abs(centre - 0.5 * pixels) <= 10.0 * pixels)) {
      reader.Child(key).Fail(fmt::format("expected a principal point within 10 frame sizes ({} px) of the frame's "
                                         "centre, found {}",
                                         10 * pixels, centre));
    }
  }
  if (!(std::abs(camera.skew) <= camera.fx)) {
    reader.Child("skew").Fail(fmt::format("expected |skew| <= fx = {}, found {}", camera.fx, camera.skew));
  }
  if (reader.Has("distortion")) {
    const std::vector<double> d = reader.GetDoubleArray("distortion", 4);
    if (!(Eigen::Vector4d(d[0], d[1], d[2], d[3]).cwiseAbs().maxCoeff() <= 10.0)) {
      reader.Child("distortion").Fail("expected coefficients k1, k2, p1, p2 within [-10, 10]");
    }
    camera.distortion = {d[0], d[1], d[2], d[3]};
  }
  reader.Finish();
  return camera;
}

Projector ProjectorFromJson(const JsonReader& reader, const std::string& base_dir) {
  reader.ExpectObject();
  Projector projector;
  projector.name = FileNameSafeName(reader);
  ReadResolution(reader, &projector.width, &projector.height);
  if (auto intrinsics = reader.OptionalChild("intrinsics")) {
    projector.intrinsics = IntrinsicsFromJson(*intrinsics, projector.width, projector.height);
  }
  const bool has_matrix = reader.Has("proj_from_world"), has_look_at = reader.Has("look_at");
  if (has_matrix && has_look_at) reader.Fail("expected at most one of \"proj_from_world\" and \"look_at\"");
  if (has_matrix) projector.proj_from_world = ReadRigid(reader, "proj_from_world");
  if (has_look_at) {
    const JsonReader look = reader.Child("look_at");
    look.ExpectObject();
    const Vec3d position = ReadPosition(look, "position"), target = ReadPosition(look, "target");
    const Vec3d up = ReadVec3(look, "up", Vec3d::UnitZ());
    if (!((target - position).norm() > 0) || !IsUpForView(up, target - position)) {
      look.Fail("expected distinct position and target, and an up not parallel to the view");
    }
    look.Finish();
    projector.proj_from_world = LookAt(position, target, up.stableNormalized());
  }
  if (reader.Has("fiducials")) {
    projector.fiducials_file = reader.GetString("fiducials");
    ExpectFile(reader, "fiducials", base_dir);
  }
  if (auto response = reader.OptionalChild("response")) projector.response = ReadResponse(*response);
  if (reader.Has("report")) projector.report = reader.Child("report").json();
  if (!projector.IsCalibrated() && projector.fiducials_file.empty()) {
    reader.Fail("expected \"intrinsics\" with a pose (\"proj_from_world\" or \"look_at\"), or a \"fiducials\" file to calibrate from");
  }
  reader.Finish();
  return projector;
}

nlohmann::json ProjectorToJson(const Projector& projector) {
  nlohmann::json j;
  if (!projector.name.empty()) j["name"] = projector.name;
  j["resolution"] = {projector.width, projector.height};
  if (projector.intrinsics) {
    const PinholeCamera& c = *projector.intrinsics;
    j["intrinsics"] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"skew", c.skew},
                       {"distortion", {c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2}}};
  }
  if (projector.proj_from_world) j["proj_from_world"] = RigidToJson(*projector.proj_from_world);
  if (!projector.fiducials_file.empty()) j["fiducials"] = projector.fiducials_file;
  j["response"] = ResponseToJson(projector.response);
  if (!projector.report.is_null()) j["report"] = projector.report;
  return j;
}

void CheckCalibratedProjector(const Projector& projector, const std::string& file) {
  nlohmann::json json = ProjectorToJson(projector);
  json.erase("fiducials");  // resolved against a project's directory, which there is none of here
  try {
    ProjectorFromJson(JsonReader(json, file), "");
  } catch (const InputError& e) {
    throw FileError(projector.fiducials_file,
                    std::string("calibration failed: the solution is not a projector a project can hold: ") + e.what());
  }
}

Project ProjectFromJson(const nlohmann::json& json, const std::string& file, const std::string& base_dir) {
  const JsonReader root(json, file);
  root.ExpectObject();
  Project project;
  project.file = file;
  project.base_dir = base_dir;
  project.schema_version = IntInRange(root, "schema_version", std::nullopt, kProjectSchemaVersion, kProjectSchemaVersion,
                                      fmt::format("schema_version {}", kProjectSchemaVersion));
  project.name = root.Has("name") ? FileNameSafeName(root) : std::filesystem::path(file).stem().string();
  const JsonReader objects = root.Child("objects");
  objects.ExpectArray();
  if (objects.size() == 0) objects.Fail("expected at least one physical object");
  for (size_t i = 0; i < objects.size(); ++i) project.objects.push_back(ReadObject(objects.At(i), base_dir));

  if (auto appearance = root.OptionalChild("appearance")) {
    appearance->ExpectObject();
    project.appearance.ambient = NonNegativeColor(*appearance, "ambient", Vec3d::Zero());
    if (auto materials = appearance->OptionalChild("materials")) {
      materials->ExpectArray();
      for (size_t i = 0; i < materials->size(); ++i) {
        Material material = ReadMaterial(materials->At(i), base_dir);
        const auto& given = project.appearance.materials;
        const auto earlier = std::find_if(given.begin(), given.end(), [&](const Material& m) { return m.group == material.group; });
        if (earlier != given.end()) {
          materials->At(i).Child("group").Fail(fmt::format("material group '{}' has a material already, at "
                                                           "/appearance/materials/{}",
                                                           material.group, earlier - given.begin()));
        }
        project.appearance.materials.push_back(std::move(material));
      }
    }
    if (auto lights = appearance->OptionalChild("lights")) {
      lights->ExpectArray();
      if (lights->size() > static_cast<size_t>(kMaxVirtualLights)) {
        lights->Fail(fmt::format("expected at most {} lights (as many as the renderer draws), found {}", kMaxVirtualLights,
                                 lights->size()));
      }
      for (size_t i = 0; i < lights->size(); ++i) project.appearance.lights.push_back(ReadLight(lights->At(i)));
    }
    appearance->Finish();
  }
  if (auto projectors = root.OptionalChild("projectors")) {
    projectors->ExpectArray();
    for (size_t i = 0; i < projectors->size(); ++i) {
      Projector projector = ProjectorFromJson(projectors->At(i), base_dir);
      if (projector.name.empty()) projector.name = fmt::format("projector{}", i);
      CheckNameIsNew(*projectors, i, project.projectors, projector.name);
      project.projectors.push_back(std::move(projector));
    }
  }
  if (auto viewers = root.OptionalChild("viewers")) {
    viewers->ExpectArray();
    for (size_t i = 0; i < viewers->size(); ++i) {
      Viewer viewer = ReadViewer(viewers->At(i));
      if (viewer.name.empty()) viewer.name = fmt::format("viewer{}", i);
      CheckNameIsNew(*viewers, i, project.viewers, viewer.name);
      project.viewers.push_back(viewer);
    }
  }
  if (auto render = root.OptionalChild("render")) {
    render->ExpectObject();
    RenderOptions& r = project.render;
    r.theta_max_deg = render->GetDouble("theta_max_deg", r.theta_max_deg);
    if (!(r.theta_max_deg > 0 && r.theta_max_deg < 90)) render->Child("theta_max_deg").Fail("expected an angle in (0, 90) degrees");
    if (render->Has("brightness")) {
      const JsonReader b = render->Child("brightness");
      if (b.IsString()) {
        if (b.AsString() != "auto") b.Fail(fmt::format("expected \"auto\" or {}", kBrightnessRange));
      } else {
        r.brightness = b.AsDouble();
        if (!BrightnessInRange(*r.brightness)) {
          b.Fail(fmt::format("expected \"auto\" or {}, found {:g}", kBrightnessRange, *r.brightness));
        }
      }
    }
    r.clip_percentile = render->GetDouble("clip_percentile", r.clip_percentile);
    if (!(r.clip_percentile > 50 && r.clip_percentile <= 100)) render->Child("clip_percentile").Fail("expected a percentile in (50, 100]");
    r.supersampling = IntInRange(*render, "supersampling", r.supersampling, 1, 8, "1..8");
    const int64_t bits = render->GetInt("frame_bits", r.frame_bits);
    if (bits != 8 && bits != 16) render->Child("frame_bits").Fail(fmt::format("expected 8 or 16 bits per channel, found {}", bits));
    r.frame_bits = static_cast<int>(bits);
    r.dither = render->GetBool("dither", r.dither);
    if (render->Has("shadow_map_size")) {
      const JsonReader size = render->Child("shadow_map_size");
      const std::string expected = fmt::format("expected \"auto\" or {}..{} texels per side", kMinShadowMapSize, kMaxShadowMapSize);
      if (size.IsString()) {
        if (size.AsString() != "auto") size.Fail(expected + ", found \"" + size.AsString() + "\"");
      } else {
        const int64_t texels = size.AsInt();
        if (texels < kMinShadowMapSize || texels > kMaxShadowMapSize) size.Fail(fmt::format("{}, found {}", expected, texels));
        r.shadow_map_size = static_cast<int>(texels);
      }
    }
    if (render->Has("shadow_filter")) {
      const std::string name = render->GetString("shadow_filter");
      const std::optional<ShadowFilter> filter = ShadowFilterFromName(name);
      if (!filter) {
        render->Child("shadow_filter")
            .Fail(fmt::format("expected one of: {}, found \"{}\"", fmt::join(ShadowFilterNames(), ", "), name));
      }
      r.shadow_filter = *filter;
    }
    render->Finish();
  }
  if (auto blend = root.OptionalChild("blend")) {
    blend->ExpectObject();
    BlendOptions& b = project.blend;
    b.method = blend->GetString("method", b.method);
    const auto names = BlendMethodNames();
    if (std::find(names.begin(), names.end(), b.method) == names.end()) {
      blend->Child("method").Fail(fmt::format("expected one of: {}", fmt::join(names, ", ")));
    }
    b.discontinuity_ratio = Scale(*blend, "discontinuity_ratio", b.discontinuity_ratio);
    blend->Finish();
  }
  if (auto reality = root.OptionalChild("reality")) {
    reality->ExpectObject();
    Reality& r = project.reality;
    r.bounces = IntInRange(*reality, "bounces", 0, 0, 8, "0..8 bounces");
    r.samples = IntInRange(*reality, "samples", 16, 1, 4096, "1..4096 samples");
    r.ambient = NonNegativeColor(*reality, "ambient", Vec3d::Zero());
    r.exposure = Scale(*reality, "exposure", 1.0);
    r.supersampling = IntInRange(*reality, "supersampling", 1, 1, 8, "1..8");
    if (auto projectors = reality->OptionalChild("projectors")) {
      projectors->ExpectArray();
      for (size_t i = 0; i < projectors->size(); ++i) {
        const JsonReader pr = projectors->At(i);
        pr.ExpectObject();
        TrueProjectorSettings t;
        t.name = pr.GetString("name");
        const Projector* estimated = nullptr;
        for (const Projector& p : project.projectors) {
          if (p.name == t.name) estimated = &p;
        }
        if (estimated == nullptr) pr.Child("name").Fail(fmt::format("no projector named '{}' in /projectors", t.name));
        CheckNameIsNew(*projectors, i, r.projectors, t.name);
        if (auto intrinsics = pr.OptionalChild("intrinsics")) t.intrinsics = IntrinsicsFromJson(*intrinsics, estimated->width, estimated->height);
        t.position_offset = ReadPosition(pr, "position_offset", Vec3d::Zero());
        t.rotation_offset_deg = ReadVec3(pr, "rotation_offset_deg", Vec3d::Zero());
        if (pr.Has("gain")) t.gain = Gains(pr, "gain", Vec3d::Ones());
        if (pr.Has("gamma")) t.gamma = Gamma(pr, 2.2);
        if (pr.Has("black_level")) {
          t.black_level = pr.GetDouble("black_level");
          if (!(*t.black_level >= 0 && *t.black_level < 1)) pr.Child("black_level").Fail("expected a black level in [0, 1)");
        }
        if (pr.Has("max_intensity")) t.max_intensity = Scale(pr, "max_intensity", 1.0);
        t.vignetting = pr.GetDouble("vignetting", 0.0);
        if (t.vignetting < 0) pr.Child("vignetting").Fail("expected vignetting >= 0");
        pr.Finish();
        r.projectors.push_back(t);
      }
    }
    reality->Finish();
  }
  root.Finish();
  return project;
}

Project ReadProject(const std::string& path) {
  const nlohmann::json json = ReadJsonFile(path);
  const std::string base_dir = std::filesystem::absolute(path).parent_path().string();
  return ProjectFromJson(json, path, base_dir);
}

nlohmann::json ProjectToJson(const Project& project) {
  nlohmann::json j;
  j["schema_version"] = project.schema_version;
  if (!project.name.empty()) j["name"] = project.name;
  j["objects"] = nlohmann::json::array();
  for (const PhysicalObject& o : project.objects) {
    nlohmann::json jo;
    jo["name"] = o.name;
    if (!o.builtin.empty()) jo["builtin"] = o.builtin;
    else jo["mesh"] = o.mesh_file;
    jo["unit_scale"] = o.import.unit_scale;
    jo["up_axis"] = UpAxisName(o.import.up_axis);
    if (o.closed_pieces_inward) jo["closed_pieces"] = "inward";
    jo["world_from_object"] = RigidToJson(o.world_from_object);
    jo["reflectance"] = o.reflectance;
    if (!o.reflectance_texture.empty()) jo["reflectance_texture"] = o.reflectance_texture;
    j["objects"].push_back(jo);
  }
  nlohmann::json appearance;
  appearance["ambient"] = Vec3ToJson(project.appearance.ambient);
  appearance["materials"] = nlohmann::json::array();
  for (const Material& m : project.appearance.materials) {
    nlohmann::json jm = {{"group", m.group}, {"color", Vec3ToJson(m.color)},
                         {"specular", Vec3ToJson(m.specular)}, {"shininess", m.shininess}};
    if (!m.texture.empty()) jm["texture"] = m.texture;
    appearance["materials"].push_back(jm);
  }
  appearance["lights"] = nlohmann::json::array();
  for (const VirtualLight& l : project.appearance.lights) {
    nlohmann::json jl;
    if (l.type == VirtualLight::Type::kPoint) {
      jl["type"] = "point";
      jl["position"] = Vec3ToJson(l.position);
    } else if (l.type == VirtualLight::Type::kSpot) {
      jl["type"] = "spot";
      jl["position"] = Vec3ToJson(l.position);
      jl["direction"] = Vec3ToJson(l.direction);
      jl["inner_cone_deg"] = l.inner_cone_deg;
      jl["outer_cone_deg"] = l.outer_cone_deg;
    } else {
      jl["type"] = "directional";
      jl["direction"] = Vec3ToJson(l.direction);
    }
    jl["intensity"] = Vec3ToJson(l.intensity);
    jl["shadows"] = l.shadows;
    appearance["lights"].push_back(jl);
  }
  j["appearance"] = appearance;
  j["projectors"] = nlohmann::json::array();
  for (const Projector& p : project.projectors) j["projectors"].push_back(ProjectorToJson(p));
  j["viewers"] = nlohmann::json::array();
  for (const Viewer& v : project.viewers) {
    j["viewers"].push_back({{"name", v.name}, {"position", Vec3ToJson(v.position)},
                            {"target", Vec3ToJson(v.target)}, {"up", Vec3ToJson(v.up)},
                            {"fov_deg", v.fov_deg}, {"resolution", {v.width, v.height}}});
  }
  nlohmann::json render = {{"theta_max_deg", project.render.theta_max_deg},
                           {"clip_percentile", project.render.clip_percentile},
                           {"supersampling", project.render.supersampling},
                           {"frame_bits", project.render.frame_bits},
                           {"dither", project.render.dither},
                           {"shadow_map_size", project.render.shadow_map_size ? nlohmann::json(*project.render.shadow_map_size)
                                                                              : nlohmann::json("auto")},
                           {"shadow_filter", ShadowFilterName(project.render.shadow_filter)}};
  if (project.render.brightness) render["brightness"] = *project.render.brightness;
  else render["brightness"] = "auto";
  j["render"] = render;
  j["blend"] = {{"method", project.blend.method}, {"discontinuity_ratio", project.blend.discontinuity_ratio}};
  const Reality& r = project.reality;
  nlohmann::json reality = {{"bounces", r.bounces}, {"samples", r.samples}, {"ambient", Vec3ToJson(r.ambient)},
                            {"exposure", r.exposure}, {"supersampling", r.supersampling}};
  reality["projectors"] = nlohmann::json::array();
  for (const TrueProjectorSettings& t : r.projectors) {
    nlohmann::json jt = {{"name", t.name}, {"position_offset", Vec3ToJson(t.position_offset)},
                         {"rotation_offset_deg", Vec3ToJson(t.rotation_offset_deg)}, {"vignetting", t.vignetting}};
    if (t.intrinsics) {
      const PinholeCamera& c = *t.intrinsics;
      jt["intrinsics"] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"skew", c.skew},
                          {"distortion", {c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2}}};
    }
    if (t.gain) jt["gain"] = Vec3ToJson(*t.gain);
    if (t.gamma) jt["gamma"] = *t.gamma;
    if (t.black_level) jt["black_level"] = *t.black_level;
    if (t.max_intensity) jt["max_intensity"] = *t.max_intensity;
    reality["projectors"].push_back(jt);
  }
  j["reality"] = reality;
  return j;
}

void WriteProject(const std::string& path, const Project& project) {
  WriteJsonFile(path, ProjectToJson(project));
}

}  // namespace shaderlamps
