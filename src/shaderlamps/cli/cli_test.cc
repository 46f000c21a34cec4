// End-to-end tests of the `shaderlamps` binary: exit codes, messages and files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/calibration/synthetic.h"
#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/scene/project.h"

namespace {

struct Result {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

Result RunBinary(const std::string& args) {
  const std::string dir = std::string(SL_TEST_OUTPUT_DIR) + "/cli";
  std::filesystem::create_directories(dir);
  // ctest runs tests in parallel processes: each run gets its own stderr file.
  static int counter = 0;
  const std::string err_path = dir + "/stderr_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".txt";
  const std::string command = std::string(SL_BINARY) + " " + args + " 2>" + err_path;
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = shaderlamps::ReadFileToString(err_path);
  std::filesystem::remove(err_path);
  return result;
}

const std::string kTaj = std::string(SL_SHARED_DATA_DIR) + "/taj/tajmahal.stl";
const std::string kBroken = std::string(SL_SOURCE_DIR) + "/tests/data/broken/";

TEST(Inspect, TajMahalReportsItsRealDefects) {
  const Result r = RunBinary("inspect " + kTaj);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("triangles             5330"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boundary edges        292"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("non-manifold edges    322"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("inconsistent edges    472"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 non-finite"), std::string::npos) << r.out;
}

TEST(Inspect, JsonOutputParses) {
  const Result r = RunBinary("inspect --json " + kTaj);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["before_repair"]["boundary_edges"], 292);
  EXPECT_EQ(j["before_repair"]["nonmanifold_edges"], 322);
  EXPECT_EQ(j["before_repair"]["inconsistent_edges"], 472);
  EXPECT_GT(j["repair"]["reoriented_edges"].get<int>(), 0);
  EXPECT_EQ(j["repair"]["non_finite_normals"], 0);
  EXPECT_NEAR(j["bounds"]["size"][0].get<double>(), 141, 2);
}

// --closed-pieces inward repairs a mesh as a project object's "closed_pieces": "inward" does:
// the tetrahedron (closed, outward) turned inward; outward (the default) leaves it.
TEST(Inspect, ClosedPiecesInwardTurnsAClosedMeshInward) {
  const std::string tetrahedron = std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron.obj";
  const Result inward = RunBinary("inspect --json --closed-pieces inward " + tetrahedron);
  ASSERT_EQ(inward.exit_code, 0) << inward.err;
  const nlohmann::json j = nlohmann::json::parse(inward.out);
  EXPECT_EQ(j["repair"]["closed_components_turned_inward"], 1);
  EXPECT_EQ(j["repair"]["flipped_triangles"], 4);
  const Result outward = RunBinary("inspect --json " + tetrahedron);
  ASSERT_EQ(outward.exit_code, 0) << outward.err;
  EXPECT_EQ(nlohmann::json::parse(outward.out)["repair"]["closed_components_turned_inward"], 0);
  EXPECT_EQ(nlohmann::json::parse(outward.out)["repair"]["flipped_triangles"], 0);
  const Result text = RunBinary("inspect --closed-pieces inward " + tetrahedron);
  EXPECT_NE(text.out.find("closed pieces turned inward 1"), std::string::npos) << text.out;
  const Result project = RunBinary(std::string("inspect --closed-pieces inward ") + SL_SOURCE_DIR + "/examples/vase_2proj.json");
  EXPECT_EQ(project.exit_code, 1);
  EXPECT_EQ(project.err, "error: --closed-pieces: applies to a mesh file; a project's objects say it as \"closed_pieces\"\n");
  const Result unknown = RunBinary("inspect --closed-pieces sideways " + tetrahedron);
  EXPECT_NE(unknown.exit_code, 0);
}

TEST(Inspect, ExampleProjectsAreValid) {
  for (const char* name : {"vase_2proj.json", "palace_3proj.json", "wall_occluder_2proj.json"}) {
    const Result r = RunBinary(std::string("inspect ") + SL_SOURCE_DIR + "/examples/" + name);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("valid"), std::string::npos);
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  }
}

