// The OSMesa backend of GlContext: a core-profile context on a 1x1 dummy buffer (all rendering
// goes into framebuffer objects).
// gl_api.hpp (glcorearb.h) must come before osmesa.h (gl.h), which would hide its 1.x typedefs.
#include "context_backends.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <array>
#include <string>

namespace voxbench::render::detail {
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

}  // namespace

core::Result<std::unique_ptr<GlContext>> createOsMesaContext(const ContextOptions& options) {
  OSMesaContext raw = nullptr;
  std::string tried;
  for (auto [major, minor] : glVersionsToTry(options)) {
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
  auto info = finishContext(&osmesaProc, ContextBackend::kOsMesa, "osmesa");
  if (!info) return info.error();
  ctx->setInfo(std::move(info.value()));
  return std::unique_ptr<GlContext>(std::move(ctx));
}

}  // namespace voxbench::render::detail
