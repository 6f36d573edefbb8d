// The offscreen renderer: MSAA or 2x2-supersampled framebuffer, the programs, boxes, paths, resolve
// and readback (the map: map_drawing.cpp; the ImGui overlay: overlay_drawing.cpp).
#include "voxbench/render/renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "gl_api.hpp"
#include "renderer_impl.hpp"

namespace voxbench::render {

namespace {

constexpr std::size_t kFramebufferBudget = std::size_t{768} << 20;  // bytes of MSAA storage

// One vertex of the box cube: position and axis normal (normalized bytes).
struct CubeVertex {
  float x = 0.0f, y = 0.0f, z = 0.0f;
  std::int8_t nx = 0, ny = 0, nz = 0, pad = 0;
};

// Sets up attributes 0 (vec3 position) and 1 (normalized byte normal) of CubeVertex.
void cubeVertexLayout() {
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(CubeVertex), reinterpret_cast<void*>(0));
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 3, GL_BYTE, GL_TRUE, sizeof(CubeVertex),
                          reinterpret_cast<void*>(offsetof(CubeVertex, nx)));
}

// A unit cube [-0.5, 0.5]^3 with one quad (4 vertices) per face.
void cubeGeometry(std::vector<CubeVertex>& vertices, std::vector<std::uint32_t>& indices) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // right-handed: cross(u, v) = +axis
      const auto base = static_cast<std::uint32_t>(vertices.size());
      const std::array<std::array<float, 2>, 4> c = {
          {{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}};
      for (const auto& uv : c) {
        std::array<float, 3> p{};
        p[axis] = 0.5f * static_cast<float>(sign);
        p[u] = uv[0];
        p[v] = uv[1];
        CubeVertex vert{p[0], p[1], p[2], 0, 0, 0, 0};
        (axis == 0 ? vert.nx : axis == 1 ? vert.ny : vert.nz) = static_cast<std::int8_t>(127 * sign);
        vertices.push_back(vert);
      }
      if (sign > 0) {
        indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        indices.insert(indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
}

glm::vec4 toVec4(const Color& c) {
  return {c.r, c.g, c.b, c.a};
}

}  // namespace

core::Status Renderer::Impl::init() {
  struct Spec {
    ShaderProgram* program;
    std::vector<std::string> files;
  };
  for (int flat = 0; flat < 2; ++flat) {
    for (int edges = 0; edges < 2; ++edges) {
      std::vector<std::string> defines;
      if (flat) defines.push_back("VOXEL_FLAT_COLOR");
      if (edges) defines.push_back("VOXEL_EDGES");
      auto built = ShaderProgram::fromFiles({"voxel.vert", "voxel.frag"}, defines);
      if (!built) return built.error();
      voxelPrograms[flat][edges] = std::move(built.value());
    }
  }
  for (auto& [program, files] : std::vector<Spec>{{&boxProgram, {"box.vert", "box.frag"}},
                                                  {&lineProgram, {"line.vert", "line.geom", "line.frag"}},
                                                  {&imguiProgram, {"imgui.vert", "imgui.frag"}}}) {
    auto built = ShaderProgram::fromFiles(files);
    if (!built) return built.error();
    *program = std::move(built.value());
  }

  std::vector<CubeVertex> cubeVerts;
  std::vector<std::uint32_t> cubeIdx;
  cubeGeometry(cubeVerts, cubeIdx);
  cubeVao = VertexArray::create();
  cubeVbo = Buffer::create();
  cubeIbo = Buffer::create();
  gl::BindVertexArray(cubeVao.id());
  gl::BindBuffer(GL_ARRAY_BUFFER, cubeVbo.id());
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(cubeVerts.size() * sizeof(CubeVertex)),
                 cubeVerts.data(), GL_STATIC_DRAW);
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, cubeIbo.id());
  gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(cubeIdx.size() * 4), cubeIdx.data(),
                 GL_STATIC_DRAW);
  cubeVertexLayout();

  // The map's index pattern, shared by every draw of map quads.
  std::vector<std::uint16_t> pattern;
  pattern.reserve(kPatternQuads * 6);
  for (std::uint32_t q = 0; q < kPatternQuads; ++q) {
    for (std::uint32_t c : {0u, 1u, 2u, 0u, 2u, 3u}) pattern.push_back(static_cast<std::uint16_t>(4 * q + c));
  }
  mapVao = VertexArray::create();
  mapIbo = Buffer::create();
  gl::BindVertexArray(mapVao.id());
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, mapIbo.id());
  gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(pattern.size() * sizeof(std::uint16_t)),
                 pattern.data(), GL_STATIC_DRAW);

  lineVao = VertexArray::create();
  lineVbo = Buffer::create();
  gl::BindVertexArray(lineVao.id());
  gl::BindBuffer(GL_ARRAY_BUFFER, lineVbo.id());
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), reinterpret_cast<void*>(0));

  imguiVao = VertexArray::create();
  imguiVbo = Buffer::create();
  imguiIbo = Buffer::create();
  gl::BindVertexArray(imguiVao.id());
  gl::BindBuffer(GL_ARRAY_BUFFER, imguiVbo.id());
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, imguiIbo.id());
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  gl::EnableVertexAttribArray(2);
  gl::VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ImDrawVert),
                          reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  gl::BindVertexArray(0);
  return gl::checkError("creating the renderer's buffers");
}

