#pragma once
// Shared fixture of the GL tests: one context and renderer per test binary, of the backend that
// VOXBENCH_GL names (auto, egl or osmesa; ctest runs every GL test once per backend).
#include <gtest/gtest.h>

#include <cstdlib>

#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"

namespace voxbench::render::test {

/// The process-wide context and renderer (created on first use; asserts on failure).
struct GlFixture {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;

  /// The backend VOXBENCH_GL asks for (auto when unset).
  static ContextBackend backend() {
    const char* name = std::getenv("VOXBENCH_GL");
    if (name == nullptr || *name == '\0') return ContextBackend::kAuto;
    auto b = parseBackend(name);
    if (!b) ADD_FAILURE() << b.error().describe();
    return b ? *b : ContextBackend::kAuto;
  }

  static GlFixture& get() {
    static GlFixture fixture = [] {
      GlFixture f;
      ContextOptions options;
      options.backend = backend();
      auto ctx = createContext(options);
      if (!ctx) ADD_FAILURE() << ctx.error().describe();
      f.context = std::move(ctx.value());
      auto r = Renderer::create(*f.context);
      if (!r) ADD_FAILURE() << r.error().describe();
      f.renderer = std::move(r.value());
      return f;
    }();
    return fixture;
  }
};

}  // namespace voxbench::render::test
