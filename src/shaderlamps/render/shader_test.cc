#include "shaderlamps/render/shader.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shaderlamps/core/atomic_file.h"

namespace shaderlamps {
namespace {

struct Program {
  std::vector<std::string> vertex, fragment;
  ShaderDefines defines;
};

// The programs the renderer and the window compile, over the definitions they choose from
// (render/renderer.cc's Variant calls, render/gl_window.cc's present program): every frame.frag
// variant for no light, one shadowed point light, two lights of both kinds with and without
// shadows, and four.
std::vector<Program> Programs() {
  std::vector<Program> programs;
  const std::vector<ShaderDefines> lights = {
      {{"NUM_LIGHTS", 0}, {"LIGHT_POINT_BITS", 0}, {"LIGHT_SHADOW_BITS", 0}},
      {{"NUM_LIGHTS", 1}, {"LIGHT_POINT_BITS", 1}, {"LIGHT_SHADOW_BITS", 1}},
      {{"NUM_LIGHTS", 2}, {"LIGHT_POINT_BITS", 1}, {"LIGHT_SHADOW_BITS", 2}},
      {{"NUM_LIGHTS", 4}, {"LIGHT_POINT_BITS", 5}, {"LIGHT_SHADOW_BITS", 11}}};
  for (const ShaderDefines& light : lights) {
    for (int bits = 0; bits < 16; ++bits) {
      for (int part_mode = 0; part_mode < 3; ++part_mode) {
        ShaderDefines defines = light;
        defines.insert(defines.end(), {{"HAS_SPECULAR", bits & 1},
                                       {"HAS_WEIGHTS", (bits >> 1) & 1},
                                       {"ENCODE_OUTPUT", (bits >> 2) & 1},
                                       {"RESPONSE_LUT", (bits >> 3) & 1},
                                       {"PART_MODE", part_mode},
                                       {"AT_FAR_PLANE", 1}});
        programs.push_back({{"fullscreen.vert"}, {"shading.glsl", "response.glsl", "frame.frag"}, defines});
      }
    }
  }
  for (int texture = 0; texture < 2; ++texture) {
    programs.push_back({{"mesh.vert"}, {"gbuffer.frag"}, {{"HAS_TEXTURE", texture}}});
    programs.push_back({{"mesh.vert"}, {"albedo.frag"}, {{"HAS_TEXTURE", texture}}});
  }
  for (int remap = 0; remap < 2; ++remap) {
    for (int lut = 0; lut < 2; ++lut) {
      programs.push_back({{"fullscreen.vert"}, {"shading.glsl", "response.glsl", "encode.frag"},
                          {{"HAS_REMAP", remap}, {"RESPONSE_LUT", lut}}});
    }
  }
  programs.push_back({{"mesh.vert"}, {"shading.glsl", "coverage.frag"}, {}});
  programs.push_back({{"mesh.vert"}, {"depth.frag"}, {}});
  programs.push_back({{"fullscreen.vert"}, {"present.frag"}, {}});
  return programs;
}

// A stage's source strings as one text.
std::string Joined(const std::vector<std::string>& texts) {
  std::string text;
  for (const std::string& t : texts) text += t;
  return text;
}

// Runs glslang on the given files (`-l`: linked as one program), its output in `log`.
int RunGlslang(const std::vector<std::filesystem::path>& files, bool link, const std::filesystem::path& log) {
  std::string command = fmt::format("'{}'{}", SL_GLSLANG_VALIDATOR, link ? " -l" : "");
  for (const auto& file : files) command += fmt::format(" '{}'", file.string());
  command += fmt::format(" > '{}' 2>&1", log.string());
  return std::system(command.c_str());
}

// Every program's stages as GlProgram assembles them, checked by glslang, the GLSL reference
// compiler (no errors, no warnings): each distinct stage text compiled (one glslang run for
// all), and each program kind's first variant linked. The shaders so keep to GLSL 4.50 core
// as its specification has it, not only as Mesa takes it, so that GPU drivers compile them
// too.
TEST(Shaders, EveryVariantPassesTheGlslReferenceCompiler) {
  const std::filesystem::path dir = std::filesystem::path(SL_TEST_OUTPUT_DIR) / "render" / "glslang";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::map<std::string, std::filesystem::path> stage_files;  // text -> file
  std::string index;                                          // file -> program and definitions
  std::vector<std::filesystem::path> files;
  std::map<std::string, std::pair<std::filesystem::path, std::filesystem::path>> first_of_kind;
  const auto file_of = [&](const std::string& text, const char* extension, const std::string& what) {
    auto it = stage_files.find(text);
    if (it != stage_files.end()) return it->second;
    const std::filesystem::path file = dir / fmt::format("stage_{}.{}", stage_files.size(), extension);
    WriteFileAtomically(file.string(), text);
    files.push_back(file);
    index += fmt::format("{}: {}\n", file.filename().string(), what);
    return stage_files.emplace(text, file).first->second;
  };
  for (const Program& program : Programs()) {
    std::string what = program.vertex.back() + " + " + program.fragment.back();
    for (const auto& [name, value] : program.defines) what += fmt::format(" {}={}", name, value);
    const auto vert = file_of(Joined(StageSources(program.vertex, program.defines)), "vert", what);
    const auto frag = file_of(Joined(StageSources(program.fragment, program.defines)), "frag", what);
    first_of_kind.try_emplace(program.fragment.back(), vert, frag);
  }
  const std::filesystem::path log = dir / "log.txt";
  const int status = RunGlslang(files, false, log);
  const std::string output = ReadFileToString(log.string());
  EXPECT_EQ(status, 0) << output << "\n" << index;
  EXPECT_EQ(output.find("WARNING"), std::string::npos) << output << "\n" << index;
  for (const auto& [kind, stages] : first_of_kind) {
    const int linked = RunGlslang({stages.first, stages.second}, true, log);
    EXPECT_EQ(linked, 0) << kind << ":\n" << ReadFileToString(log.string());
  }
  std::printf("%zu stage texts compiled and %zu programs linked by glslang\n", files.size(), first_of_kind.size());
  EXPECT_GT(files.size(), 200u);
}

}  // namespace
}  // namespace shaderlamps
