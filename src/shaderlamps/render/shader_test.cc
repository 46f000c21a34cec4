#include "shaderlamps/render/program_variants.h"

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

// The programs the renderer and the window compile (program_variants.h), with every frame
// pass variant for no light, one shadowed point light, two lights of both kinds with and
// without shadows, four, three with a cube map, a directional light's map and a point
// light's cone, two spot lights (one shadowed) with a directional light, and the three with a
// cube map again with the bilinear shadow filter.
std::vector<ProgramVariant> Programs() {
  return EveryProgramVariant({{0, 0, 0, 0, 0},
                              {1, 1, 1, 0, 0},
                              {2, 1, 2, 0, 0},
                              {4, 5, 11, 0, 0},
                              {3, 5, 7, 1, 0},
                              {3, 6, 3, 0, 6},
                              {3, 5, 7, 1, 0, true}});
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
  for (const ProgramVariant& program : Programs()) {
    std::string what = program.vertex_files.back() + " + " + program.fragment_files.back();
    for (const auto& [name, value] : program.defines) what += fmt::format(" {}={}", name, value);
    const auto vert = file_of(Joined(StageSources(program.vertex_files, program.defines)), "vert", what);
    const auto frag = file_of(Joined(StageSources(program.fragment_files, program.defines)), "frag", what);
    first_of_kind.try_emplace(program.fragment_files.back(), vert, frag);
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
