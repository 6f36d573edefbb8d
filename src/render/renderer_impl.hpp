#pragma once
// Renderer::Impl, the renderer's GL state, shared by renderer.cpp (programs, frame targets,
// boxes, paths, the ImGui overlay, readback) and map_drawing.cpp (the voxel map). Internal to
// the render module.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "gl_objects.hpp"
#include "shader_program.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/render/voxel_mesh.hpp"

namespace voxbench::render {

using detail::Buffer;
using detail::Framebuffer;
using detail::Renderbuffer;
using detail::ShaderProgram;
using detail::Texture;
using detail::VertexArray;

// Quads per draw of the shared index pattern (4 q + {0, 1, 2, 0, 2, 3}, 16-bit): a longer run of
// quads is drawn in pieces of at most this many, each with its own base vertex.
constexpr std::uint32_t kPatternQuads = 16384;

struct Renderer::Impl {
  GlContext* context = nullptr;
  // voxelPrograms[flat colour][cell edges]: the variants of voxel.vert/voxel.frag.
  std::array<std::array<ShaderProgram, 2>, 2> voxelPrograms;
  ShaderProgram boxProgram, lineProgram, imguiProgram;

  // The map: quads in a buffer texture (pulled by the vertex shader), an attribute-less VAO
  // with the shared index pattern, and each chunk's bounds and per-direction quad ranges.
  VertexArray mapVao;
  Buffer mapQuads, mapIbo;
  Texture mapQuadTexture;
  // Side faces' colour per cell row (voxel.frag): viridis at each row's centre height, for the
  // rows rowBase .. rowBase + rowCount - 1 of the map (world z / resolution, floored), rebuilt
  // when the map, its level of detail or the colour range changes.
  Buffer rowColors;
  Texture rowColorTexture;
  std::array<double, 5> rowKey{};  // resolution, map's z bounds, colour range
  int rowBase = 0, rowCount = 0;
  std::vector<VoxelChunk> mapChunks;
  std::size_t mapQuadCount = 0;
  core::Aabb mapBounds{};
  double mapResolution = 0.1;
  int mapOrigin = 0;
  std::size_t mapBytes = 0;
  // Per-frame scratch (kept to avoid reallocating): visible chunks, their sort keys and
  // whether they need the cell-edge shader, and one multi-draw list per shader variant.
  struct DrawList {
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;
    std::vector<GLint> baseVertices;
    void clear() { counts.clear(), offsets.clear(), baseVertices.clear(); }
  };
  std::vector<std::uint32_t> visibleChunks;
  std::vector<double> chunkKeys;
  std::vector<bool> chunkEdges;
  std::array<DrawList, 2> drawLists;

  VertexArray cubeVao;
  Buffer cubeVbo, cubeIbo;

  VertexArray lineVao;
  Buffer lineVbo;

  VertexArray imguiVao;
  Buffer imguiVbo, imguiIbo;
  Texture fontTexture;

  // The kept overlay (FrameOptions::keepOverlay): its own framebuffer, the draw lists it
  // holds (each as bytes: vertices, indices, commands) with their pixel boxes, and its pixels
  // read back (premultiplied RGBA, top row first).
  struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1), top-left origin
    [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
    void add(const Box& b) {
      if (b.empty()) return;
      if (empty()) {
        *this = b;
        return;
      }
      x0 = std::min(x0, b.x0), y0 = std::min(y0, b.y0), x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1);
    }
  };
  struct OverlayList {
    std::vector<unsigned char> bytes;
    Box box;
  };
  Framebuffer overlayFbo;
  Renderbuffer overlayColor;
  int overlayWidth = 0, overlayHeight = 0;
  bool overlayValid = false;  // overlayLists are what overlayFbo and overlayPixels hold
  std::vector<OverlayList> overlayLists;
  std::vector<std::uint8_t> overlayPixels;
  Box overlayBox;  // of every list drawn this frame
  bool overlayThisFrame = false;

  // The scene is drawn into sceneFbo: multisampled at the output size, or single-sampled at
  // `scale` times the output size; resolve() averages it into resolveFbo (output size).
  Framebuffer sceneFbo, resolveFbo;
  Renderbuffer sceneColor, sceneDepth, resolveColor;
  int fbWidth = 0, fbHeight = 0, fbSamples = 0, fbScale = 0;

  FrameOptions frame;
  int scale = 1;  // rendered pixels per output pixel along each side
  bool inFrame = false;
  bool resolved = false;  // sceneFbo has been averaged into resolveFbo this frame
  FrameStats stats;

  core::Status init();
  core::Status allocateTargets(int width, int height, int samples, int scale);
  void resolve();
  void drawPaths(const Scene& scene, const glm::mat4& viewProj);
  // Draws ImGui's lists into the bound framebuffer (frame.width x frame.height), clipped to
  // `clip` as well as each command's rectangle.
  void drawImGuiLists(const ImDrawData& data, const Box& clip);
  void drawKeptOverlay(const ImDrawData& data);
  void compositeOverlay(Image& image) const;
  void updateRowColors(double zMin, double zMax);
  void drawMap(const Scene& scene, const Camera& camera, const glm::mat4& viewProj,
               const glm::vec3& lightDir);
};

}  // namespace voxbench::render
