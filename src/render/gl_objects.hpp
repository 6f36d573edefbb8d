#pragma once
// Internal: move-only RAII owners of GL object names (buffers, vertex arrays, textures,
// renderbuffers, framebuffers, programs). Each deletes its name on destruction; the owning
// context must be current then. Not thread-safe.
#include <utility>

#include "gl_api.hpp"

namespace voxbench::render::detail {

/// A GL name with a deleter; `Deleter::destroy(GLuint)` frees it.
template <typename Deleter>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) noexcept : id_(id) {}
  ~GlName() { reset(); }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }

  /// The GL name (0 when empty).
  [[nodiscard]] GLuint id() const noexcept { return id_; }
  [[nodiscard]] explicit operator bool() const noexcept { return id_ != 0; }
  /// Deletes the name now.
  void reset() noexcept {
    if (id_ != 0) Deleter::destroy(id_);
    id_ = 0;
  }

  /// Creates a fresh name with the matching glGen*.
  [[nodiscard]] static GlName create() { return GlName(Deleter::make()); }

 private:
  GLuint id_ = 0;
};

struct BufferDeleter {
  static GLuint make() {
    GLuint id = 0;
    gl::GenBuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl::DeleteBuffers(1, &id); }
};
struct VertexArrayDeleter {
  static GLuint make() {
    GLuint id = 0;
    gl::GenVertexArrays(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl::DeleteVertexArrays(1, &id); }
};
struct TextureDeleter {
  static GLuint make() {
    GLuint id = 0;
    gl::GenTextures(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl::DeleteTextures(1, &id); }
};
struct RenderbufferDeleter {
  static GLuint make() {
    GLuint id = 0;
    gl::GenRenderbuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl::DeleteRenderbuffers(1, &id); }
};
struct FramebufferDeleter {
  static GLuint make() {
    GLuint id = 0;
    gl::GenFramebuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { gl::DeleteFramebuffers(1, &id); }
};
struct ProgramDeleter {
  static GLuint make() { return gl::CreateProgram(); }
  static void destroy(GLuint id) { gl::DeleteProgram(id); }
};

using Buffer = GlName<BufferDeleter>;
using VertexArray = GlName<VertexArrayDeleter>;
using Texture = GlName<TextureDeleter>;
using Renderbuffer = GlName<RenderbufferDeleter>;
using Framebuffer = GlName<FramebufferDeleter>;
using ProgramName = GlName<ProgramDeleter>;

}  // namespace voxbench::render::detail
