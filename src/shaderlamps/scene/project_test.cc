#include "shaderlamps/scene/project.h"

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "shaderlamps/core/atomic_file.h"

namespace shaderlamps {
namespace {

const std::string kExamples = std::string(SL_SOURCE_DIR) + "/examples/";

std::string OutPath(const std::string& name) {
  auto dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "project";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(ReadProject, ExamplesAreValid) {
  const Project vase = ReadProject(kExamples + "vase_2proj.json");
  EXPECT_EQ(vase.projectors.size(), 2u);
  EXPECT_EQ(ReadProject(kExamples + "palace_3proj.json").projectors.size(), 3u);
  EXPECT_EQ(ReadProject(kExamples + "wall_occluder_2proj.json").projectors.size(), 2u);
  ASSERT_TRUE(vase.projectors[0].IsCalibrated());
  EXPECT_NEAR(vase.projectors[0].CentreInWorld().x(), -0.75, 1e-12);
  EXPECT_DOUBLE_EQ(vase.projectors[0].intrinsics->cy, 700);
  EXPECT_EQ(vase.appearance.materials[0].texture, "builtin:glaze");
}

// JSON equality with numbers compared to 1e-12 (poses pass through a quaternion).
bool NearlyEqual(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return std::abs(a.get<double>() - b.get<double>()) < 1e-12;
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key()) || !NearlyEqual(it.value(), b[it.key()])) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (size_t i = 0; i < a.size(); ++i) {
      if (!NearlyEqual(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

TEST(WriteProject, RoundTrips) {
  for (const char* name : {"vase_2proj.json", "palace_3proj.json", "wall_occluder_2proj.json"}) {
    Project project = ReadProject(kExamples + name);
    const bool set_size = std::string(name) == "palace_3proj.json";
    if (set_size) {  // settings none of the examples makes
      project.render.shadow_map_size = 2048;
      project.render.shadow_filter = ShadowFilter::kBilinear;
    }
    const std::string path = OutPath(name);
    WriteProject(path, project);
    const Project again = ReadProject(path);
    EXPECT_TRUE(NearlyEqual(ProjectToJson(again), ProjectToJson(project))) << name;
    EXPECT_EQ(again.render.shadow_map_size, set_size ? std::optional<int>(2048) : std::nullopt) << name;
    EXPECT_EQ(again.render.shadow_filter, set_size ? ShadowFilter::kBilinear : ShadowFilter::kTent) << name;
  }
}

std::string ErrorFor(const std::string& json_text) {
  try {
    ProjectFromJson(nlohmann::json::parse(json_text), "p.json", "/tmp");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

constexpr const char* kProjector =
    R"({"resolution": [1024, 768], "intrinsics": {"fx": 1000, "fy": 1000, "cx": 512, "cy": 700},
        "look_at": {"position": [0, -2, 0], "target": [0, 0, 0]}})";

std::string WithProjector(const std::string& projector) {
  return R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "projectors": [)" + projector + "]}";
}

TEST(ProjectFromJson, ImpossibleValuesNameThePath) {
  EXPECT_EQ(ErrorFor(WithProjector(kProjector)), "no error");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "colour": 1})"),
            "p.json: at /colour: unknown key (expected one of: appearance, blend, name, objects, "
            "projectors, reality, render, schema_version, viewers)");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase", "reflectance": 1.5}]})"),
            "p.json: at /objects/0/reflectance: expected a reflectance k_u in (0, 1], found 1.5");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "teapot"}]})"),
            "p.json: at /objects/0/builtin: unknown built-in object 'teapot' (expected one of: "
            "vase, palace, wall_occluder)");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"mesh": "nope.stl"}]})"),
            "p.json: at /objects/0/mesh: '/tmp/nope.stl' cannot open: no such file");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"mesh": "/dev/null"}]})"),
            "p.json: at /objects/0/mesh: '/dev/null' is not a regular file (a pipe, device or socket), expected a "
            "file");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"mesh": "/tmp"}]})"),
            "p.json: at /objects/0/mesh: '/tmp' is a directory, expected a file");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"brightness": 1e39}})"),
            "p.json: at /render/brightness: expected \"auto\" or a number in [1.2e-38, 3.4e38] (a float's normal "
            "range), found 1e+39");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"brightness": 0}})"),
            "p.json: at /render/brightness: expected \"auto\" or a number in [1.2e-38, 3.4e38] (a float's normal "
            "range), found 0");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"brightness": 1e30}})"),
            "no error");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"frame_bits": 10}})"),
            "p.json: at /render/frame_bits: expected 8 or 16 bits per channel, found 10");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"frame_bits": 8, "dither": false}})"),
            "no error");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_map_size": 32}})"),
            "p.json: at /render/shadow_map_size: expected \"auto\" or 64..8192 texels per side, found 32");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_map_size": 16384}})"),
            "p.json: at /render/shadow_map_size: expected \"auto\" or 64..8192 texels per side, found 16384");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_map_size": "big"}})"),
            "p.json: at /render/shadow_map_size: expected \"auto\" or 64..8192 texels per side, found \"big\"");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_map_size": "auto"}})"),
            "no error");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_map_size": 1024.5}})"),
            "p.json: at /render/shadow_map_size: expected an integer, found a number");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_filter": "box"}})"),
            "p.json: at /render/shadow_filter: expected one of: tent, bilinear, found \"box\"");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_filter": 1}})"),
            "p.json: at /render/shadow_filter: expected a string, found a number");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"shadow_filter": "bilinear"}})"),
            "no error");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"dither": 1}})"),
            "p.json: at /render/dither: expected true or false, found a number");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 2, "objects": []})"),
            "p.json: at /schema_version: expected schema_version 1, found 2");
  // Integers are range-checked as read, not after a cast to int (which would wrap 2^32 + 1 to 1).
  EXPECT_EQ(ErrorFor(R"({"objects": [{"builtin": "vase"}]})"), "p.json: at /schema_version: missing required key");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1e12, "objects": []})"),
            "p.json: at /schema_version: expected schema_version 1, found 1000000000000");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 4294967297, "objects": []})"),
            "p.json: at /schema_version: expected schema_version 1, found 4294967297");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "reality": {"bounces": 4294967297}})"),
            "p.json: at /reality/bounces: expected 0..8 bounces, found 4294967297");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "reality": {"samples": 0}})"),
            "p.json: at /reality/samples: expected 1..4096 samples, found 0");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "reality": {"supersampling": 4294967298}})"),
            "p.json: at /reality/supersampling: expected 1..8, found 4294967298");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "render": {"supersampling": 9}})"),
            "p.json: at /render/supersampling: expected 1..8, found 9");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase", "closed_pieces": "inward"}]})"),
            "p.json: at /objects/0/closed_pieces: applies to mesh files (a built-in object is closed and outward)");
  const std::string tetrahedron = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron.obj";
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"mesh": ")" + tetrahedron + R"(", "closed_pieces": "in"}]})"),
            "p.json: at /objects/0/closed_pieces: expected \"outward\" or \"inward\", found \"in\"");
  const Project room = ProjectFromJson(
      nlohmann::json::parse(R"({"schema_version": 1, "objects": [{"mesh": ")" + tetrahedron + R"(", "closed_pieces": "inward"}]})"),
      "p.json", "/tmp");
  EXPECT_TRUE(room.objects.at(0).closed_pieces_inward);
  EXPECT_EQ(ProjectToJson(room)["objects"][0]["closed_pieces"], "inward");
  EXPECT_TRUE(ProjectFromJson(ProjectToJson(room), "p.json", "/tmp").objects.at(0).closed_pieces_inward);
  EXPECT_FALSE(ProjectToJson(ProjectFromJson(nlohmann::json::parse(WithProjector(kProjector)), "p.json", "/tmp"))["objects"][0]
                   .contains("closed_pieces"));
  // World positions within 1e6 m of the origin (a light at 1e20 m made its shadow map's view
  // degenerate: an internal error).
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "appearance": {"lights": [
                         {"type": "point", "position": [1e20, 0, 0]}]}})"),
            "p.json: at /appearance/lights/0/position: expected a position within 1e+06 m of the origin, "
            "found [1e+20, 0, 0]");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "viewers": [
                         {"position": [0, -1, 0], "target": [0, 0, -2e6]}]})"),
            "p.json: at /viewers/0/target: expected a position within 1e+06 m of the origin, "
            "found [0, 0, -2000000]");
  EXPECT_EQ(ErrorFor(WithProjector(std::string(kProjector).replace(std::string(kProjector).find("[0, -2, 0]"), 10,
                                                                   "[0, -2e300, 0]"))),
            "p.json: at /projectors/0/look_at/position: expected a position within 1e+06 m of the origin, "
            "found [0, -2e+300, 0]");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase", "world_from_object":
                         [1, 0, 0, 0, 0, 1, 0, 3e6, 0, 0, 1, 0, 0, 0, 0, 1]}]})"),
            "p.json: at /objects/0/world_from_object: expected a translation within 1e+06 m of the origin");
  // Intrinsics a lens can have (beyond them a pixel's ray was not finite: Embree aborted).
  const std::string k = kProjector;
  const auto with_k = [&](const std::string& from, const std::string& to) {
    return ErrorFor(WithProjector(std::string(k).replace(k.find(from), from.size(), to)));
  };
  EXPECT_EQ(with_k("\"fx\": 1000", "\"fx\": 1e-300"),
            "p.json: at /projectors/0/intrinsics/fx: expected a focal length of at least 44.79 px (a field of view "
            "under 170 degrees across 1024 px), found 1e-300");
  EXPECT_EQ(with_k("\"cx\": 512", "\"cx\": -1e300"),
            "p.json: at /projectors/0/intrinsics/cx: expected a principal point within 10 frame sizes (10240 px) of "
            "the frame's centre, found -1e+300");
  EXPECT_EQ(with_k("\"cy\": 700", "\"cy\": 7000"), "no error");  // lens shift, far off-centre
  EXPECT_EQ(with_k("\"cx\": 512", "\"cx\": 512, \"skew\": 1e300"),
            "p.json: at /projectors/0/intrinsics/skew: expected |skew| <= fx = 1000, found 1e+300");
  EXPECT_EQ(with_k("\"cx\": 512", "\"cx\": 512, \"distortion\": [0.1, 1e300, 0, 0]"),
            "p.json: at /projectors/0/intrinsics/distortion: expected coefficients k1, k2, p1, p2 within [-10, 10]");
  // An up vector at any scale (1e300 overflowed LookAt's check: an internal error).
  EXPECT_EQ(with_k("\"target\": [0, 0, 0]", "\"target\": [0, 0, 0], \"up\": [0, 0, 1e300]"), "no error");
  EXPECT_EQ(with_k("\"target\": [0, 0, 0]", "\"target\": [0, 0, 0], \"up\": [0, 1e300, 0]"),
            "p.json: at /projectors/0/look_at: expected distinct position and target, and an up not parallel to the view");
  // Spot lights: a position, an axis and cones 0 <= inner < outer <= 90 degrees.
  const auto with_light = [](const std::string& light) {
    return R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "appearance": {"lights": [)" + light + "]}}";
  };
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1]})")), "no error");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "direction": [0, 0, -1]})")),
            "p.json: at /appearance/lights/0/position: missing required key");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, 0]})")),
            "p.json: at /appearance/lights/0/direction: expected a nonzero direction");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "outer_cone_deg": 95})")),
            "p.json: at /appearance/lights/0/outer_cone_deg: expected degrees in (0, 90], found 95");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "outer_cone_deg": 0})")),
            "p.json: at /appearance/lights/0/outer_cone_deg: expected degrees in (0, 90], found 0");
  EXPECT_EQ(ErrorFor(with_light(
                R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "inner_cone_deg": 30, "outer_cone_deg": 30})")),
            "p.json: at /appearance/lights/0/inner_cone_deg: expected degrees in [0, outer_cone_deg = 30), found 30");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -1], "inner_cone_deg": -1})")),
            "p.json: at /appearance/lights/0/inner_cone_deg: expected degrees in [0, outer_cone_deg = 45), found -1");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "point", "position": [0, 0, 1], "outer_cone_deg": 30})")),
            "p.json: at /appearance/lights/0/outer_cone_deg: unknown key (expected one of: intensity, position, shadows, "
            "type)");
  // As many lights as the renderer draws, and no more (5 was an internal error in render).
  const std::string point = R"({"type": "point", "position": [0, 0, 1]})";
  EXPECT_EQ(ErrorFor(with_light(point + "," + point + "," + point + "," + point)), "no error");
  EXPECT_EQ(ErrorFor(with_light(point + "," + point + "," + point + "," + point + "," + point)),
            "p.json: at /appearance/lights: expected at most 4 lights (as many as the renderer draws), found 5");
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "lamp"})")),
            "p.json: at /appearance/lights/0/type: expected \"point\", \"directional\" or \"spot\", found \"lamp\"");
  const Project spot = ProjectFromJson(nlohmann::json::parse(with_light(
      R"({"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -2], "inner_cone_deg": 10, "outer_cone_deg": 25})")),
      "p.json", "/tmp");
  const VirtualLight& light = spot.appearance.lights.at(0);
  EXPECT_EQ(light.type, VirtualLight::Type::kSpot);
  EXPECT_TRUE(light.IsPositional());
  EXPECT_EQ(light.position, Vec3d(0, 0, 1));
  EXPECT_EQ(light.direction, -Vec3d::UnitZ());  // made unit
  const Project huge = ProjectFromJson(
      nlohmann::json::parse(with_light(R"({"type": "directional", "direction": [0, 1e300, -1e300]})")), "p.json", "/tmp");
  EXPECT_LT((huge.appearance.lights.at(0).direction - Vec3d(0, 1, -1).normalized()).norm(), 1e-15);  // made unit too
  EXPECT_EQ(ErrorFor(with_light(R"({"type": "directional", "direction": [1e-320, 0, 0]})")), "no error");
  EXPECT_EQ(light.inner_cone_deg, 10);
  EXPECT_EQ(light.outer_cone_deg, 25);
  const Project again = ProjectFromJson(ProjectToJson(spot), "p.json", "/tmp");
  EXPECT_TRUE(NearlyEqual(ProjectToJson(again), ProjectToJson(spot)));
  EXPECT_EQ(again.appearance.lights.at(0).type, VirtualLight::Type::kSpot);
  EXPECT_EQ(again.appearance.lights.at(0).outer_cone_deg, 25);
  // One material per group: a second would leave which one shades the group to the order.
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "appearance": {"materials": [
                         {"group": "glaze"}, {"group": "rim"}, {"group": "glaze", "shininess": 8}]}})"),
            "p.json: at /appearance/materials/2/group: material group 'glaze' has a material already, at "
            "/appearance/materials/0");
  std::string p = kProjector;
  const std::string with_response = std::string(p).replace(p.rfind('}'), 1, R"(, "response": {"gamma": 22}})");
  EXPECT_EQ(ErrorFor(WithProjector(with_response)), "p.json: at /projectors/0/response/gamma: expected a gamma in (0, 10], found 22");
  const std::string named = std::string(p).replace(p.rfind('}'), 1, R"(, "name": "a"})");
  EXPECT_EQ(ErrorFor(R"({"schema_version": 1, "objects": [{"builtin": "vase"}], "projectors": [)" + named +
                     R"(], "reality": {"projectors": [{"name": "a", "gamma": -2}]}})"),
            "p.json: at /reality/projectors/0/gamma: expected a gamma in (0, 10], found -2");
  EXPECT_EQ(ErrorFor(WithProjector(std::string(p).replace(p.find("\"fx\": 1000"), 10, "\"fx\": 0"))),
            "p.json: at /projectors/0/intrinsics/fx: expected a number > 0, found 0");
  EXPECT_EQ(ErrorFor(WithProjector(std::string(p).replace(p.find("[1024, 768]"), 11, "[0, 768]"))),
            "p.json: at /projectors/0/resolution: expected a resolution of 1..16384 pixels per "
            "side, found 0x768");
  EXPECT_EQ(ErrorFor(WithProjector(std::string(p).replace(p.find("\"cx\": 512"), 9, "\"cx\": \"a\""))),
            "p.json: at /projectors/0/intrinsics/cx: expected a number, found a string");
  EXPECT_EQ(ErrorFor(WithProjector(R"({"resolution": [1024, 768]})")),
            "p.json: at /projectors/0: expected \"intrinsics\" with a pose (\"proj_from_world\" or "
            "\"look_at\"), or a \"fiducials\" file to calibrate from");
}