// A textured material and a reflectance texture on an object whose mesh has no texture
// coordinates (an STL file) are warned about: the jobs will ignore them.
TEST(Inspect, WarnsOfTexturesOnAMeshWithoutTextureCoordinates) {
  nlohmann::json project = nlohmann::json::parse(
      shaderlamps::ReadFileToString(std::string(SL_SOURCE_DIR) + "/examples/vase_2proj.json"));
  project["objects"] = {{{"name", "tetrahedron"},
                         {"mesh", std::string(SL_SOURCE_DIR) + "/tests/data/valid/tetrahedron_binary.stl"},
                         {"reflectance_texture", "builtin:plaster"}}};
  project["appearance"]["materials"] = {{{"group", "DefaultMaterial"}, {"texture", "builtin:checker"}}};
  const std::string path = std::string(SL_TEST_OUTPUT_DIR) + "/cli/stl_textured.json";
  shaderlamps::WriteFileAtomically(path, project.dump(2));
  const Result r = RunBinary("inspect " + path);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("warning: object 'tetrahedron' has no texture coordinates: the texture of its material "
                       "'DefaultMaterial' is ignored"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("warning: object 'tetrahedron' has no texture coordinates: its reflectance_texture "
                       "'builtin:plaster' is ignored"),
            std::string::npos)
      << r.out;
}

TEST(Inspect, EveryBrokenFileGivesOneLineAndExitOne) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBroken)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".png" || ext == ".exr" || ext == ".csv") continue;  // not inspectable
    const std::string path = entry.path().string();
    const Result r = RunBinary("inspect " + path);
    EXPECT_EQ(r.exit_code, 1) << path << ": " << r.out << r.err;
    EXPECT_EQ(r.err.rfind("error: " + path, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  const Result missing = RunBinary("inspect /nonexistent/mesh.stl");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err, "error: /nonexistent/mesh.stl: cannot open: no such file\n");
}

