// The OSMesa backend of GlContext: a core-profile context on a 1x1 dummy buffer (all rendering
// goes into framebuffer objects).
// gl_api.hpp (glcorearb.h) must come before osmesa.h (gl.h), which would hide its 1.x typedefs.
#include "gl_api.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <algorithm>
#include <array>
#include <utility>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include "voxbench/render/context.hpp"

namespace voxbench::render {
namespace {

void* osmesaProc(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

class OsMesaContext final : public GlContext {
 public:
  explicit OsMesaContext(OSMesaContext ctx) : ctx_(ctx) {}
  ~OsMesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }

  core::Status makeCurrent() override {
    if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      return core::Error{"OSMesaMakeCurrent failed"};
    }
    return {};
  }
  void* procAddress(const char* name) const override { return osmesaProc(name); }
  const ContextInfo& info() const noexcept override { return info_; }

  void setInfo(ContextInfo info) { info_ = std::move(info); }

 private:
  OSMesaContext ctx_;
  std::array<unsigned char, 4> dummy_{};
  ContextInfo info_;
};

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

core::Result<std::unique_ptr<GlContext>> createContext(const ContextOptions& options) {
  keepFreedMemoryForNextFrame();
  std::vector<std::pair<int, int>> versions;
  if (options.major > 0) {
    versions.emplace_back(options.major, options.minor);
  } else {
    versions = {{4, 5}, {3, 3}};
  }
  OSMesaContext raw = nullptr;
  std::string tried;
  for (auto [major, minor] : versions) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           major,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           minor,
                           0};
    raw = OSMesaCreateContextAttribs(attribs, nullptr);
    tried += (tried.empty() ? "" : ", ") + std::to_string(major) + "." + std::to_string(minor);
    if (raw) break;
  }
  if (!raw) {
    return core::Error{"OSMesa could not create a core-profile GL context (tried " + tried +
                       "); is Mesa's libOSMesa (llvmpipe) installed?"};
  }
  auto ctx = std::make_unique<OsMesaContext>(raw);
  if (auto st = ctx->makeCurrent(); !st) return st.error();
  if (auto st = gl::loadGl(&osmesaProc); !st) return st.error();
  ContextInfo info;
  info.vendor = glString(GL_VENDOR);
  info.renderer = glString(GL_RENDERER);
  info.version = glString(GL_VERSION);
  gl::GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &info.maxRenderbufferSize);
  gl::GetIntegerv(GL_MAX_SAMPLES, &info.maxSamples);
  GLint dims[2] = {0, 0};
  gl::GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  info.maxViewport = std::min(dims[0], dims[1]);
  (void)gl::checkError("reading GL limits");
  ctx->setInfo(std::move(info));
  return std::unique_ptr<GlContext>(std::move(ctx));
}

}  // namespace voxbench::render
