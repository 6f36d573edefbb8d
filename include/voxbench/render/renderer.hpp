#pragma once
// voxbench::render::Renderer: draws scenes and ImGui draw data into an offscreen image.
//
// Index:
//   AntiAliasing - how a pixel's samples are taken: GL multisampling or 2x2 supersampling.
//   FrameOptions - image size, samples per pixel, transparent background.
//   FrameStats   - what the last frame cost (triangles, GPU memory, samples).
//   Renderer     - the frame API: beginFrame -> drawScene / drawImGui -> endFrame -> Image.
//
// Usage:
//   auto ctx = render::createContext();                  // headless GL
//   auto renderer = render::Renderer::create(**ctx);      // compiles the shaders
//   (*renderer)->setMap(mesh);                            // upload once, draw many times
//   (*renderer)->beginFrame({.width = 1920, .height = 1080});
//   (*renderer)->drawScene(scene, camera);
//   (*renderer)->drawImGui(*ImGui::GetDrawData());        // optional overlay (ui::Overlay)
//   auto image = (*renderer)->endFrame();                 // resolve + read back
//
// A Renderer belongs to the context that was current at create(); that context must be current
// on the calling thread for every call. Not thread-safe.
#include <cstddef>
#include <memory>

#include "voxbench/core/error.hpp"
#include "voxbench/render/camera.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/image.hpp"
#include "voxbench/render/scene.hpp"
#include "voxbench/render/voxel_mesh.hpp"

struct ImDrawData;
struct ImFontAtlas;

namespace voxbench::render {

/// How FrameOptions::samples are taken.
enum class AntiAliasing {
  /// GL multisampling: coverage per sample, shading per pixel.
  kMultisample,
  /// Render at twice the width and height with one sample and average 2x2 blocks (box filter)
  /// when samples == 4; shading and cell edges are anti-aliased too. On llvmpipe this costs
  /// about 0.6x of 4x MSAA for large voxel meshes. Other sample counts fall back to MSAA. The
  /// ImGui overlay is then drawn on the averaged image, at output resolution.
  kSupersample,
};

/// One frame's target. Images up to the driver's renderbuffer limit (16384 on llvmpipe).
struct FrameOptions {
  int width = 1280;
  int height = 720;
  /// Samples per pixel (1 = off); lowered automatically for very large images to bound memory.
  int samples = 4;
  /// Clear to transparent instead of the scene background; the PNG gets straight alpha.
  bool transparent = false;
  /// Clear colour when not transparent and no scene sets one.
  Color background{1.0f, 1.0f, 1.0f, 1.0f};
  /// How the samples are taken (see AntiAliasing).
  AntiAliasing antiAliasing = AntiAliasing::kMultisample;
  /// Interactive frames: drawImGui() draws into an overlay layer kept between frames, redrawn
  /// only where its draw lists changed, and endFrame() blends it over the read-back scene on
  /// the CPU (premultiplied "over": within a level or two of drawing the overlay on the scene).
  /// Ignored for transparent and supersampled frames.
  bool keepOverlay = false;
};

/// Statistics of the map upload and the last frame.
struct FrameStats {
  std::size_t mapTriangles = 0;       // of the uploaded map mesh
  std::size_t mapTrianglesDrawn = 0;  // of those, drawn by the last drawScene() after skipping
                                      // chunks outside the view and faces turned away
  std::size_t gpuBytes = 0;           // buffers + framebuffers held by the renderer
  int samples = 0;                    // samples per pixel actually used
  int supersample = 1;                // rendered pixels per output pixel along each side (2 = 2x2 SSAA)
};

/// The offscreen renderer. Owns its GL objects (move-only through unique_ptr).
class Renderer {
 public:
  /// Compiles the embedded shaders; the error names the shader file and line.
  [[nodiscard]] static core::Result<std::unique_ptr<Renderer>> create(GlContext& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the map surface (replacing any previous one). The mesh may be freed afterwards.
  [[nodiscard]] core::Status setMap(const VoxelMesh& mesh);
  /// The bounds of the uploaded map (empty box at 0 when none).
  [[nodiscard]] const core::Aabb& mapBounds() const noexcept;

  /// Uploads an ImGui font atlas as a texture and stores its id in the atlas.
  [[nodiscard]] core::Status setFontAtlas(ImFontAtlas& atlas);

  /// Starts a frame: (re)allocates framebuffers and clears. Errors on sizes <= 0 or beyond
  /// the driver's limits, naming the limit.
  [[nodiscard]] core::Status beginFrame(const FrameOptions& options);
  /// Draws the map, boxes and paths of `scene` seen by `camera` (3D, depth-tested).
  void drawScene(const Scene& scene, const Camera& camera);
  /// Draws ImGui draw lists on top (2D, in pixels, top-left origin). When supersampling, the
  /// scene is averaged down first and the overlay drawn at output size, so call drawScene()
  /// before drawImGui() in such a frame (asserted).
  void drawImGui(const ImDrawData& data);
  /// Blocks until the GPU has finished all drawing (for timing).
  void finish();
  /// Resolves MSAA, reads the pixels back (top row first) and ends the frame.
  [[nodiscard]] core::Result<Image> endFrame();

  [[nodiscard]] const FrameStats& stats() const noexcept;
  [[nodiscard]] const ContextInfo& contextInfo() const noexcept;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxbench::render