// Every src="..." in an HTML page.
std::vector<std::string> ImageSources(const std::string& html) {
  std::vector<std::string> sources;
  for (size_t pos = html.find("<img src=\""); pos != std::string::npos; pos = html.find("<img src=\"", pos + 1)) {
    const size_t start = pos + 10, end = html.find('"', start);
    sources.push_back(html.substr(start, end - start));
  }
  return sources;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(Demo, QuickWritesObjectsAndAReportWhoseImagesAllLoad) {
  const std::string out = std::string(SL_TEST_OUTPUT_DIR) + "/cli/demo";
  std::filesystem::remove_all(out);
  const Result r = RunBinary("demo --quick --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Issue 2: the built-in objects, their files and statistics.
  for (const char* name : {"vase", "palace", "wall_occluder"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << r.out;
    for (const char* suffix : {".ply", ".obj", "_preview.png"}) {
      EXPECT_TRUE(std::filesystem::exists(out + "/objects/" + name + suffix)) << name << suffix;
    }
  }
  // The report: every image it shows exists and decodes.
  const std::string html = shaderlamps::ReadFileToString(out + "/index.html");
  const std::vector<std::string> sources = ImageSources(html);
  EXPECT_GT(sources.size(), 30u);
  for (const std::string& src : sources) {
    const std::string path = out + "/" + src;
    ASSERT_TRUE(std::filesystem::exists(path)) << src;
    if (src.ends_with(".png")) {
      EXPECT_NO_THROW(shaderlamps::ReadPng8(path)) << src;
    } else {
      EXPECT_EQ(shaderlamps::ReadFileToString(path).rfind("<svg", 0), 0u) << src;
    }
  }
  // Every metric is finite; the paper's blending has a lower seam score than hard on every
  // scene, than edge on the wall, and is within 10 % of the best elsewhere; perceived
  // matches target above a PSNR floor.
  const nlohmann::json metrics = shaderlamps::ReadJsonFile(out + "/metrics.json");
  ASSERT_EQ(metrics["scenes"].size(), 3u);
  for (const auto& [scene, data] : metrics["scenes"].items()) {
    std::map<std::string, double> seam;
    for (const auto& [method, m] : data["methods"].items()) {
      double sum = 0;
      for (const auto& [viewer, v] : m["viewers"].items()) {
        for (const auto& [key, value] : v.items()) {
          EXPECT_TRUE(std::isfinite(value.get<double>())) << scene << " " << method << " " << viewer << " " << key;
        }
        sum += v["seam_score"].get<double>();
      }
      seam[method] = sum / m["viewers"].size();
    }
    double best = 1e300;
    for (const auto& [method, value] : seam) best = std::min(best, value);
    std::printf("%s: mean seam score paper %.4f hard %.4f edge %.4f angle %.4f\n", scene.c_str(), seam["paper"],
                seam["hard"], seam["edge"], seam["angle"]);
    EXPECT_LT(seam["paper"], seam["hard"]) << scene;
    if (scene.rfind("wall_occluder", 0) == 0) {
      EXPECT_LT(seam["paper"], seam["edge"]) << scene;
    } else {
      EXPECT_LE(seam["paper"], 1.1 * best) << scene;
    }
    const std::string first_viewer = data["methods"]["paper"]["viewers"].begin().key();
    EXPECT_GT(data["methods"]["paper"]["viewers"][first_viewer]["psnr_db"].get<double>(), 12.0) << scene;
  }
  // Opened in headless Chromium, every image loads (each <img> marks itself in the DOM).
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/chromium")) << "scripts/install-deps installs chromium";
  const std::string dom_path = out + "/dom.html";
  const std::string command = "chromium --headless --no-sandbox --disable-gpu --allow-file-access-from-files "
                              "--virtual-time-budget=10000 --dump-dom file://" + out + "/index.html > " + dom_path + " 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string dom = shaderlamps::ReadFileToString(dom_path);
  EXPECT_EQ(Count(dom, "data-loaded=\"1\""), sources.size()) << dom.substr(0, 2000);
  EXPECT_EQ(Count(dom, "data-failed"), 0u);
}

std::string CliDir() { return std::string(SL_TEST_OUTPUT_DIR) + "/cli"; }

TEST(Calibrate, WritesAProjectorThatTheProjectFileAccepts) {
  shaderlamps::SyntheticRigOptions options;
  options.pixel_noise_px = 0.5;
  options.outlier_fraction = 0.05;  // one mis-click in 20
  const shaderlamps::SyntheticRig rig = shaderlamps::MakeSyntheticRig(options);
  const std::string points = CliDir() + "/clicks.csv";
  shaderlamps::WriteFiducialsCsv(points, rig.fiducials);
  const std::string out = CliDir() + "/left.json";
  const Result r = RunBinary("calibrate --points " + points + " --resolution 1024x768 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 fiducial(s) rejected as mis-clicks: f01"), std::string::npos) << r.out;
  const nlohmann::json j = shaderlamps::ReadJsonFile(out);
  EXPECT_EQ(j["resolution"], nlohmann::json({1024, 768}));
  EXPECT_EQ(j["proj_from_world"].size(), 16u);
  EXPECT_LT(j["report"]["rms_px"].get<double>(), 0.8);
  EXPECT_EQ(j["report"]["num_inliers"], 19);
  // Lens shift is recovered within the uncertainty the report states.
  EXPECT_NEAR(j["intrinsics"]["cy"].get<double>(), 700, 4 * j["report"]["stddev"]["cy"].get<double>());
  // The project file takes the same object.
  const nlohmann::json project = {{"schema_version", 1}, {"objects", {{{"builtin", "vase"}}}}, {"projectors", {j}}};
  const shaderlamps::Project parsed = shaderlamps::ProjectFromJson(project, "p.json", CliDir());
  ASSERT_TRUE(parsed.projectors[0].IsCalibrated());
  EXPECT_LT((parsed.projectors[0].CentreInWorld() - rig.proj_from_world.InverseOrigin()).norm(), 0.15);
}

// A calibration whose solution a project file would refuse is a failure, and nothing is
// written: exact clicks of a lens wider than 170 degrees (fx = 40 px across 1000 px; points up
// to 80 degrees off its axis, at 1-2 m), whose focal length the project's intrinsics refuse.
// Clicks from another resolution fail before any solve.
TEST(Calibrate, ASolutionNoProjectCanHoldIsAFailure) {
  shaderlamps::PinholeCamera wide;
  wide.width = 1000;
  wide.height = 800;
  wide.fx = wide.fy = 40;
  wide.cx = 500;
  wide.cy = 400;
  std::vector<shaderlamps::Correspondence> clicks;
  for (int i = 0; i < 24; ++i) {
    const double azimuth = 2 * M_PI * i / 24.0, off_axis = (20 + 60 * ((i * 7) % 24) / 23.0) * M_PI / 180.0;
    const shaderlamps::Vec3d direction(std::sin(off_axis) * std::cos(azimuth), std::sin(off_axis) * std::sin(azimuth),
                                       std::cos(off_axis));
    shaderlamps::Correspondence c;
    c.id = fmt::format("w{:02d}", i);
    c.point_in_world = (1.0 + (i % 5) / 4.0) * direction;  // the projector at the origin looking along +z
    c.pixel = *wide.Project(c.point_in_world);
    clicks.push_back(c);
  }
  const std::string points = CliDir() + "/wide_clicks.csv", out = CliDir() + "/wide.json";
  shaderlamps::WriteFiducialsCsv(points, clicks);
  std::filesystem::remove(out);
  const Result r = RunBinary("calibrate --points " + points + " --resolution 1000x800 -o " + out);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(r.err.rfind("error: " + points + ": calibration failed: the solution is not a projector a project can hold: " + out +
                            ": at /intrinsics/fx: expected a focal length of at least 43.74 px",
                        0),
            0u)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const Result small = RunBinary("calibrate --points " + points + " --resolution 320x240 -o " + out);
  EXPECT_EQ(small.exit_code, 1);
  EXPECT_NE(small.err.find("fiducials lie outside the 320x240 frame, the first"), std::string::npos) << small.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // evaluate calibrates a project's projectors from their clicks the same way.
  const nlohmann::json project = {
      {"schema_version", 1},
      {"objects", {{{"builtin", "vase"}}}},
      {"projectors", {{{"name", "wide"}, {"resolution", {1000, 800}}, {"fiducials", points}}}},
      {"viewers", {{{"name", "front"}, {"position", {0.1, -1.2, 0.4}}, {"target", {0, 0, 0.17}}}}}};
  const std::string project_file = CliDir() + "/wide_project.json";
  shaderlamps::WriteJsonFile(project_file, project);
  const Result evaluated = RunBinary("evaluate " + project_file + " --quick --out " + CliDir() + "/wide_evaluate");
  EXPECT_EQ(evaluated.exit_code, 1) << evaluated.out;
  EXPECT_EQ(evaluated.err.rfind("error: " + points + ": calibration failed: the solution is not a projector a project can hold: ", 0),
            0u)
      << evaluated.err;
  EXPECT_FALSE(std::filesystem::exists(CliDir() + "/wide_evaluate/wide_project/projector_wide.json"));
}

TEST(Calibrate, CoplanarClicksFailWithTheReasonThenWorkWithKnownIntrinsics) {
  shaderlamps::SyntheticRigOptions options;
  options.object = "wall_occluder";
  options.coplanar = true;
  options.offset = shaderlamps::Vec3d(0.3, -1.5, 0.3);
  options.pixel_noise_px = 0.3;
  const shaderlamps::SyntheticRig rig = shaderlamps::MakeSyntheticRig(options);
  const std::string points = CliDir() + "/wall_clicks.csv";
  shaderlamps::WriteFiducialsCsv(points, rig.fiducials);
  const Result refused = RunBinary("calibrate --points " + points + " -o " + CliDir() + "/wall.json");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_EQ(refused.err.rfind("error: " + points + ": calibration failed: no solution, because the 3D points lie (nearly) on a plane", 0), 0u) << refused.err;
  EXPECT_EQ(refused.out.find("calibration failed"), std::string::npos) << "said once, on stderr: " << refused.out;
  const std::string k = CliDir() + "/k.json";
  shaderlamps::WriteJsonFile(k, {{"fx", 1800}, {"fy", 1800}, {"cx", 512}, {"cy", 700}});
  const Result solved = RunBinary("calibrate --points " + points + " --intrinsics " + k + " -o " + CliDir() + "/wall.json");
  EXPECT_EQ(solved.exit_code, 0) << solved.out << solved.err;
  EXPECT_NE(solved.out.find("pose only"), std::string::npos);
}

TEST(Calibrate, BadInputIsOneLine) {
  const Result resolution = RunBinary("calibrate --points x.csv --resolution 1024by768 -o y.json");
  EXPECT_EQ(resolution.exit_code, 1);
  EXPECT_EQ(resolution.err, "error: --resolution: '1024by768' is not WIDTHxHEIGHT (e.g. 1024x768)\n");
  const Result nan = RunBinary("calibrate --points " + kBroken + "nan.csv -o y.json");
  EXPECT_EQ(nan.exit_code, 1);
  EXPECT_EQ(nan.err, "error: " + kBroken + "nan.csv:2: column 'z' is 'nan', expected a finite number\n");
  // A projector name no file name can hold, given or taken from the output file's stem: said
  // before the calibration, not as its failure.
  const std::string rule = "(not empty, \".\" or \"..\"; no / \\ : * ? \" < > | or control characters)";
  const Result name = RunBinary("calibrate --points x.csv --name 'a/b' -o y.json");
  EXPECT_EQ(name.exit_code, 1);
  EXPECT_EQ(name.err, "error: --name: the projector's name \"a/b\" cannot be part of a file name " + rule + "\n");
  const Result stem = RunBinary("calibrate --points x.csv -o 'left:1.json'");
  EXPECT_EQ(stem.exit_code, 1);
  EXPECT_EQ(stem.err, "error: --output: the projector's name \"left:1\" cannot be part of a file name " + rule +
                          ": pass --name\n");
}

TEST(Render, WritesFramesAndReportsBrightness) {
  const std::string out = CliDir() + "/frames";
  const Result r = RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("global brightness s = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(automatic, edges one pixel of the finest projector)"), std::string::npos) << r.out;
  for (const char* name : {"left", "right"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/frame_" + name + ".png"));
    EXPECT_TRUE(std::filesystem::exists(out + "/linear_" + name + ".exr"));
  }
  const Result bad = RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --viewer 1,2 --out " + out);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err, "error: --viewer: '1,2' is not x,y,z (metres)\n");
  const Result eight = RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --frame-bits 8 --out " + out + "8");
  ASSERT_EQ(eight.exit_code, 0) << eight.err;
  EXPECT_EQ(shaderlamps::ReadPngHeader(out + "8/frame_left.png").bit_depth, 8);
  const Result twelve = RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --frame-bits 12 --out " + out);
  EXPECT_EQ(twelve.exit_code, 1);
  EXPECT_EQ(twelve.err, "error: --frame-bits: expected 8 or 16, found 12\n");
  const Result bilinear =
      RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --shadow-filter bilinear --out " + out + "b");
  ASSERT_EQ(bilinear.exit_code, 0) << bilinear.err;
  EXPECT_NE(bilinear.out.find(", bilinear filter\n"), std::string::npos) << bilinear.out;
  EXPECT_EQ(shaderlamps::ReadJsonFile(out + "b/render.json").at("shadow_filter"), "bilinear");
  const Result box = RunBinary("render " + std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json --shadow-filter box --out " + out);
  EXPECT_EQ(box.exit_code, 1);
  EXPECT_EQ(box.err, "error: --shadow-filter: expected one of: tent, bilinear, found 'box'\n");
  // The light moved among the objects (low in front of the box): its shadows from a cube map.
  nlohmann::json among = shaderlamps::ReadJsonFile(std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json");
  among["appearance"]["lights"][0]["position"] = {0.25, -0.6, 0.15};
  const std::string among_file = CliDir() + "/wall_light_among.json";
  shaderlamps::WriteJsonFile(among_file, among);
  const Result cube = RunBinary("render " + among_file + " --out " + out + "_among");
  ASSERT_EQ(cube.exit_code, 0) << cube.err;
  EXPECT_NE(cube.out.find("light 0 is among the objects: a cube map, 6 faces of "), std::string::npos) << cube.out;
  EXPECT_EQ(r.out.find("among the objects"), std::string::npos) << r.out;
  EXPECT_EQ(shaderlamps::ReadJsonFile(out + "_among/render.json")["cube_shadow_lights"], nlohmann::json::array({0}));
}

TEST(Simulate, ReadsTheRenderedFramesAndWritesMetrics) {
  const std::string frames = CliDir() + "/sim_frames", out = CliDir() + "/sim";
  const std::string project = std::string(SL_SOURCE_DIR) + "/examples/vase_2proj.json";
  ASSERT_EQ(RunBinary("render " + project + " --out " + frames).exit_code, 0);
  const Result r = RunBinary("simulate " + project + " --frames " + frames + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("front"), std::string::npos) << r.out;
  const nlohmann::json metrics = shaderlamps::ReadJsonFile(out + "/metrics.json");
  EXPECT_GT(metrics["psnr_db"].get<double>(), 25.0);
  const Result missing = RunBinary("simulate " + project + " --frames /nonexistent --out " + out);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err.rfind("error: /nonexistent/render.json: cannot open", 0), 0u) << missing.err;
  // The same frames for the project with its light twice as bright: one line naming what
  // differs, unless --any-frames asks for them to be measured anyway.
  nlohmann::json brighter = shaderlamps::ReadJsonFile(project);
  for (nlohmann::json& v : brighter["appearance"]["lights"][0]["intensity"]) v = 2 * v.get<double>();
  const std::string edited = CliDir() + "/vase_brighter.json";
  shaderlamps::WriteJsonFile(edited, brighter);
  const Result other = RunBinary("simulate " + edited + " --frames " + frames + " --out " + out + "_other");
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_EQ(other.err.rfind("error: " + frames + "/render.json: at /source/appearance: the frames were rendered from other "
                            "appearance (materials, textures, lights or ambient) than the project has now",
                            0),
            0u)
      << other.err;
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1) << other.err;
  const Result anyway = RunBinary("simulate " + edited + " --frames " + frames + " --out " + out + "_other --any-frames");
  EXPECT_EQ(anyway.exit_code, 0) << anyway.err;
}

// Flag values that no job can use are one line naming the flag, exit 1, before any work: an
// empty output or input name (an empty --out would write into the working directory), a
// height or position that is not finite or lies beyond the 1e6 m that project files allow
// (a NaN scanline aborted inside Embree), a brightness or click threshold that is not a finite
// positive number (--threshold inf took every click), and the mesh-import flags given with a
// project (its objects carry their own).
TEST(Cli, UnusableFlagValuesAreOneLine) {
  const std::string project = std::string(SL_SOURCE_DIR) + "/examples/vase_2proj.json";
  const std::string out = CliDir() + "/unusable";
  const std::string empty_name = ": expected a file or directory name, found an empty one\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + project + " --out ''", "error: --out" + empty_name},
      {"blend " + project + " --out ''", "error: --out" + empty_name},
      {"simulate " + project + " --frames '' --out " + out, "error: --frames" + empty_name},
      {"simulate " + project + " --frames " + out + " --out ''", "error: --out" + empty_name},
      {"evaluate " + project + " --out ''", "error: --out" + empty_name},
      {"demo --out ''", "error: --out" + empty_name},
      {"calibrate --points '' -o " + out + "/p.json", "error: --points" + empty_name},
      {"calibrate --points x.csv -o ''", "error: --output" + empty_name},
      {"calibrate --points x.csv --intrinsics '' -o " + out + "/p.json", "error: --intrinsics" + empty_name},
      {"calibrate --points x.csv --threshold inf -o " + out + "/p.json",
       "error: --threshold: expected a finite number of pixels > 0, found inf\n"},
      {"calibrate --points x.csv --threshold 0 -o " + out + "/p.json",
       "error: --threshold: expected a finite number of pixels > 0, found 0\n"},
      {"blend " + project + " --out " + out + " --scanline-z nan",
       "error: --scanline-z: expected a coordinate (metres) within 1e+06 m of the origin, found nan\n"},
      {"blend " + project + " --out " + out + " --scanline-z 2e6",
       "error: --scanline-z: expected a coordinate (metres) within 1e+06 m of the origin, found 2000000\n"},
      {"render " + project + " --out " + out + " --viewer 1e300,0,0",
       "error: --viewer: expected a position within 1e+06 m of the origin, found '1e300,0,0'\n"},
      {"render " + project + " --out " + out + " --brightness inf",
       "error: --brightness: expected a number in [1.2e-38, 3.4e38] (a float's normal range), found inf\n"},
      {"render " + project + " --out " + out + " --brightness -1",
       "error: --brightness: expected a number in [1.2e-38, 3.4e38] (a float's normal range), found -1\n"},
      {"render " + project + " --out " + out + " --brightness 1e39",
       "error: --brightness: expected a number in [1.2e-38, 3.4e38] (a float's normal range), found 1e+39\n"},
      {"inspect --unit-scale 0.001 " + project,
       "error: --unit-scale: applies to a mesh file; a project's objects say it as \"unit_scale\"\n"},
      {"inspect --up-axis y " + project, "error: --up-axis: applies to a mesh file; a project's objects say it as \"up_axis\"\n"},
  };
  for (const auto& [args, expected] : cases) {
    const Result r = RunBinary(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_EQ(r.err, expected) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "a refused command wrote " << out;
}

// SHADERLAMPS_GL_DEVICE (render/gl_context.h) picks the GL device; a value that names none is
// one line before anything is written, and "software" renders on the CPU.
TEST(Cli, ABadGlDeviceIsOneLineBeforeAnythingIsWritten) {
  const std::string project = std::string(SL_SOURCE_DIR) + "/examples/vase_2proj.json";
  const std::string out = CliDir() + "/gl_device";
  std::filesystem::remove_all(out);
  const std::string expected = "error: SHADERLAMPS_GL_DEVICE: 'gpu' is no device: expected auto, software or a device number (";
  // The binary inherits this process's environment.
  struct SetForTheTest {
    explicit SetForTheTest(const char* value) { setenv("SHADERLAMPS_GL_DEVICE", value, 1); }
    ~SetForTheTest() { unsetenv("SHADERLAMPS_GL_DEVICE"); }
  };
  SetForTheTest gpu("gpu");
  for (const std::string& command :
       {"render " + project + " --out " + out, "evaluate --quick " + project + " --out " + out, "demo --quick --out " + out}) {
    const Result r = RunBinary(command);
    EXPECT_EQ(r.exit_code, 1) << command;
    EXPECT_EQ(r.err.rfind(expected, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << command;
  }
  SetForTheTest software_device("software");
  const Result software = RunBinary("render " + project + " --out " + out);
  ASSERT_EQ(software.exit_code, 0) << software.err;
  EXPECT_NE(shaderlamps::ReadJsonFile(out + "/render.json")["gl"].get<std::string>().find("pipe"), std::string::npos);
}

TEST(Cli, UnknownSubcommandIsAnError) {
  EXPECT_NE(RunBinary("frobnicate").exit_code, 0);
  EXPECT_NE(RunBinary("").exit_code, 0);
}

}  // namespace
