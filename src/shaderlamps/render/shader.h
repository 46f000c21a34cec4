// GLSL programs from the shader files embedded at build time (render/shaders/*.vert, *.frag,
// *.glsl; cmake/EmbedShaders.cmake). A stage may be several files concatenated (a shared
// *.glsl first); compile and link errors name the shader file and line. Preprocessor
// definitions select a variant of a program (a shader specialised at compile time).
#pragma once

#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "shaderlamps/core/embedded_file.h"
#include "shaderlamps/render/gl.h"

namespace shaderlamps {

// Every embedded shader file (generated source).
const std::vector<EmbeddedFile>& EmbeddedShaderSources();

// "#define NAME VALUE" lines, given to both stages right after the first file's #version
// line (line numbers in errors stay those of the files).
using ShaderDefines = std::vector<std::pair<std::string, int>>;

// The source strings of one stage as GlProgram gives them to GL: the files in order, the
// definitions after the first file's #version line, #line directives that number each later
// file's lines from i * 100000 + 1. Throws std::runtime_error if a file is not among `sources`.
std::vector<std::string> StageSources(const std::vector<std::string>& files, const ShaderDefines& defines,
                                      const std::vector<EmbeddedFile>& sources = EmbeddedShaderSources());

class GlProgram {
 public:
  // Throws std::runtime_error "frame.frag:12: error: ..." on compile or link errors, or if a
  // file is not among `sources` (the embedded shader files unless a test passes others).
  GlProgram(const std::vector<std::string>& vertex_files, const std::vector<std::string>& fragment_files,
            const ShaderDefines& defines = {}, const std::vector<EmbeddedFile>& sources = EmbeddedShaderSources());
  ~GlProgram();
  GlProgram(GlProgram&& other) noexcept;
  GlProgram& operator=(GlProgram&& other) noexcept;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return id_; }
  void Use() const { glUseProgram(id_); }
  // -1 for uniforms the compiler removed (setting them is then a no-op, as in GL).
  GLint Location(const std::string& name) const;

 private:
  GLuint id_ = 0;
  mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace shaderlamps
