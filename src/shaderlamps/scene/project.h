// The project file (project.json, docs/file_formats.md): the physical objects, their virtual
// appearance, the projectors, the viewers and the options of a shader-lamps installation.
// Reading is strict: an unknown key, a wrong type or an impossible value is an InputError that
// names the file, the JSON path and what was expected. Relative paths are relative to the
// project file's directory. Units: metres, radians in code (degrees in the file where named
// *_deg); frames as in docs/conventions.md.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shaderlamps/core/json.h"
#include "shaderlamps/geometry/mesh_io.h"
#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

inline constexpr int kProjectSchemaVersion = 1;

struct PhysicalObject {
  std::string name;
  std::string builtin;    // a BuiltinObjectNames() entry, or empty
  std::string mesh_file;  // as written in the file; use Project::Resolve
  MeshImportOptions import;
  // A mesh file's closed pieces are turned inward when it is repaired (RepairMesh's
  // closed_pieces_inward; "closed_pieces": "inward"): the surface of a cavity seen from
  // inside, such as a room modelled as one closed box. Outward by default.
  bool closed_pieces_inward = false;
  Rigid3d world_from_object;
  double reflectance = 0.8;  // k_u in (0, 1]: white paint is about 0.8
  // The true reflectance as a texture (RGB, over the mesh's UVs), known to the digital twin
  // only: the system itself shades with `reflectance`. "builtin:<name>", an image, or empty.
  std::string reflectance_texture;
};

struct Material {
  std::string group;                    // material group name in the mesh
  Vec3d color = Vec3d(0.8, 0.8, 0.8);   // linear RGB albedo (multiplies the texture)
  std::string texture;                  // "builtin:<name>", an image path, or empty
  Vec3d specular = Vec3d::Zero();       // linear RGB Blinn-Phong specular colour
  double shininess = 32.0;              // Blinn-Phong exponent, > 0
};

// A virtual light. A spot light is a point light whose intensity falls off about its axis as
// glTF's KHR_lights_punctual has it (shading.h's SpotConeFactor): full within inner_cone_deg
// of the axis, none beyond outer_cone_deg.
struct VirtualLight {
  enum class Type { kPoint, kDirectional, kSpot };
  Type type = Type::kPoint;
  Vec3d position = Vec3d::Zero();      // point and spot light, world
  Vec3d direction = -Vec3d::UnitZ();   // directional: the direction the light travels; spot: its axis; unit
  Vec3d intensity = Vec3d::Ones();     // point and spot (on its axis): W/sr per channel; directional: W/m²
  double inner_cone_deg = 0.0;         // spot: half angles about the axis, 0 <= inner < outer <= 90
  double outer_cone_deg = 45.0;
  bool shadows = true;

  // A point or spot light: at a position, its irradiance falling off as 1 / d^2.
  bool IsPositional() const { return type != Type::kDirectional; }
};

// The most virtual lights a project may have: as many as the renderer draws in one frame
// pass (frame.frag's kMaxLights, which the renderer defines from this).
constexpr int kMaxVirtualLights = 4;

struct Appearance {
  std::vector<Material> materials;
  std::vector<VirtualLight> lights;  // at most kMaxVirtualLights
  Vec3d ambient = Vec3d::Zero();  // radiance added to every lit point, linear RGB
};

// How a projector turns a drive value d in [0, 1] into light, per channel c:
//   emitted_c = black_level + (1 - black_level) * gain_c * response_c(d)
// with response_c(d) = d^gamma, or the LUT (rows of emitted fraction at d = i / (rows - 1)).
// max_intensity is the radiant intensity (W/sr) of a full-white pixel on the optical axis.
struct ProjectorResponse {
  double gamma = 2.2;
  std::vector<std::array<double, 3>> lut;  // empty: use gamma
  Vec3d gain = Vec3d::Ones();
  double black_level = 0.0;  // fraction of full white emitted at d = 0, in [0, 1)
  double max_intensity = 1.0;
};

struct Projector {
  std::string name;
  int width = 0, height = 0;
  std::optional<PinholeCamera> intrinsics;  // carries width/height too
  std::optional<Rigid3d> proj_from_world;
  std::string fiducials_file;  // CSV of fiducial clicks, for calibration
  ProjectorResponse response;
  nlohmann::json report;  // calibration report, kept as written

