// GLSL compile/link with diagnostics that name shaders/<file>:<line>.
#include "shader_program.hpp"

#include <cctype>
#include <sstream>

#include "shader_sources.hpp"

namespace voxbench::render::detail {
namespace {

std::string shaderLog(GLuint shader) {
  GLint len = 0;
  gl::GetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
  gl::GetShaderInfoLog(shader, len, nullptr, log.data());
  log.resize(std::char_traits<char>::length(log.c_str()));
  return log;
}

std::string programLog(GLuint program) {
  GLint len = 0;
  gl::GetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
  gl::GetProgramInfoLog(program, len, nullptr, log.data());
  log.resize(std::char_traits<char>::length(log.c_str()));
  return log;
}

// Parses a decimal number at s[i]; advances i. Returns -1 when none.
long parseNumber(std::string_view s, std::size_t& i) {
  if (i >= s.size() || !std::isdigit(static_cast<unsigned char>(s[i]))) return -1;
  long v = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) v = v * 10 + (s[i++] - '0');
  return v;
}

}  // namespace

std::vector<std::string> formatInfoLog(std::string_view file, std::string_view log) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < log.size()) {
    std::size_t end = log.find('\n', start);
    if (end == std::string_view::npos) end = log.size();
    std::string_view line = log.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    std::size_t i = 0;
    long lineNo = -1;
    const long sourceIndex = parseNumber(line, i);
    if (sourceIndex >= 0 && i < line.size() && line[i] == ':') {  // Mesa: 0:12(5): msg
      ++i;
      lineNo = parseNumber(line, i);
      if (lineNo >= 0 && i < line.size() && line[i] == '(') {
        while (i < line.size() && line[i] != ')') ++i;
        ++i;
      }
    } else if (sourceIndex >= 0 && i < line.size() && line[i] == '(') {  // NVIDIA: 0(12) : msg
      ++i;
      lineNo = parseNumber(line, i);
      if (i < line.size() && line[i] == ')') ++i;
    }
    if (lineNo >= 0) {
      while (i < line.size() && (line[i] == ' ' || line[i] == ':')) ++i;
      out.push_back(std::string(file) + ":" + std::to_string(lineNo) + ": " + std::string(line.substr(i)));
    } else {
      out.push_back(std::string(file) + ": " + std::string(line));
    }
  }
  return out;
}

core::Result<ShaderProgram> ShaderProgram::build(const std::vector<ShaderStage>& stages) {
  ShaderProgram result;
  result.program_ = ProgramName::create();
  std::vector<GLuint> shaders;
  core::Error error{""};
  std::string names;
  for (const auto& stage : stages) {
    names += (names.empty() ? "" : ", ") + stage.name;
    GLuint shader = gl::CreateShader(stage.type);
    const char* src = stage.source.c_str();
    gl::ShaderSource(shader, 1, &src, nullptr);
    gl::CompileShader(shader);
    GLint ok = GL_FALSE;
    gl::GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      if (error.message.empty()) error.message = "GLSL compile error in shaders/" + stage.name;
      for (auto& l : formatInfoLog("shaders/" + stage.name, shaderLog(shader))) error.details.push_back(l);
    }
    shaders.push_back(shader);
  }
  if (error.message.empty()) {
    for (GLuint s : shaders) gl::AttachShader(result.program_.id(), s);
    gl::LinkProgram(result.program_.id());
    GLint ok = GL_FALSE;
    gl::GetProgramiv(result.program_.id(), GL_LINK_STATUS, &ok);
    if (!ok) {
      error.message = "GLSL link error in program (" + names + ")";
      for (auto& l : formatInfoLog("shaders/" + stages.back().name, programLog(result.program_.id()))) {
        error.details.push_back(l);
      }
    }
    for (GLuint s : shaders) gl::DetachShader(result.program_.id(), s);
  }
  for (GLuint s : shaders) gl::DeleteShader(s);
  if (!error.message.empty()) return error;
  return result;
}

core::Result<ShaderProgram> ShaderProgram::fromFiles(const std::vector<std::string>& files,
                                                     const std::vector<std::string>& defines) {
  std::vector<ShaderStage> stages;
  for (const auto& f : files) {
    const std::string_view src = shaderSource(f);
    if (src.empty()) return core::Error{"shader shaders/" + f + " was not embedded into the binary"};
    GLenum type = GL_VERTEX_SHADER;
    if (f.ends_with(".frag")) {
      type = GL_FRAGMENT_SHADER;
    } else if (f.ends_with(".geom")) {
      type = GL_GEOMETRY_SHADER;
    } else if (!f.ends_with(".vert")) {
      return core::Error{"shader shaders/" + f + ": unknown stage (want .vert, .geom or .frag)"};
    }
    std::string text(src);
    if (!defines.empty()) {
      // After the #version line (GLSL wants it first), then #line 2 to keep the file's numbering.
      const std::size_t eol = text.find('\n');
      std::string block;
      for (const auto& d : defines) block += "#define " + d + "\n";
      block += "#line 2\n";
      text.insert(eol == std::string::npos ? text.size() : eol + 1, block);
    }
    stages.push_back({type, f, std::move(text)});
  }
  return build(stages);
}

GLint ShaderProgram::uniform(const char* name) {
  auto it = uniforms_.find(name);
  if (it != uniforms_.end()) return it->second;
  const GLint loc = gl::GetUniformLocation(program_.id(), name);
  uniforms_.emplace(name, loc);
  return loc;
}

}  // namespace voxbench::render::detail