core::Status Renderer::Impl::allocateTargets(int width, int height, int samples, int superscale) {
  if (width == fbWidth && height == fbHeight && samples == fbSamples && superscale == fbScale && sceneFbo)
    return {};
  sceneFbo.reset(), resolveFbo.reset(), sceneColor.reset(), sceneDepth.reset(), resolveColor.reset();
  fbWidth = fbHeight = fbSamples = fbScale = 0;
  const int sw = width * superscale, sh = height * superscale;
  const int storageSamples = samples > 1 && superscale == 1 ? samples : 0;
  sceneColor = Renderbuffer::create();
  gl::BindRenderbuffer(GL_RENDERBUFFER, sceneColor.id());
  gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, storageSamples, GL_RGBA8, sw, sh);
  sceneDepth = Renderbuffer::create();
  gl::BindRenderbuffer(GL_RENDERBUFFER, sceneDepth.id());
  gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, storageSamples, GL_DEPTH24_STENCIL8, sw, sh);
  resolveColor = Renderbuffer::create();
  gl::BindRenderbuffer(GL_RENDERBUFFER, resolveColor.id());
  gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, width, height);
  if (auto st =
          gl::checkError("allocating a " + std::to_string(sw) + "x" + std::to_string(sh) + " framebuffer");
      !st) {
    return st;
  }
  sceneFbo = Framebuffer::create();
  gl::BindFramebuffer(GL_FRAMEBUFFER, sceneFbo.id());
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, sceneColor.id());
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, sceneDepth.id());
  if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return core::Error{"the scene framebuffer is incomplete"};
  }
  resolveFbo = Framebuffer::create();
  gl::BindFramebuffer(GL_FRAMEBUFFER, resolveFbo.id());
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveColor.id());
  if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return core::Error{"the resolve framebuffer is incomplete"};
  }
  fbWidth = width, fbHeight = height, fbSamples = samples, fbScale = superscale;
  return {};
}

// MSAA resolve, or the 2x2 box filter of a supersampled frame: a linear-filtered 2:1 blit
// samples each output pixel centre exactly between four rendered pixels.
void Renderer::Impl::resolve() {
  const int w = frame.width, h = frame.height;
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, sceneFbo.id());
  gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo.id());
  gl::Disable(GL_SCISSOR_TEST);
  gl::BlitFramebuffer(0, 0, w * scale, h * scale, 0, 0, w, h, GL_COLOR_BUFFER_BIT,
                      scale > 1 ? GL_LINEAR : GL_NEAREST);
  resolved = true;
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

core::Result<std::unique_ptr<Renderer>> Renderer::create(GlContext& context) {
  auto impl = std::make_unique<Impl>();
  impl->context = &context;
  if (auto st = impl->init(); !st) return st.error();
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

const core::Aabb& Renderer::mapBounds() const noexcept {
  return impl_->mapBounds;
}
const FrameStats& Renderer::stats() const noexcept {
  return impl_->stats;
}
const ContextInfo& Renderer::contextInfo() const noexcept {
  return impl_->context->info();
}

core::Status Renderer::setFontAtlas(ImFontAtlas& atlas) {
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  atlas.GetTexDataAsRGBA32(&pixels, &w, &h);
  impl_->fontTexture = Texture::create();
  gl::BindTexture(GL_TEXTURE_2D, impl_->fontTexture.id());
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  atlas.SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(impl_->fontTexture.id())));
  impl_->overlayValid = false;  // the same texture name may now hold other glyphs
  return gl::checkError("uploading the font atlas");
}

