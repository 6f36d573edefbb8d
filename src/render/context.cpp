// createContext(): picks the backend (auto prefers EGL, then OSMesa) and reads what the driver
// reports; the backends themselves are in egl_context.cpp and osmesa_context.cpp.
#include <algorithm>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "context_backends.hpp"

namespace voxbench::render {
namespace {

// llvmpipe mallocs each frame's binned scene (tens of MiB for a large map) and frees it when the
// frame is rasterized. glibc hands freed memory at the top of the heap back to the kernel
// beyond M_TRIM_THRESHOLD (128 KiB by default), so every frame faulted those pages in afresh:
// ~6000 page faults and 20-25% of a 1080p frame's CPU time on forest_gen_big_forest0. Freed
// memory up to 1 GiB now stays in the heap for the next frame. Setting it turns off glibc's
// sliding mmap threshold, so M_MMAP_THRESHOLD is fixed at that threshold's own ceiling (32 MiB):
// per-frame buffers below it (a 1080p readback is 8 MiB) come from the heap and are reused
// instead of being mapped and faulted in each frame. Process-wide; set once, with the first
// context.
void keepFreedMemoryForNextFrame() {
#if defined(__GLIBC__)
  static const bool once = [] {
    return mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1 && mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  }();
  (void)once;
#endif
}

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(gl::GetString(name));
  return s ? s : "";
}

}  // namespace

core::Result<ContextBackend> parseBackend(const std::string& name) {
  if (name == "auto") return ContextBackend::kAuto;
  if (name == "egl") return ContextBackend::kEgl;
  if (name == "osmesa") return ContextBackend::kOsMesa;
  return core::Error{"unknown GL backend '" + name + "': expected auto, egl or osmesa"};
}

std::string backendName(ContextBackend backend) {
  switch (backend) {
    case ContextBackend::kAuto:
      return "auto";
    case ContextBackend::kEgl:
      return "egl";
    case ContextBackend::kOsMesa:
      return "osmesa";
  }
  return "auto";
}

namespace detail {

std::vector<std::pair<int, int>> glVersionsToTry(const ContextOptions& options) {
  if (options.major > 0) return {{options.major, options.minor}};
  return {{4, 5}, {3, 3}};
}

core::Result<ContextInfo> finishContext(gl::GetProcAddress getProc, ContextBackend backend,
                                        std::string platform) {
  if (auto st = gl::loadGl(getProc); !st) return st.error();
  ContextInfo info;
  info.backend = backend;
  info.platform = std::move(platform);
  info.vendor = glString(GL_VENDOR);
  info.renderer = glString(GL_RENDERER);
  info.version = glString(GL_VERSION);
  gl::GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &info.maxRenderbufferSize);
  gl::GetIntegerv(GL_MAX_SAMPLES, &info.maxSamples);
  GLint dims[2] = {0, 0};
  gl::GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  info.maxViewport = std::min(dims[0], dims[1]);
  (void)gl::checkError("reading GL limits");
  return info;
}

}  // namespace detail

core::Result<std::unique_ptr<GlContext>> createContext(const ContextOptions& options) {
  keepFreedMemoryForNextFrame();
  switch (options.backend) {
    case ContextBackend::kEgl:
      return detail::createEglContext(options);
    case ContextBackend::kOsMesa:
      return detail::createOsMesaContext(options);
    case ContextBackend::kAuto:
      break;
  }
  auto egl = detail::createEglContext(options);
  if (egl) return egl;
  auto osmesa = detail::createOsMesaContext(options);
  if (osmesa) return osmesa;
  return core::Error{"no GL backend could make a context: " + egl.error().message + "; and " +
                     osmesa.error().message};
}

}  // namespace voxbench::render