  bool IsCalibrated() const { return intrinsics.has_value() && proj_from_world.has_value(); }
  // The same projector at `new_width` pixels wide (same field of view, aspect kept): for
  // quick runs and small test frames.
  void Resize(int new_width);
  Vec3d CentreInWorld() const { return proj_from_world->InverseOrigin(); }
};

struct Viewer {
  std::string name;
  Vec3d position = Vec3d::Zero();
  Vec3d target = Vec3d::Zero();
  Vec3d up = Vec3d::UnitZ();
  double fov_deg = 40.0;  // vertical field of view
  int width = 640, height = 480;

  // Camera looking from position to target with square pixels and the principal point at
  // the image centre.
  PinholeCamera Camera() const;
  Rigid3d CamFromWorld() const;
};

// The shadow map sizes a project may ask for (RenderOptions::shadow_map_size): at most 8192
// texels per side, 256 MB of GPU memory per light.
inline constexpr int kMinShadowMapSize = 64;
inline constexpr int kMaxShadowMapSize = 8192;

// How the shading pass filters a shadow's edge from a light's shadow map
// (RenderOptions::shadow_filter; render/shaders/frame.frag's ShadowVisibility).
enum class ShadowFilter {
  // 2 x 2 hardware-bilinear comparison taps half a texel apart, a tent over 3 x 3 texels: lit
  // to shadowed over 2 texels across an edge along the map's rows or columns.
  kTent,
  // One bilinear comparison tap: lit to shadowed over 1 texel, at a quarter of the tent's
  // lookups; the bilinear weights show as steps a texel apart along an edge oblique to the
  // map's rows. At the automatic map size (edges a projector pixel wide) the map also has a
  // quarter of the tent's texels, drawn again where a light moves.
  kBilinear,
};
// "tent", "bilinear": the project file's names, in ShadowFilter's order; the filter of a
// name (empty for none of them).
std::vector<std::string> ShadowFilterNames();
std::string ShadowFilterName(ShadowFilter filter);
std::optional<ShadowFilter> ShadowFilterFromName(const std::string& name);

struct RenderOptions {
  double theta_max_deg = 60.0;        // paper §4.2: surfaces more oblique than this are unlit
  std::optional<double> brightness;   // global scale s; empty = automatic
  double clip_percentile = 99.9;      // automatic s fits this percentile of required values
  int supersampling = 1;
  // Bits per channel of the frames the projectors are sent: 16, or 8 (most projector inputs;
  // the drive values are then reduced to 256 levels before they are written or simulated).
  int frame_bits = 16;
  // With 8-bit frames: ordered dithering (image/color.h DitherTo8Bit) instead of rounding,
  // so that smooth gradients show fine noise instead of bands.
  bool dither = true;
  // Texels per side of each virtual light's shadow map (it frames the scene: render/renderer.h
  // ShadowTexelWidth; the filtered shadow edge is ShadowEdgeWidth wide on it: 2 texels with
  // the tent filter, 1 with bilinear). Empty = automatic: the edge about one pixel of the
  // finest projector wide (pipeline/render_job.h). Smaller maps draw faster where a light
  // moves and blur the edges (docs/performance.md).
  std::optional<int> shadow_map_size;
  // How the frames filter the shadows' edges (ShadowFilter; "tent" or "bilinear").
  ShadowFilter shadow_filter = ShadowFilter::kTent;
};

struct BlendOptions {
  std::string method = "paper";      // paper | hard | edge | angle
  double discontinuity_ratio = 0.05;  // neighbour distance / depth that marks a depth edge
};

// How reality differs from what the system estimated, for the digital twin (simulate/).
// Everything defaults to "as estimated".
struct TrueProjectorSettings {
  std::string name;                         // a projector of the project
  std::optional<PinholeCamera> intrinsics;  // the true ones (with distortion), else estimated
  Vec3d position_offset = Vec3d::Zero();    // true centre minus estimated, world metres
  Vec3d rotation_offset_deg = Vec3d::Zero();  // small rotation (x, y, z of the projector frame)
  std::optional<Vec3d> gain;                // true per-channel gain
  std::optional<double> gamma, black_level, max_intensity;
  double vignetting = 0.0;                  // cos^k fall-off to the image corners
};

