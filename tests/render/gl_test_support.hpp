#pragma once
// Shared fixture of the GL tests: one OSMesa context and renderer per test binary.
#include <gtest/gtest.h>

#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"

namespace voxbench::render::test {

/// The process-wide context and renderer (created on first use; asserts on failure).
struct GlFixture {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;

  static GlFixture& get() {
    static GlFixture fixture = [] {
      GlFixture f;
      auto ctx = createContext();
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
