#pragma once
// Internal: GLSL programs built from the embedded files of shaders/.
//
// Index:
//   ShaderStage    - one stage's file name and source.
//   ShaderProgram  - a linked program (move-only) with cached uniform lookups.
//   formatInfoLog() - rewrites a driver's info log so each line names "file:line".
#include <glm/glm.hpp>

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gl_objects.hpp"
#include "voxbench/core/error.hpp"

namespace voxbench::render::detail {

/// One shader stage: GL_VERTEX_SHADER etc., the file name used in messages, and its text.
struct ShaderStage {
  GLenum type;
  std::string name;
  std::string source;
};

/// A linked GLSL program. Move-only; the context must be current for every call.
class ShaderProgram {
 public:
  ShaderProgram() = default;

  /// Compiles and links `stages`. Errors name the file and line of every GLSL diagnostic.
  [[nodiscard]] static core::Result<ShaderProgram> build(const std::vector<ShaderStage>& stages);
  /// Builds from embedded files of shaders/ (type inferred from .vert/.geom/.frag), with
  /// `#define NAME` for each of `defines` inserted after each file's #version line (line
  /// numbers in messages stay those of the file).
  [[nodiscard]] static core::Result<ShaderProgram> fromFiles(const std::vector<std::string>& files,
                                                             const std::vector<std::string>& defines = {});

  void use() const { gl::UseProgram(program_.id()); }
  [[nodiscard]] GLuint id() const noexcept { return program_.id(); }
  /// Uniform location by name (-1 when the driver optimised it away; setting it is a no-op).
  [[nodiscard]] GLint uniform(const char* name);

  void set(const char* name, int v) { gl::Uniform1i(uniform(name), v); }
  void set(const char* name, float v) { gl::Uniform1f(uniform(name), v); }
  void set(const char* name, glm::vec2 v) { gl::Uniform2f(uniform(name), v.x, v.y); }
  void set(const char* name, glm::vec3 v) { gl::Uniform3f(uniform(name), v.x, v.y, v.z); }
  void set(const char* name, glm::vec4 v) { gl::Uniform4f(uniform(name), v.x, v.y, v.z, v.w); }
  void set(const char* name, const glm::mat4& m) {
    gl::UniformMatrix4fv(uniform(name), 1, GL_FALSE, &m[0][0]);
  }

 private:
  ProgramName program_;
  std::unordered_map<std::string, GLint> uniforms_;
};

/// Rewrites a GLSL info log: Mesa's "0:12(5): error: x" and NVIDIA's "0(12) : error x" become
/// "<file>:12: error: x". Lines without a location are kept as they are.
[[nodiscard]] std::vector<std::string> formatInfoLog(std::string_view file, std::string_view log);

}  // namespace voxbench::render::detail
