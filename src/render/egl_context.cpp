// The EGL backend of GlContext: a config-less OpenGL core context with no surface at all
// (EGL_KHR_no_config_context + EGL_KHR_surfaceless_context); rendering goes into framebuffer
// objects. The display is the EGL device platform's (EGL_EXT_platform_device) when a hardware
// device is listed, else Mesa's surfaceless platform (EGL_MESA_platform_surfaceless: llvmpipe).
#include "context_backends.hpp"
// clang-format off
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>
// clang-format on

#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace voxbench::render::detail {
namespace {

bool hasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view all(list);
  std::size_t pos = 0;
  while (pos < all.size()) {
    const std::size_t end = std::min(all.find(' ', pos), all.size());
    if (all.substr(pos, end - pos) == name) return true;
    pos = end + 1;
  }
  return false;
}

void* eglProc(const char* name) {
  return reinterpret_cast<void*>(eglGetProcAddress(name));
}

std::string eglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error 0x" + std::to_string(code);
  }
}

// eglInitialize/eglTerminate count per display in Mesa only with EGL_KHR_display_reference, so
// voxbench counts its own contexts on each display and terminates it with the last one.
std::mutex displaysMutex;
std::map<EGLDisplay, int> displayUsers;

void retainDisplay(EGLDisplay dpy) {
  std::lock_guard lock(displaysMutex);
  ++displayUsers[dpy];
}

void releaseDisplay(EGLDisplay dpy) {
  std::lock_guard lock(displaysMutex);
  if (--displayUsers[dpy] == 0) {
    displayUsers.erase(dpy);
    eglTerminate(dpy);
  }
}

class EglContext final : public GlContext {
 public:
  EglContext(EGLDisplay dpy, EGLContext ctx) : dpy_(dpy), ctx_(ctx) {}
  ~EglContext() override {
    if (eglGetCurrentContext() == ctx_) eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy_, ctx_);
    releaseDisplay(dpy_);
  }

  core::Status makeCurrent() override {
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      return core::Error{"eglMakeCurrent (surfaceless) failed: " + eglErrorName(eglGetError())};
    }
    return {};
  }
  void* procAddress(const char* name) const override { return eglProc(name); }
  const ContextInfo& info() const noexcept override { return info_; }

  void setInfo(ContextInfo info) { info_ = std::move(info); }

 private:
  EGLDisplay dpy_;
  EGLContext ctx_;
  ContextInfo info_;
};

struct OpenDisplay {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  std::string platform;
};

// An initialized display on a hardware EGL device (Mesa also lists a software device, with
// EGL_MESA_device_software, which the surfaceless platform covers), or EGL_NO_DISPLAY.
OpenDisplay openDeviceDisplay(const char* clientExtensions,
                              PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay, std::string& why) {
  if (!hasExtension(clientExtensions, "EGL_EXT_platform_device") ||
      !hasExtension(clientExtensions, "EGL_EXT_device_enumeration")) {
    why += "no EGL_EXT_platform_device; ";
    return {};
  }
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryDeviceString =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (queryDevices == nullptr || queryDeviceString == nullptr) return {};
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!queryDevices(16, devices, &count)) return {};
  for (EGLint i = 0; i < count; ++i) {
    const char* deviceExtensions = queryDeviceString(devices[i], EGL_EXTENSIONS);
    if (hasExtension(deviceExtensions, "EGL_MESA_device_software")) continue;
    EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (dpy == EGL_NO_DISPLAY) continue;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor)) continue;
    return {dpy, "egl device"};
  }
  why += std::to_string(count) + " EGL device(s), none a hardware one that initializes; ";
  return {};
}

}  // namespace

core::Result<std::unique_ptr<GlContext>> createEglContext(const ContextOptions& options) {
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (clientExtensions == nullptr || !hasExtension(clientExtensions, "EGL_EXT_platform_base")) {
    return core::Error{"EGL has no client extensions (EGL_EXT_platform_base); is libegl-mesa0 installed?"};
  }
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) return core::Error{"EGL lacks eglGetPlatformDisplayEXT"};

  std::string why;
  OpenDisplay display = openDeviceDisplay(clientExtensions, getPlatformDisplay, why);
  if (display.dpy == EGL_NO_DISPLAY) {
    if (!hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
      return core::Error{"EGL: " + why + "and no EGL_MESA_platform_surfaceless (is libegl-mesa0 installed?)"};
    }
    EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
      return core::Error{"EGL: " + why +
                         "and the surfaceless display did not initialize: " + eglErrorName(eglGetError())};
    }
    display = {dpy, "egl surfaceless"};
  }
  retainDisplay(display.dpy);
  auto fail = [&](const std::string& message) -> core::Error {
    releaseDisplay(display.dpy);
    return core::Error{"EGL (" + display.platform + "): " + message};
  };

  const char* displayExtensions = eglQueryString(display.dpy, EGL_EXTENSIONS);
  if (!hasExtension(displayExtensions, "EGL_KHR_no_config_context") &&
      !hasExtension(displayExtensions, "EGL_MESA_configless_context")) {
    return fail("the display has no config-less contexts (EGL_KHR_no_config_context)");
  }
  if (!hasExtension(displayExtensions, "EGL_KHR_surfaceless_context")) {
    return fail("the display has no EGL_KHR_surfaceless_context");
  }
  if (!eglBindAPI(EGL_OPENGL_API))
    return fail("eglBindAPI(EGL_OPENGL_API) failed: " + eglErrorName(eglGetError()));

  EGLContext raw = EGL_NO_CONTEXT;
  std::string tried;
  for (auto [major, minor] : glVersionsToTry(options)) {
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              major,
                              EGL_CONTEXT_MINOR_VERSION,
                              minor,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    raw = eglCreateContext(display.dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    tried += (tried.empty() ? "" : ", ") + std::to_string(major) + "." + std::to_string(minor);
    if (raw != EGL_NO_CONTEXT) break;
  }
  if (raw == EGL_NO_CONTEXT) {
    return fail("could not create a core-profile GL context (tried " + tried +
                "): " + eglErrorName(eglGetError()));
  }
  auto ctx = std::make_unique<EglContext>(display.dpy, raw);  // releases the display from now on
  if (auto st = ctx->makeCurrent(); !st) return st.error();
  auto info = finishContext(&eglProc, ContextBackend::kEgl, display.platform);
  if (!info) return info.error();
  ctx->setInfo(std::move(info.value()));
  return std::unique_ptr<GlContext>(std::move(ctx));
}

}  // namespace voxbench::render::detail