// Scales beyond what the shaders' floats hold are errors naming the path (a max_intensity of
// 1e40 gave black frames with exit code 0); kMaxScale and its inverse themselves are accepted.
TEST(ProjectFromJson, ScalesBeyondWhatFloatsHoldNameThePath) {
  const std::string vase = R"({"schema_version": 1, "objects": [{"builtin": "vase")";
  const auto with_appearance = [&](const std::string& appearance) {
    return vase + R"(}], "appearance": )" + appearance + "}";
  };
  std::string p = kProjector;
  const auto with_response = [&](const std::string& response) {
    return WithProjector(std::string(p).replace(p.rfind('}'), 1, R"(, "response": )" + response + "}"));
  };
  const std::string named = std::string(p).replace(p.rfind('}'), 1, R"(, "name": "a"})");
  const auto with_true = [&](const std::string& settings) {
    return vase + R"(}], "projectors": [)" + named + R"(], "reality": {"projectors": [{"name": "a", )" + settings + "}]}}";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with_response(R"({"max_intensity": 1e40})"),
       "p.json: at /projectors/0/response/max_intensity: expected a number in [1e-06, 1e+06], found 1e+40"},
      {with_response(R"({"max_intensity": 1e-40})"),
       "p.json: at /projectors/0/response/max_intensity: expected a number in [1e-06, 1e+06], found 1e-40"},
      {with_response(R"({"gain": [1, 1, 1e-9]})"), "p.json: at /projectors/0/response/gain: expected gains in [1e-06, 1e+06]"},
      {with_response(R"({"gain": [1, 0, 1]})"), "p.json: at /projectors/0/response/gain: expected gains > 0"},
      {with_true(R"("max_intensity": 2e6)"),
       "p.json: at /reality/projectors/0/max_intensity: expected a number in [1e-06, 1e+06], found 2e+06"},
      {with_true(R"("gain": [1e7, 1, 1])"), "p.json: at /reality/projectors/0/gain: expected gains in [1e-06, 1e+06]"},
      {WithProjector(std::string(p).replace(p.find("\"fx\": 1000"), 10, "\"fx\": 1e7")),
       "p.json: at /projectors/0/intrinsics/fx: expected a focal length of at most 1e+06 px, found 1e+07"},
      {with_appearance(R"({"lights": [{"type": "point", "position": [0, 0, 1], "intensity": [1e39, 1, 1]}]})"),
       "p.json: at /appearance/lights/0/intensity: expected values of at most 1e+06"},
      {with_appearance(R"({"ambient": [0, 2e6, 0]})"), "p.json: at /appearance/ambient: expected values of at most 1e+06"},
      {with_appearance(R"({"materials": [{"group": "glaze", "shininess": 1e39}]})"),
       "p.json: at /appearance/materials/0/shininess: expected a number in [1e-06, 1e+06], found 1e+39"},
      {with_appearance(R"({"materials": [{"group": "glaze", "color": [1e7, 0, 0]}]})"),
       "p.json: at /appearance/materials/0/color: expected values of at most 1e+06"},
      {vase + R"(, "unit_scale": 1e-9}]})", "p.json: at /objects/0/unit_scale: expected a number in [1e-06, 1e+06], found 1e-09"},
      {vase + R"(}], "reality": {"exposure": 1e9}})", "p.json: at /reality/exposure: expected a number in [1e-06, 1e+06], found 1e+09"},
      {vase + R"(}], "blend": {"discontinuity_ratio": 1e-7}})",
       "p.json: at /blend/discontinuity_ratio: expected a number in [1e-06, 1e+06], found 1e-07"},
      // At the limits.
      {with_response(R"({"max_intensity": 1e6, "gain": [1e-6, 1, 1e6]})"), "no error"},
      {with_response(R"({"max_intensity": 1e-6})"), "no error"},
      {with_appearance(R"({"lights": [{"type": "point", "position": [0, 0, 1], "intensity": [1e6, 0, 1e-30]}], "ambient": [1e6, 0, 0]})"),
       "no error"},
  };
  for (const auto& [json, expected] : cases) EXPECT_EQ(ErrorFor(json), expected) << json;
}

