#pragma once
// Renderer::Impl, the renderer's GL state, shared by renderer.cpp (programs, frame targets,
// boxes, paths, the ImGui overlay, readback) and map_drawing.cpp (the voxel map). Internal to
// the render module.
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
  void updateRowColors(double zMin, double zMax);
  void drawMap(const Scene& scene, const Camera& camera, const glm::mat4& viewProj,
               const glm::vec3& lightDir);
};

}  // namespace voxbench::render
