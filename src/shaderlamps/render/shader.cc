#include "shaderlamps/render/shader.h"

#include <algorithm>
#include <regex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace shaderlamps {
namespace {

const char* Find(const std::string& name, const std::vector<EmbeddedFile>& sources) {
  for (const EmbeddedFile& s : sources) {
    if (name == s.name) return s.text;
  }
  throw std::runtime_error(fmt::format("shader '{}' is not embedded", name));
}

// File i > 0 of a stage starts with "#line <i * kLinesPerFile + 1> <i>", so that a log's
// line number says the file whatever the driver does with the source-string number (Mesa
// reports 0; others report i).
constexpr int kLinesPerFile = 100000;

// Mesa and NVIDIA report "<string>:<line>(<column>)" or "<string>(<line>)"; map them back to
// "<file>:<line>".
std::string NameLines(const std::string& log, const std::vector<std::string>& files) {
  std::string out;
  const std::regex location(R"((\d+)[:(](\d+)\)?)");
  size_t start = 0;
  while (start < log.size()) {
    size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    std::string line = log.substr(start, end - start);
    std::smatch m;
    if (std::regex_search(line, m, location) && m.position(0) == 0) {
      const size_t number = std::stoul(m[2]);
      const size_t index = number >= size_t(kLinesPerFile) ? number / kLinesPerFile : std::stoul(m[1]);
      if (index < files.size()) line = fmt::format("{}:{}{}", files[index], number % kLinesPerFile, m.suffix().str());
    }
    if (!line.empty()) out += line + "\n";
    start = end + 1;
  }
  return out;
}

// The info log of a shader (glGetShaderiv, glGetShaderInfoLog) or a program
// (glGetProgramiv, glGetProgramInfoLog), without its terminating NUL.
template <typename GetIv, typename GetLog>
std::string InfoLog(GLuint object, GetIv get_iv, GetLog get_log) {
  GLint length = 0;
  get_iv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(std::max(length, 1), '\0');
  get_log(object, length, nullptr, log.data());
  return log.c_str();
}

// The first file's text with the definitions after its #version line (which must come
// first in GLSL), then a #line that gives its next line number 2 again.
std::string WithDefines(const std::string& text, const ShaderDefines& defines) {
  if (defines.empty()) return text;
  std::string lines;
  for (const auto& [name, value] : defines) lines += fmt::format("#define {} {}\n", name, value);
  if (text.rfind("#version", 0) != 0) return lines + "#line 1 0\n" + text;
  const size_t end = text.find('\n');
  if (end == std::string::npos) return text + "\n" + lines;
  return text.substr(0, end + 1) + lines + "#line 2 0\n" + text.substr(end + 1);
}

GLuint Compile(GLenum stage, const std::vector<std::string>& files, const ShaderDefines& defines,
               const std::vector<EmbeddedFile>& sources) {
  const std::vector<std::string> texts = StageSources(files, defines, sources);
  std::vector<const char*> pointers;
  for (const std::string& t : texts) pointers.push_back(t.c_str());
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, static_cast<GLsizei>(pointers.size()), pointers.data(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = InfoLog(shader, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(shader);
    throw std::runtime_error("shader compile error:\n" + NameLines(log, files));
  }
  return shader;
}

}  // namespace

std::vector<std::string> StageSources(const std::vector<std::string>& files, const ShaderDefines& defines,
                                      const std::vector<EmbeddedFile>& sources) {
  std::vector<std::string> texts;
  for (size_t i = 0; i < files.size(); ++i) {
    // Every file after the first numbers its lines from i * kLinesPerFile + 1.
    std::string text = i > 0 ? fmt::format("#line {} {}\n", i * kLinesPerFile + 1, i) : std::string();
    text.append(i == 0 ? WithDefines(Find(files[i], sources), defines) : std::string(Find(files[i], sources)));
    texts.push_back(std::move(text));
  }
  return texts;
}

GlProgram::GlProgram(const std::vector<std::string>& vertex_files, const std::vector<std::string>& fragment_files,
                     const ShaderDefines& defines, const std::vector<EmbeddedFile>& sources) {
  const GLuint vertex = Compile(GL_VERTEX_SHADER, vertex_files, defines, sources);
  GLuint fragment = 0;
  try {
    fragment = Compile(GL_FRAGMENT_SHADER, fragment_files, defines, sources);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vertex);
  glAttachShader(id_, fragment);
  glLinkProgram(id_);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = InfoLog(id_, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(id_);
    id_ = 0;
    throw std::runtime_error(fmt::format("shader link error ({} + {}): {}", fmt::join(vertex_files, "+"),
                                         fmt::join(fragment_files, "+"), log));
  }
}

GlProgram::~GlProgram() {
  if (id_ != 0) glDeleteProgram(id_);
}

GlProgram::GlProgram(GlProgram&& other) noexcept : id_(std::exchange(other.id_, 0)), locations_(std::move(other.locations_)) {}

GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
  if (this != &other) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = std::exchange(other.id_, 0);
    locations_ = std::move(other.locations_);
  }
  return *this;
}

GLint GlProgram::Location(const std::string& name) const {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint location = glGetUniformLocation(id_, name.c_str());
  locations_.emplace(name, location);
  return location;
}

}  // namespace shaderlamps