struct Reality {
  std::vector<TrueProjectorSettings> projectors;
  int bounces = 0;             // interreflection bounces
  int samples = 16;            // Monte Carlo samples per viewer pixel
  Vec3d ambient = Vec3d::Zero();  // room light, irradiance W/m²
  double exposure = 1.0;       // viewer cameras
  int supersampling = 1;       // viewer rays per pixel side
};

struct Project {
  int schema_version = kProjectSchemaVersion;
  std::string name;
  std::string file;      // where it was read from (empty if built in memory)
  std::string base_dir;  // directory for relative paths
  std::vector<PhysicalObject> objects;
  Appearance appearance;
  std::vector<Projector> projectors;
  std::vector<Viewer> viewers;
  RenderOptions render;
  BlendOptions blend;
  Reality reality;

  // A path from the file made absolute against base_dir.
  std::string Resolve(const std::string& path) const;
};

// World positions (lights, viewers, projectors, objects) within this many metres of the origin:
// far beyond any scene a projector lights (a distant source is a directional light), and near
// enough that a view's depth range about the scene stays resolvable in double precision and
// the shaders' float positions stay finite. A distance, so that a pose's translation (the
// rotated centre) holds it exactly when the centre does.
constexpr double kMaxWorldDistance = 1e6;
bool IsWorldPosition(const Vec3d& v);

// Whether `name` can be part of a file name, as projector, viewer and project names become
// (frame_<projector>.png, perceived_<viewer>.png, the evaluation's <project>/ folder): not
// empty, "." or "..", and no / \ : * ? " < > | (the path separators and the others a file
// name on Windows cannot hold) nor a control character. Letters beyond ASCII (UTF-8) are kept.
// The project reader checks every name given; kFileNameRule is the rule as errors say it.
bool IsUsableInFileNames(const std::string& name);
inline constexpr const char* kFileNameRule =
    "not empty, \".\" or \"..\"; no / \\ : * ? \" < > | or control characters";

// The scales a project gives lie within [1 / kMaxScale, kMaxScale]: radiometric values (light
// intensities, colours, ambient radiance, a projector's max_intensity and gains; colours and
// intensities may also be 0), shininess, exposure, focal lengths in pixels, unit scales and the
// discontinuity ratio. Wide enough for any unit, and narrow enough that the shaders' float
// products and quotients of them stay finite and normal (a max_intensity of 1e40 gave black
// frames; a shininess of 1e39 is infinite as a float). render.brightness is bounded only by a
// float's normal range (BrightnessInRange): the automatic s spans what these scales multiply to.
constexpr double kMaxScale = 1e6;

// Whether a global brightness s given by the user (render.brightness, `render --brightness`)
// is one the shaders can multiply by: a normal float, so neither 0 nor infinite there (1e39
// is infinite as a float, and 0 times it NaN). kBrightnessRange says it.
inline bool BrightnessInRange(double s) {
  return s >= std::numeric_limits<float>::min() && s <= std::numeric_limits<float>::max();
}
inline constexpr const char* kBrightnessRange = "a number in [1.2e-38, 3.4e38] (a float's normal range)";

Project ReadProject(const std::string& path);
// `file` and `base_dir` are used for messages and relative paths.
Project ProjectFromJson(const nlohmann::json& json, const std::string& file,
                        const std::string& base_dir);
nlohmann::json ProjectToJson(const Project& project);
void WriteProject(const std::string& path, const Project& project);

// The projector object, shared by project files and `shaderlamps calibrate` output.
// Fails on missing fiducial files resolved against base_dir.
Projector ProjectorFromJson(const JsonReader& reader, const std::string& base_dir);
nlohmann::json ProjectorToJson(const Projector& projector);
// For a projector just calibrated from projector.fiducials_file, before it is written as
// `file` or used: throws InputError naming the fiducials file ("calibration failed: the
// solution is not a projector a project can hold: " and the reader's error for `file` and its
// JSON path) unless a project file could hold it. A round trip through ProjectorToJson and
// ProjectorFromJson, the one source of the checks of intrinsics and pose (the fiducials file
// itself is not looked for).
void CheckCalibratedProjector(const Projector& projector, const std::string& file);

// The "intrinsics" object: fx, fy (> 0), cx, cy, optional skew and distortion [k1, k2, p1, p2].
PinholeCamera IntrinsicsFromJson(const JsonReader& reader, int width, int height);

std::vector<std::string> BlendMethodNames();

}  // namespace shaderlamps