core::Status Renderer::beginFrame(const FrameOptions& options) {
  Impl& m = *impl_;
  const ContextInfo& info = m.context->info();
  const int limit = std::min(info.maxRenderbufferSize, info.maxViewport);
  if (options.width <= 0 || options.height <= 0) {
    return core::Error{"image size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                       " is invalid: width and height must be positive"};
  }
  if (options.width > limit || options.height > limit) {
    return core::Error{"image size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                       " exceeds the GL driver's limit of " + std::to_string(limit) + " pixels per side"};
  }
  const auto pixels = static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height);
  int samples = std::max(1, options.samples);
  while (samples > 1 && pixels * static_cast<std::size_t>(samples) * 8 > kFramebufferBudget) samples /= 2;
  int superscale = 1;
  if (options.antiAliasing == AntiAliasing::kSupersample && samples == 4 && 2 * options.width <= limit &&
      2 * options.height <= limit) {
    superscale = 2;
  } else {
    samples = std::clamp(samples, 1, std::max(1, info.maxSamples));
  }
  if (auto st = m.allocateTargets(options.width, options.height, samples, superscale); !st) return st;
  m.frame = options;
  m.frame.samples = samples;
  m.scale = superscale;
  m.resolved = false;
  m.stats.samples = samples;
  m.stats.supersample = superscale;
  m.stats.gpuBytes = m.mapBytes + pixels * (static_cast<std::size_t>(samples) * 8 + 4);
  gl::BindFramebuffer(GL_FRAMEBUFFER, m.sceneFbo.id());
  gl::Viewport(0, 0, options.width * superscale, options.height * superscale);
  gl::Disable(GL_SCISSOR_TEST);
  gl::DepthMask(GL_TRUE);
  if (options.transparent) {
    gl::ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  } else {
    gl::ClearColor(options.background.r, options.background.g, options.background.b, 1.0f);
  }
  gl::ClearDepth(1.0);
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  m.inFrame = true;
  m.overlayThisFrame = false;
  return gl::checkError("starting a frame");
}

void Renderer::drawScene(const Scene& scene, const Camera& camera) {
  Impl& m = *impl_;
  assert(m.inFrame && "drawScene() outside beginFrame()/endFrame()");
  assert(!m.resolved && "drawScene() after drawImGui() in a supersampled frame");
  const float pxScale = static_cast<float>(m.scale);
  const double aspect = static_cast<double>(m.frame.width) / m.frame.height;
  const glm::mat4 viewProj = camera.projectionMatrix(aspect) * camera.viewMatrix();
  const glm::dvec3 forward = glm::normalize(camera.target - camera.eye);
  glm::dvec3 right = glm::cross(forward, camera.up);
  right = glm::length(right) > 1e-9 ? glm::normalize(right) : glm::dvec3(1, 0, 0);
  const glm::vec3 lightDir = glm::normalize(glm::vec3(-0.5 * right - 0.35 * forward + glm::dvec3(0, 0, 0.8)));

  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::DepthMask(GL_TRUE);
  gl::Enable(GL_CULL_FACE);
  gl::CullFace(GL_BACK);
  gl::Disable(GL_BLEND);

  m.stats.mapTrianglesDrawn = 0;
  if (scene.showMap && m.mapQuadCount > 0) m.drawMap(scene, camera, viewProj, lightDir);

  auto drawBoxes = [&](bool translucent) {
    ShaderProgram& p = m.boxProgram;
    p.use();
    p.set("uViewProj", viewProj);
    p.set("uLightDir", lightDir);
    p.set("uOutlinePx", std::max(1.0f, static_cast<float>(m.frame.height) / 600.0f) * pxScale);
    gl::BindVertexArray(m.cubeVao.id());
    for (const BoxInstance& box : scene.boxes) {
      if ((box.color.a < 0.999f) != translucent) continue;
      const auto r = core::rotation(box.pose);
      glm::mat4 rot(1.0f);
      glm::mat3 normal(1.0f);
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
          rot[col][row] = static_cast<float>(r[row * 3 + col]);
          normal[col][row] = rot[col][row];
        }
      }
      glm::mat4 model = glm::mat4(1.0f);
      model[3] = glm::vec4(static_cast<float>(box.pose.x), static_cast<float>(box.pose.y),
                           static_cast<float>(box.pose.z), 1.0f);
      const glm::vec3 size(static_cast<float>(box.size.x), static_cast<float>(box.size.y),
                           static_cast<float>(box.size.z));
      model = model * rot *
              glm::mat4(glm::vec4(size.x, 0, 0, 0), glm::vec4(0, size.y, 0, 0), glm::vec4(0, 0, size.z, 0),
                        glm::vec4(0, 0, 0, 1));
      p.set("uModel", model);
      gl::UniformMatrix3fv(p.uniform("uNormalMatrix"), 1, GL_FALSE, &normal[0][0]);
      p.set("uSize", size);
      p.set("uColor", toVec4(box.color));
      gl::DrawElements(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr);
    }
  };
  drawBoxes(false);

  gl::Enable(GL_BLEND);
  gl::BlendEquation(GL_FUNC_ADD);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  m.drawPaths(scene, viewProj);

  gl::DepthMask(GL_FALSE);
  gl::DepthFunc(GL_LESS);
  gl::Enable(GL_CULL_FACE);
  drawBoxes(true);
  gl::DepthMask(GL_TRUE);
  gl::BindVertexArray(0);
}

