// The ImGui overlay: drawn straight onto the frame, or kept in a layer of its own between
// frames (only the panels whose drawing changed are drawn again) and blended over the scene on
// the CPU.
#include <imgui.h>

#include <algorithm>
#include <cassert>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "gl_api.hpp"
#include "renderer_impl.hpp"
#include "voxbench/render/renderer.hpp"

namespace voxbench::render {

void Renderer::drawImGui(const ImDrawData& data) {
  Impl& m = *impl_;
  assert(m.inFrame && "drawImGui() outside beginFrame()/endFrame()");
  if (data.CmdListsCount == 0) return;
  if (m.frame.keepOverlay && m.scale == 1 && !m.frame.transparent) return m.drawKeptOverlay(data);
  if (m.scale > 1) {
    // Supersampled: average the scene down, then draw the overlay at output size.
    if (!m.resolved) m.resolve();
    gl::BindFramebuffer(GL_FRAMEBUFFER, m.resolveFbo.id());
    gl::Viewport(0, 0, m.frame.width, m.frame.height);
  }
  m.drawImGuiLists(data, {0, 0, m.frame.width, m.frame.height});
}

void Renderer::Impl::drawImGuiLists(const ImDrawData& data, const Box& clip) {
  gl::Enable(GL_BLEND);
  gl::BlendEquation(GL_FUNC_ADD);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl::Disable(GL_CULL_FACE);
  gl::Disable(GL_DEPTH_TEST);
  gl::Enable(GL_SCISSOR_TEST);
  const float l = data.DisplayPos.x, r = data.DisplayPos.x + data.DisplaySize.x;
  const float t = data.DisplayPos.y, b = data.DisplayPos.y + data.DisplaySize.y;
  const glm::mat4 proj = {{2.0f / (r - l), 0, 0, 0},
                          {0, 2.0f / (t - b), 0, 0},
                          {0, 0, -1, 0},
                          {(r + l) / (l - r), (t + b) / (b - t), 0, 1}};
  ShaderProgram& p = imguiProgram;
  p.use();
  p.set("uProjection", proj);
  p.set("uTexture", 0);
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindVertexArray(imguiVao.id());
  for (int n = 0; n < data.CmdListsCount; ++n) {
    const ImDrawList* list = data.CmdLists[n];
    gl::BindBuffer(GL_ARRAY_BUFFER, imguiVbo.id());
    gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->VtxBuffer.Size) * sizeof(ImDrawVert),
                   list->VtxBuffer.Data, GL_STREAM_DRAW);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, imguiIbo.id());
    gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->IdxBuffer.Size) * sizeof(ImDrawIdx),
                   list->IdxBuffer.Data, GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback != nullptr) {
        if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
        continue;
      }
      const float x1 = std::max({cmd.ClipRect.x - l, 0.0f, static_cast<float>(clip.x0)});
      const float y1 = std::max({cmd.ClipRect.y - t, 0.0f, static_cast<float>(clip.y0)});
      const float x2 =
          std::min({cmd.ClipRect.z - l, static_cast<float>(frame.width), static_cast<float>(clip.x1)});
      const float y2 =
          std::min({cmd.ClipRect.w - t, static_cast<float>(frame.height), static_cast<float>(clip.y1)});
      if (x2 <= x1 || y2 <= y1) continue;
      gl::Scissor(static_cast<GLint>(x1), static_cast<GLint>(static_cast<float>(frame.height) - y2),
                  static_cast<GLsizei>(x2 - x1), static_cast<GLsizei>(y2 - y1));
      gl::BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(cmd.GetTexID())));
      gl::DrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                                 sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                                 reinterpret_cast<void*>(cmd.IdxOffset * sizeof(ImDrawIdx)),
                                 static_cast<GLint>(cmd.VtxOffset));
    }
  }
  gl::Disable(GL_SCISSOR_TEST);
  gl::Enable(GL_DEPTH_TEST);
  gl::BindVertexArray(0);
}

