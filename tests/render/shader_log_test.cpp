#include <gtest/gtest.h>

#include "shader_program.hpp"
#include "shader_sources.hpp"

namespace voxbench::render::detail {
namespace {

TEST(ShaderLog, MesaLocationsBecomeFileAndLine) {
  const auto lines = formatInfoLog("shaders/voxel.frag", "0:12(5): error: `foo' undeclared\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "shaders/voxel.frag:12: error: `foo' undeclared");
}

TEST(ShaderLog, NvidiaLocationsBecomeFileAndLine) {
  const auto lines = formatInfoLog("shaders/a.vert", "0(7) : error C1008: undefined variable \"x\"");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "shaders/a.vert:7: error C1008: undefined variable \"x\"");
}

TEST(ShaderLog, LinesWithoutLocationsKeepTheirText) {
  const auto lines = formatInfoLog("shaders/a.vert", "error: linking failed\n\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "shaders/a.vert: error: linking failed");
}

TEST(EmbeddedShaders, EveryShaderFileIsEmbeddedWithItsVersionLine) {
  for (const char* name : {"voxel.vert", "voxel.frag", "box.vert", "box.frag", "line.vert", "line.geom",
                           "line.frag", "imgui.vert", "imgui.frag"}) {
    const std::string_view src = shaderSource(name);
    EXPECT_EQ(src.substr(0, 17), "#version 330 core") << name;
  }
  EXPECT_TRUE(shaderSource("missing.frag").empty());
}

}  // namespace
}  // namespace voxbench::render::detail
