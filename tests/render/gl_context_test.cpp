#include <gtest/gtest.h>

#include <cstdio>

#include "gl_test_support.hpp"
#include "shader_program.hpp"

namespace voxbench::render {
namespace {

TEST(GlContext, IsACoreProfileOfAtLeast33WithUsableLimits) {
  auto& f = test::GlFixture::get();
  const ContextInfo& info = f.context->info();
  EXPECT_NE(info.version.find("Core Profile"), std::string::npos) << info.version;
  EXPECT_GE(info.maxRenderbufferSize, 8192);
  EXPECT_GE(info.maxViewport, 8192);
}

TEST(GlContext, IsOfTheBackendAskedFor) {
  auto& f = test::GlFixture::get();
  const ContextInfo& info = f.context->info();
  const ContextBackend asked = test::GlFixture::backend();
  if (asked != ContextBackend::kAuto) {
    EXPECT_EQ(info.backend, asked) << info.platform;
  }
  EXPECT_EQ(info.platform.rfind(backendName(info.backend), 0), 0u) << info.platform;
  std::printf("  %s: %s, %s\n", info.platform.c_str(), info.renderer.c_str(), info.version.c_str());
}

TEST(GlContext, BackendNamesRoundTripAndAWrongOneIsNamed) {
  for (ContextBackend b : {ContextBackend::kAuto, ContextBackend::kEgl, ContextBackend::kOsMesa}) {
    auto parsed = parseBackend(backendName(b));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, b);
  }
  auto wrong = parseBackend("vulkan");
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("'vulkan'"), std::string::npos);
  EXPECT_NE(wrong.error().message.find("auto, egl or osmesa"), std::string::npos);
}

TEST(ShaderProgram, ACompileErrorNamesTheFileAndLine) {
  test::GlFixture::get();
  auto program = detail::ShaderProgram::build(
      {{GL_VERTEX_SHADER, "broken.vert",
        "#version 330 core\nvoid main() {\n  gl_Position = undefinedThing;\n}\n"}});
  ASSERT_FALSE(program);
  const std::string text = program.error().describe();
  EXPECT_NE(text.find("shaders/broken.vert:3:"), std::string::npos) << text;
}

TEST(ShaderProgram, ALinkErrorIsReported) {
  test::GlFixture::get();
  auto program = detail::ShaderProgram::build(
      {{GL_VERTEX_SHADER, "a.vert",
        "#version 330 core\nvoid f();\nvoid main() { f(); gl_Position = vec4(0); }\n"},
       {GL_FRAGMENT_SHADER, "a.frag", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1); }\n"}});
  ASSERT_FALSE(program);
  EXPECT_NE(program.error().message.find("link error"), std::string::npos) << program.error().describe();
}

TEST(Renderer, RejectsZeroAndHugeImageSizes) {
  auto& r = *test::GlFixture::get().renderer;
  auto zero = r.beginFrame({0, 240});
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("0x240"), std::string::npos);
  auto huge = r.beginFrame({100000, 240});
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.error().message.find("limit"), std::string::npos);
}

TEST(Renderer, ATransparentFrameWithNothingDrawnIsFullyTransparent) {
  auto& r = *test::GlFixture::get().renderer;
  FrameOptions o{16, 8, 4, true, {1, 1, 1, 1}};
  ASSERT_TRUE(r.beginFrame(o));
  auto img = r.endFrame();
  ASSERT_TRUE(img);
  for (std::size_t i = 3; i < img->pixels.size(); i += 4) ASSERT_EQ(img->pixels[i], 0);
}

TEST(Renderer, AnOpaqueFrameIsClearedToTheBackground) {
  auto& r = *test::GlFixture::get().renderer;
  FrameOptions o{16, 8, 1, false, {1.0f, 0.0f, 0.0f, 1.0f}};
  ASSERT_TRUE(r.beginFrame(o));
  auto img = r.endFrame();
  ASSERT_TRUE(img);
  EXPECT_EQ(img->at(3, 3)[0], 255);
  EXPECT_EQ(img->at(3, 3)[1], 0);
  EXPECT_EQ(img->at(3, 3)[3], 255);
}

}  // namespace
}  // namespace voxbench::render