// The kept overlay: each list is compared (as bytes) with the one drawn at its place last
// time; the union of the boxes of lists that changed, came or went is cleared and drawn again
// (every list, clipped to it, so overlapping panels keep their order) and read back.
void Renderer::Impl::drawKeptOverlay(const ImDrawData& data) {
  const int w = frame.width, h = frame.height;
  const float l = data.DisplayPos.x, t = data.DisplayPos.y;
  if (!overlayFbo || overlayWidth != w || overlayHeight != h) {
    overlayFbo.reset(), overlayColor.reset();
    overlayColor = Renderbuffer::create();
    gl::BindRenderbuffer(GL_RENDERBUFFER, overlayColor.id());
    gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, w, h);
    overlayFbo = Framebuffer::create();
    gl::BindFramebuffer(GL_FRAMEBUFFER, overlayFbo.id());
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, overlayColor.id());
    overlayWidth = w, overlayHeight = h;
    overlayPixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0);
    overlayValid = false;
  }
  auto append = [](std::vector<unsigned char>& out, const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    out.insert(out.end(), c, c + n);
  };
  std::vector<OverlayList> lists(static_cast<std::size_t>(data.CmdListsCount));
  overlayBox = {};
  for (int n = 0; n < data.CmdListsCount; ++n) {
    const ImDrawList* list = data.CmdLists[n];
    OverlayList& out = lists[static_cast<std::size_t>(n)];
    append(out.bytes, list->VtxBuffer.Data,
           static_cast<std::size_t>(list->VtxBuffer.Size) * sizeof(ImDrawVert));
    append(out.bytes, list->IdxBuffer.Data,
           static_cast<std::size_t>(list->IdxBuffer.Size) * sizeof(ImDrawIdx));
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      const std::intptr_t texture = reinterpret_cast<std::intptr_t>(cmd.GetTexID());
      const std::uintptr_t callback = reinterpret_cast<std::uintptr_t>(cmd.UserCallback);
      const unsigned int counts[3] = {cmd.VtxOffset, cmd.IdxOffset, cmd.ElemCount};
      append(out.bytes, &cmd.ClipRect, sizeof cmd.ClipRect);
      append(out.bytes, &texture, sizeof texture);
      append(out.bytes, &callback, sizeof callback);
      append(out.bytes, counts, sizeof counts);
    }
    // Triangles lie within their vertices' bounds (a pixel of margin for rounding).
    float x0 = FLT_MAX, y0 = FLT_MAX, x1 = -FLT_MAX, y1 = -FLT_MAX;
    for (const ImDrawVert& v : list->VtxBuffer) {
      x0 = std::min(x0, v.pos.x), y0 = std::min(y0, v.pos.y);
      x1 = std::max(x1, v.pos.x), y1 = std::max(y1, v.pos.y);
    }
    if (list->VtxBuffer.Size > 0) {
      out.box = {std::max(0, static_cast<int>(std::floor(x0 - l)) - 1),
                 std::max(0, static_cast<int>(std::floor(y0 - t)) - 1),
                 std::min(w, static_cast<int>(std::ceil(x1 - l)) + 1),
                 std::min(h, static_cast<int>(std::ceil(y1 - t)) + 1)};
    }
    overlayBox.add(out.box);
  }
  Box dirty;
  if (!overlayValid) {
    dirty = {0, 0, w, h};
  } else {
    for (std::size_t i = 0; i < std::max(lists.size(), overlayLists.size()); ++i) {
      const bool same =
          i < lists.size() && i < overlayLists.size() && lists[i].bytes == overlayLists[i].bytes;
      if (same) continue;
      if (i < lists.size()) dirty.add(lists[i].box);
      if (i < overlayLists.size()) dirty.add(overlayLists[i].box);
    }
  }
  overlayLists = std::move(lists);
  overlayValid = true;
  overlayThisFrame = true;
  if (dirty.empty()) return;
  gl::BindFramebuffer(GL_FRAMEBUFFER, overlayFbo.id());
  gl::Viewport(0, 0, w, h);
  gl::Enable(GL_SCISSOR_TEST);
  gl::Scissor(dirty.x0, h - dirty.y1, dirty.x1 - dirty.x0, dirty.y1 - dirty.y0);
  gl::ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  drawImGuiLists(data, dirty);
  // Read the redrawn box back into overlayPixels (GL's rows run bottom-up).
  const int bw = dirty.x1 - dirty.x0, bh = dirty.y1 - dirty.y0;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh) * 4);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, overlayFbo.id());
  gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(dirty.x0, h - dirty.y1, bw, bh, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t rowBytes = static_cast<std::size_t>(bw) * 4;
  for (int y = 0; y < bh; ++y) {
    const std::uint8_t* src = rows.data() + static_cast<std::size_t>(bh - 1 - y) * rowBytes;
    std::uint8_t* dst =
        overlayPixels.data() + (static_cast<std::size_t>(dirty.y0 + y) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(dirty.x0)) *
                                   4;
    std::memcpy(dst, src, rowBytes);
  }
  gl::BindFramebuffer(GL_FRAMEBUFFER, sceneFbo.id());
  gl::Viewport(0, 0, w, h);
}

// out = overlay + scene * (1 - overlay alpha), the GL blend of drawing the overlay on the scene
// (the overlay holds colour premultiplied by its coverage), row by row over the lists' boxes.
void Renderer::Impl::compositeOverlay(Image& image) const {
  const auto w = static_cast<std::size_t>(image.width);
  std::vector<std::pair<int, int>> spans;
  for (int y = overlayBox.y0; y < overlayBox.y1; ++y) {
    spans.clear();
    for (const OverlayList& list : overlayLists) {
      if (!list.box.empty() && y >= list.box.y0 && y < list.box.y1)
        spans.emplace_back(list.box.x0, list.box.x1);
    }
    std::sort(spans.begin(), spans.end());
    const std::size_t row = static_cast<std::size_t>(y) * w;
    int done = 0;  // pixels of this row before `done` are composited
    for (auto [x0, x1] : spans) {
      x0 = std::max(x0, done);
      if (x1 <= x0) continue;
      done = x1;
      const std::uint8_t* o = overlayPixels.data() + (row + static_cast<std::size_t>(x0)) * 4;
      std::uint8_t* d = image.pixels.data() + (row + static_cast<std::size_t>(x0)) * 4;
      // Branch-free (vectorizable): x / 255 rounded is (t + (t >> 8)) >> 8 with t = x + 128,
      // exact for x < 65536; a pixel the overlay left empty (all zero) keeps the scene.
      for (int x = x0; x < x1; ++x, o += 4, d += 4) {
        const unsigned keep = 255u - o[3];
        for (int c = 0; c < 4; ++c) {
          const unsigned t = d[c] * keep + 128u;
          d[c] = static_cast<std::uint8_t>(std::min(255u, o[c] + ((t + (t >> 8)) >> 8)));
        }
      }
    }
  }
}

}  // namespace voxbench::render
