#pragma once
// voxbench::render GL contexts: a headless OpenGL 3.3+ core-profile context behind an interface.
//
// Index:
//   ContextBackend  - which platform layer creates the context (EGL, OSMesa, or auto).
//   parseBackend()  - "auto" | "egl" | "osmesa" -> ContextBackend (for --gl); backendName().
//   ContextOptions  - backend and requested GL version.
//   ContextInfo     - what the driver reports (vendor, renderer, version, limits).
//   GlContext       - the interface: make current, look up entry points, report info.
//   createContext() - creates a context, makes it current and loads voxbench's GL functions.
//
// Rendering always goes into framebuffer objects, so a context needs no window or drawable of
// its own size. One context per thread; a context is not thread-safe. voxbench's GL entry points
// are process-wide, so one process uses one backend (the first context's).
#include <memory>
#include <string>

#include "voxbench/core/error.hpp"

namespace voxbench::render {

/// The platform layer.
/// - kEgl: EGL without a window: the EGL device platform on a real GPU when there is one,
///   else Mesa's surfaceless platform (llvmpipe on a machine without a GPU).
/// - kOsMesa: Mesa's OSMesa, in-process on the CPU (llvmpipe); removed in Mesa 25.1.
/// - kAuto: EGL, and OSMesa when EGL cannot make a context.
enum class ContextBackend { kAuto, kEgl, kOsMesa };

/// "auto", "egl" or "osmesa"; anything else is an error naming the choices.
[[nodiscard]] core::Result<ContextBackend> parseBackend(const std::string& name);
/// "auto", "egl" or "osmesa".
[[nodiscard]] std::string backendName(ContextBackend backend);

/// What to create. The newest of (4.5, 3.3) that the driver offers is used when major == 0.
struct ContextOptions {
  ContextBackend backend = ContextBackend::kAuto;
  int major = 0;
  int minor = 0;
};

/// Driver strings and the limits that bound image sizes.
struct ContextInfo {
  ContextBackend backend = ContextBackend::kOsMesa;  // the one that made it (never kAuto)
  std::string platform;                              // "osmesa", "egl device", "egl surfaceless"
  std::string vendor, renderer, version;
  int maxRenderbufferSize = 0;  // GL_MAX_RENDERBUFFER_SIZE
  int maxSamples = 0;           // GL_MAX_SAMPLES
  int maxViewport = 0;          // min of GL_MAX_VIEWPORT_DIMS
};

/// A current-able GL context. Move-free: owned through std::unique_ptr.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread.
  [[nodiscard]] virtual core::Status makeCurrent() = 0;
  /// The driver's entry point named `name` (e.g. "glClear"), or null.
  [[nodiscard]] virtual void* procAddress(const char* name) const = 0;
  /// Driver strings and limits, read at creation.
  [[nodiscard]] virtual const ContextInfo& info() const noexcept = 0;
};

/// Creates a headless core-profile context, makes it current and loads the GL functions.
/// Errors say which backend failed and which GL versions were tried (with kAuto: both).
[[nodiscard]] core::Result<std::unique_ptr<GlContext>> createContext(const ContextOptions& options = {});

}  // namespace voxbench::render
