#pragma once
// Internal: voxbench's own loader of the OpenGL entry points the renderer uses.
//
// Index:
//   VOXBENCH_GL_FUNCTIONS - the X-macro list of (PFN type, name) of every GL function used.
//   gl::Name              - one function pointer per entry, e.g. gl::Clear, gl::GenBuffers.
//   loadGl()              - fills the pointers through a context's getProcAddress.
//
// The pointers are process-wide (GL entry points are the same for every context of one
// driver); loadGl() is called by each context on creation and is not thread-safe.
#include <GL/glcorearb.h>

#include <string>

#include "voxbench/core/error.hpp"

// clang-format off
#define VOXBENCH_GL_FUNCTIONS(X)                                              \
  X(PFNGLGETSTRINGPROC, GetString)                                            \
  X(PFNGLGETERRORPROC, GetError)                                              \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                        \
  X(PFNGLCLEARPROC, Clear)                                                    \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                          \
  X(PFNGLCLEARDEPTHPROC, ClearDepth)                                          \
  X(PFNGLVIEWPORTPROC, Viewport)                                              \
  X(PFNGLSCISSORPROC, Scissor)                                                \
  X(PFNGLENABLEPROC, Enable)                                                  \
  X(PFNGLDISABLEPROC, Disable)                                                \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                            \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation)                                    \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                            \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                            \
  X(PFNGLCULLFACEPROC, CullFace)                                              \
  X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                                    \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                        \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                          \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                          \
  X(PFNGLFINISHPROC, Finish)                                                  \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                          \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                                      \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex)                  \
  X(PFNGLMULTIDRAWELEMENTSBASEVERTEXPROC, MultiDrawElementsBaseVertex)        \
  X(PFNGLTEXBUFFERPROC, TexBuffer)                                            \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                          \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                    \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                          \
  X(PFNGLBUFFERDATAPROC, BufferData)                                          \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                          \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                        \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                        \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                  \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                        \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                          \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                    \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                    \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                          \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                  \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                                \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                              \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                        \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                              \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample)  \
  X(PFNGLCREATESHADERPROC, CreateShader)                                      \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                      \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                    \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                        \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                              \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                      \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                    \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                      \
  X(PFNGLDETACHSHADERPROC, DetachShader)                                      \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                        \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                      \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                            \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                    \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                          \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                          \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                            \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                            \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                            \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                            \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                            \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                          \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                            \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)
// clang-format on

namespace voxbench::render::gl {

#define VOXBENCH_GL_DECLARE(type, name) extern type name;
VOXBENCH_GL_FUNCTIONS(VOXBENCH_GL_DECLARE)
#undef VOXBENCH_GL_DECLARE

/// A driver's lookup of a GL function by its full name ("glClear"); may return null.
using GetProcAddress = void* (*)(const char* name);

/// Loads every function of VOXBENCH_GL_FUNCTIONS; the error lists the ones the driver lacks.
[[nodiscard]] core::Status loadGl(GetProcAddress getProc);

/// "GL_INVALID_ENUM" etc. for a glGetError() code.
[[nodiscard]] std::string errorName(GLenum code);

/// Returns an error naming `what` when glGetError() reports one (drains all pending errors).
[[nodiscard]] core::Status checkError(const std::string& what);

}  // namespace voxbench::render::gl
