// voxbench's GL loader: one pointer per function of VOXBENCH_GL_FUNCTIONS.
#include "gl_api.hpp"

namespace voxbench::render::gl {

#define VOXBENCH_GL_DEFINE(type, name) type name = nullptr;
VOXBENCH_GL_FUNCTIONS(VOXBENCH_GL_DEFINE)
#undef VOXBENCH_GL_DEFINE

core::Status loadGl(GetProcAddress getProc) {
  std::string missing;
#define VOXBENCH_GL_LOAD(type, name)                  \
  name = reinterpret_cast<type>(getProc("gl" #name)); \
  if (name == nullptr) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  VOXBENCH_GL_FUNCTIONS(VOXBENCH_GL_LOAD)
#undef VOXBENCH_GL_LOAD
  if (!missing.empty()) return core::Error{"the GL driver lacks required functions: " + missing};
  return {};
}

std::string errorName(GLenum code) {
  switch (code) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error 0x" + std::to_string(code);
  }
}

core::Status checkError(const std::string& what) {
  GLenum first = GetError();
  if (first == GL_NO_ERROR) return {};
  for (int i = 0; i < 16 && GetError() != GL_NO_ERROR; ++i) {
  }
  return core::Error{what + " failed: " + errorName(first)};
}

}  // namespace voxbench::render::gl