// Projector, viewer and project names become parts of file names (frame_<projector>.png,
// perceived_<viewer>.png, the evaluation's <project>/ folder): one that would leave the output
// folder or that no file name can hold is an error naming it, and so is a second projector,
// viewer or true projector of the same name, whose files would overwrite the first's.
TEST(ProjectFromJson, NamesThatFileNamesCannotHoldOrThatRepeatNameThePath) {
  std::string p = kProjector;
  const auto named = [&](const std::string& name) {
    return std::string(p).replace(p.rfind('}'), 1, R"(, "name": )" + name + "}");
  };
  const std::string vase = R"({"schema_version": 1, "objects": [{"builtin": "vase"}])";
  const std::string viewer = R"({"position": [0, -2, 1], "target": [0, 0, 0])";
  const auto viewer_named = [&](const std::string& name) { return viewer + R"(, "name": )" + name + "}"; };
  const std::string expected_name =
      "expected a name that can be part of a file name (not empty, \".\" or \"..\"; no / \\ : * ? \" < > | or control "
      "characters), found ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {WithProjector(named(R"("../../etc/left")")), "p.json: at /projectors/0/name: " + expected_name + R"("../../etc/left")"},
      {WithProjector(named(R"("a\\b")")), "p.json: at /projectors/0/name: " + expected_name + R"("a\\b")"},
      {WithProjector(named(R"("..")")), "p.json: at /projectors/0/name: " + expected_name + R"("..")"},
      {WithProjector(named(R"("")")), "p.json: at /projectors/0/name: " + expected_name + R"("")"},
      {WithProjector(named(R"("tab\there")")), "p.json: at /projectors/0/name: " + expected_name + R"("tab\there")"},
      {vase + R"(, "viewers": [)" + viewer_named(R"("a:b")") + "]}", "p.json: at /viewers/0/name: " + expected_name + R"("a:b")"},
      {R"({"schema_version": 1, "name": "x/y", "objects": [{"builtin": "vase"}]})",
       "p.json: at /name: " + expected_name + R"("x/y")"},
      {WithProjector(named(R"("left")") + ", " + named(R"("left")")), "p.json: at /projectors/1/name: 'left' is named already at /projectors/0"},
      {WithProjector(kProjector + std::string(", ") + named(R"("projector0")")),
       "p.json: at /projectors/1/name: 'projector0' is named already at /projectors/0"},
      {vase + R"(, "viewers": [)" + viewer + "}, " + viewer_named(R"("viewer0")") + "]}",
       "p.json: at /viewers/1/name: 'viewer0' is named already at /viewers/0"},
      {vase + R"(, "projectors": [)" + named(R"("a")") + R"(], "reality": {"projectors": [{"name": "a"}, {"name": "a", "gamma": 2}]}})",
       "p.json: at /reality/projectors/1/name: 'a' is named already at /reality/projectors/0"},
      // Names beyond ASCII, spaces and dots inside are file names.
      {WithProjector(named(R"("Projektor Süd.1")")), "no error"},
      {vase + R"(, "viewers": [)" + viewer_named(R"x("Besucher (links)")x") + "]}", "no error"},
  };
  for (const auto& [json, expected] : cases) EXPECT_EQ(ErrorFor(json), expected) << json;
}

TEST(ReadProject, BrokenFilesGiveOneClearLine) {
  const std::string dir = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";
  for (const char* name : {"empty.json", "truncated.json", "nan.json", "wrong_type.json", "number_overflow.json"}) {
    try {
      ReadProject(dir + name);
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(dir + name, 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace shaderlamps