void Renderer::Impl::drawPaths(const Scene& scene, const glm::mat4& viewProj) {
  // Widths in rendered pixels (output pixels times the supersampling scale).
  const float pxScale = static_cast<float>(scale);
  const float width =
      pxScale * (scene.style.lineWidthPx > 0 ? scene.style.lineWidthPx
                                             : std::max(2.0f, static_cast<float>(frame.height) / 220.0f));
  const float halo = std::max(pxScale, width * 0.35f);
  ShaderProgram& p = lineProgram;
  p.use();
  p.set("uViewProj", viewProj);
  p.set("uViewport",
        glm::vec2(static_cast<float>(frame.width * scale), static_cast<float>(frame.height * scale)));
  gl::BindVertexArray(lineVao.id());
  gl::Disable(GL_CULL_FACE);
  std::vector<float> xyz;
  for (const PathLayer& path : scene.paths) {
    if (path.points.size() < 2) continue;
    xyz.clear();
    for (const auto& q : path.points) {
      xyz.insert(xyz.end(), {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)});
    }
    gl::BindBuffer(GL_ARRAY_BUFFER, lineVbo.id());
    gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)), xyz.data(),
                   GL_STREAM_DRAW);
    const auto count = static_cast<GLsizei>(path.points.size());
    auto pass = [&](float halfWidth, Color c, GLenum depthFunc, bool depthWrite, float bias) {
      p.set("uHalfWidth", halfWidth);
      p.set("uColor", toVec4(c));
      p.set("uDepthBias", bias);
      gl::DepthFunc(depthFunc);
      gl::DepthMask(depthWrite ? GL_TRUE : GL_FALSE);
      gl::DrawArrays(GL_LINE_STRIP, 0, count);
    };
    if (path.showOccluded) {
      Color faint = path.color;
      faint.a *= 0.3f;
      pass(width * 0.35f, faint, GL_GREATER, false, 0.0f);
    }
    // The core is biased a little further forward than its halo so it always wins the depth test.
    pass(width * 0.5f + halo, Color{1.0f, 1.0f, 1.0f, 0.9f * path.color.a}, GL_LESS, true, 4e-4f);
    pass(width * 0.5f, path.color, GL_LEQUAL, true, 4.2e-4f);
  }
  gl::DepthFunc(GL_LESS);
  gl::DepthMask(GL_TRUE);
}

void Renderer::finish() {
  gl::Finish();
}

core::Result<Image> Renderer::endFrame() {
  Impl& m = *impl_;
  assert(m.inFrame && "endFrame() without beginFrame()");
  m.inFrame = false;
  const int w = m.frame.width, h = m.frame.height;
  if (!m.resolved) m.resolve();
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, m.resolveFbo.id());
  gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  Image out(w, h);
  gl::ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  if (auto st = gl::checkError("reading the frame back"); !st) return st.error();
  // GL's rows run bottom-up: flip in place.
  const std::size_t rowBytes = static_cast<std::size_t>(w) * 4;
  std::vector<std::uint8_t> tmp(rowBytes);
  for (int y = 0; y < h / 2; ++y) {
    std::uint8_t* top = out.pixels.data() + static_cast<std::size_t>(y) * rowBytes;
    std::uint8_t* bottom = out.pixels.data() + static_cast<std::size_t>(h - 1 - y) * rowBytes;
    std::memcpy(tmp.data(), top, rowBytes);
    std::memcpy(top, bottom, rowBytes);
    std::memcpy(bottom, tmp.data(), rowBytes);
  }
  if (m.overlayThisFrame) m.compositeOverlay(out);
  if (m.frame.transparent) {
    // The framebuffer holds premultiplied colour; PNG wants straight alpha.
    for (std::size_t i = 0; i < out.pixels.size(); i += 4) {
      const int a = out.pixels[i + 3];
      if (a == 0 || a == 255) continue;
      for (int c = 0; c < 3; ++c) {
        out.pixels[i + c] = static_cast<std::uint8_t>(std::min(255, (out.pixels[i + c] * 255 + a / 2) / a));
      }
    }
  } else {
    for (std::size_t i = 3; i < out.pixels.size(); i += 4) out.pixels[i] = 255;
  }
  return out;
}

}  // namespace voxbench::render
