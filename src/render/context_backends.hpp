#pragma once
// Internal: the backends behind createContext() (context.cpp), each in its own file.
//
// Index:
//   createOsMesaContext() - osmesa_context.cpp.
//   createEglContext()    - egl_context.cpp: the EGL device platform, then surfaceless Mesa.
//   glVersionsToTry()     - (major, minor) pairs from ContextOptions, newest first.
//   finishContext()       - loads voxbench's GL functions and reads ContextInfo.
#include <memory>
#include <utility>
#include <vector>

#include "gl_api.hpp"
#include "voxbench/render/context.hpp"

namespace voxbench::render::detail {

[[nodiscard]] core::Result<std::unique_ptr<GlContext>> createOsMesaContext(const ContextOptions& options);
[[nodiscard]] core::Result<std::unique_ptr<GlContext>> createEglContext(const ContextOptions& options);

[[nodiscard]] std::vector<std::pair<int, int>> glVersionsToTry(const ContextOptions& options);

/// With the context current: loads the GL functions through `getProc` and fills the driver's
/// strings and limits into a ContextInfo of `backend` and `platform`.
[[nodiscard]] core::Result<ContextInfo> finishContext(gl::GetProcAddress getProc, ContextBackend backend,
                                                      std::string platform);

}  // namespace voxbench::render::detail
