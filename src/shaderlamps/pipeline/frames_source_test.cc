#include "shaderlamps/pipeline/frames_source.h"

#include <functional>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/example_projects_for_tests.h"
#include "shaderlamps/pipeline/physical_scene.h"

namespace shaderlamps {
namespace {

nlohmann::json SourceOf(const Project& project) {
  const PhysicalScene scene = BuildPhysicalScene(project);
  return FramesSource(project, scene, ResolveSceneAppearance(project, scene));
}

// The record as simulate reads it: through render.json's text.
nlohmann::json AsRead(const nlohmann::json& source) { return ParseJson(source.dump(2), "render.json"); }

// CheckFramesSource's message for frames of `rendered` given to `now`; empty when it passes.
std::string CheckMessage(const Project& rendered, const Project& now) {
  const nlohmann::json recorded = AsRead(SourceOf(rendered));
  try {
    CheckFramesSource(JsonReader(recorded, "render.json", "/source"), SourceOf(now), now);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The record of a project read back from its text passes against the same project; it names
// each projector's calibration as rendered, holds two 16-digit digests and the settings.
TEST(FramesSource, TheSameProjectPasses) {
  const Project project = SmallExample("vase_2proj.json", 64);
  const nlohmann::json source = SourceOf(project);
  EXPECT_EQ(source, SourceOf(project));
  EXPECT_EQ(CheckMessage(project, project), "");
  ASSERT_EQ(source.at("projectors").size(), project.projectors.size());
  for (const Projector& projector : project.projectors) {
    const nlohmann::json& recorded = source.at("projectors").at(projector.name);
    EXPECT_EQ(recorded.at("resolution"), nlohmann::json({projector.width, projector.height}));
    EXPECT_EQ(recorded.at("intrinsics").at("fx").get<double>(), projector.intrinsics->fx);
  }
  for (const char* key : {"scene", "appearance"}) EXPECT_EQ(source.at(key).get<std::string>().size(), 16u) << key;
  EXPECT_EQ(source.at("settings").at("blend").at("method"), "paper");
  EXPECT_EQ(source.at("settings").at("render").at("frame_bits"), project.render.frame_bits);
}

// What the frames do not depend on may change: the viewers, the twin's reality, the name; and
// so may the settings they were made with.
TEST(FramesSource, ViewersRealityAndNameMayChange) {
  const Project rendered = SmallExample("vase_2proj.json", 64);
  Project now = rendered;
  now.name = "renamed";
  now.viewers.at(0).position.x() += 0.5;
  now.reality.bounces = 2;
  TrueProjectorSettings moved;
  moved.name = now.projectors.at(0).name;
  moved.position_offset = Vec3d(0.01, 0, 0);
  now.reality.projectors.push_back(moved);
  // How the frames were made (recorded under "settings", not checked): `render --frame-bits 8`
  // renders this project's frames at 8 bits.
  now.render.frame_bits = 8;
  now.render.theta_max_deg = 50;
  now.blend.method = "edge";
  EXPECT_EQ(CheckMessage(rendered, now), "");
}

// Every edit that changes the frames is named by its JSON path, with what to do.
TEST(FramesSource, EditsThatChangeTheFramesAreNamed) {
  const Project rendered = SmallExample("vase_2proj.json", 64);
  const std::string again = "; render the frames again from " + rendered.file;
  const std::string first = rendered.projectors.at(0).name;
  struct Case {
    const char* what;
    std::function<void(Project&)> edit;
    std::string expected_prefix;
  };
  const std::vector<Case> cases = {
      {"focal length", [](Project& p) { p.projectors.at(0).intrinsics->fx *= 1.001; },
       "render.json: at /source/projectors/" + first + "/intrinsics: the frames were rendered with other intrinsics than "
       "projector '" + first + "' has now (expected {\"cx\":"},
      {"pose", [](Project& p) { p.projectors.at(0).proj_from_world->translation.x() += 1e-6; },
       "render.json: at /source/projectors/" + first + "/proj_from_world: the frames were rendered from another "
       "pose"},
      {"gamma", [](Project& p) { p.projectors.at(0).response.gamma += 0.1; },
       "render.json: at /source/projectors/" + first + "/response: the frames were rendered for another response"},
      {"resolution", [](Project& p) { p.projectors.at(0).Resize(80); },
       "render.json: at /source/projectors/" + first + "/resolution: the frames were rendered at another resolution than "
       "projector '" + first + "' has now (expected [80,"},
      {"a projector renamed", [](Project& p) { p.projectors.at(0).name = "other"; },
       "render.json: at /source/projectors: has no projector 'other': the frames are of another project's projectors"},
      {"a projector left out", [](Project& p) { p.projectors.pop_back(); },
       "render.json: at /source/projectors/" + rendered.projectors.back().name + ": the project has no projector '" +
           rendered.projectors.back().name + "'"},
      {"an object moved", [](Project& p) { p.objects.at(0).world_from_object.translation.z() += 0.001; },
       "render.json: at /source/scene: the frames were rendered from other meshes or reflectance than the project has "
       "now (digest "},
      {"a reflectance", [](Project& p) { p.objects.at(0).reflectance *= 0.9; }, "render.json: at /source/scene:"},
      {"a colour", [](Project& p) { p.appearance.materials.at(0).color.x() += 0.01; },
       "render.json: at /source/appearance: the frames were rendered from other appearance (materials, textures, lights "
       "or ambient) than the project has now"},
      {"a light", [](Project& p) { p.appearance.lights.at(0).intensity *= 2; }, "render.json: at /source/appearance:"},
  };
  for (const Case& c : cases) {
    Project now = rendered;
    c.edit(now);
    const std::string message = CheckMessage(rendered, now);
    EXPECT_EQ(message.rfind(c.expected_prefix, 0), 0u) << c.what << ": " << message;
    EXPECT_TRUE(message.ends_with(again)) << c.what << ": " << message;
  }
}

// A record of the wrong shape (a render.json edited by hand) is one line naming the key.
TEST(FramesSource, ARecordOfTheWrongShapeNamesTheKey) {
  const Project project = SmallExample("vase_2proj.json", 64);
  const nlohmann::json expected = SourceOf(project);
  const auto message = [&](const nlohmann::json& recorded) -> std::string {
    try {
      CheckFramesSource(JsonReader(recorded, "render.json", "/source"), expected, project);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(nlohmann::json::array()), "render.json: at /source: expected an object, found an array");
  nlohmann::json broken = expected;
  broken["projectors"] = 3;
  EXPECT_EQ(message(broken), "render.json: at /source/projectors: expected an object, found a number");
  broken = expected;
  broken["scene"] = 7;
  EXPECT_EQ(message(broken), "render.json: at /source/scene: expected a string, found a number");
  broken = expected;
  broken.erase("appearance");
  EXPECT_EQ(message(broken), "render.json: at /source/appearance: missing required key");
}

// A texture's texels are part of the appearance: the same file name with one texel changed
// is another appearance.
TEST(FramesSource, ATexelOfATextureFileCounts) {
  Project rendered = SmallExample("vase_2proj.json", 64);
  const std::string texture = std::string(SL_TEST_OUTPUT_DIR) + "/frames_source_texture.png";
  Image8 texels(4, 4, 3, 100);
  WritePng(texture, texels);
  rendered.appearance.materials.at(0).texture = texture;
  const nlohmann::json before = AsRead(SourceOf(rendered));
  texels.at(1, 2, 0) = 101;
  WritePng(texture, texels);
  try {
    CheckFramesSource(JsonReader(before, "render.json", "/source"), SourceOf(rendered), rendered);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("render.json: at /source/appearance:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace shaderlamps
