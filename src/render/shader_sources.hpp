#pragma once
// Internal: the GLSL files of shaders/, embedded into the binary by embed_shaders.cmake.
#include <cstddef>
#include <string_view>

namespace voxbench::render::detail {

/// One embedded shader file: its name under shaders/ and its full text.
struct ShaderFile {
  const char* name;
  const char* source;
};

extern const ShaderFile kShaderFiles[];
extern const std::size_t kShaderFileCount;

/// The embedded text of shaders/`name`, or an empty view when no such file was embedded.
[[nodiscard]] inline std::string_view shaderSource(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kShaderFileCount; ++i) {
    if (name == kShaderFiles[i].name) return kShaderFiles[i].source;
  }
  return {};
}

}  // namespace voxbench::render::detail
