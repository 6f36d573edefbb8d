// `voxbench bench render --map MAP`: mesh build, draw, readback and PNG encode times, triangle
// count and memory for one map at 1920x1080 (or --width/--height).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "command.hpp"
#include "gl_option.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/render/camera.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/render/voxel_mesh.hpp"

namespace voxbench::app {
namespace {

struct BenchRenderArgs {
  std::string map;
  int width = 1920, height = 1080, frames = 5, samples = 4, lod = -1;
  std::string aa = "supersample";
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (all llvmpipe threads), ms: less sensitive to other load than
// wall time on a shared machine.
double processCpuMs() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

core::Status runBenchRender(const BenchRenderArgs& a) {
  using Clock = std::chrono::steady_clock;
  if (a.frames < 1) return core::Error{"--frames must be at least 1"};
  if (a.aa != "supersample" && a.aa != "multisample") {
    return core::Error{"--aa must be supersample or multisample (got '" + a.aa + "')"};
  }
  auto map = env::loadMap(a.map);
  if (!map) return map.error();
  auto t0 = Clock::now();
  auto fullMesh = render::buildVoxelMesh(map->tree());
  if (!fullMesh) return fullMesh.error();
  const double fullMeshMs = msSince(t0);
  const std::size_t fullTriangles = fullMesh->triangleCount();
  const core::Aabb box = fullMesh->empty() ? core::Aabb{{-1, -1, -1}, {1, 1, 1}} : fullMesh->bounds;
  const double aspect = static_cast<double>(a.width) / a.height;
  const render::OrbitView view = render::fitOrbit(box, aspect);
  const auto s = box.size();
  const render::Camera camera = render::orbitCamera(view, 0.5 * std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z));
  render::VoxelMeshOptions options;
  options.lodLevel =
      a.lod >= 0 ? a.lod
                 : render::chooseLodLevel(map->resolution(), view.distance, view.fovYDeg, 0.0, a.height);
  double meshMs = fullMeshMs;
  core::Result<render::VoxelMesh> mesh = std::move(fullMesh);
  if (options.lodLevel > 0) {
    t0 = Clock::now();
    mesh = render::buildVoxelMesh(map->tree(), options);
    if (!mesh) return mesh.error();
    meshMs = msSince(t0);
  }

  auto context = render::createContext(glContextOptions(a.gl));
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  render::Renderer& r = **renderer;
  t0 = Clock::now();
  if (auto st = r.setMap(*mesh); !st) return st;
  const double uploadMs = msSince(t0);

  render::Scene scene;
  render::FrameOptions frame{a.width, a.height, a.samples, false, {1, 1, 1, 1}};
  frame.antiAliasing =
      a.aa == "supersample" ? render::AntiAliasing::kSupersample : render::AntiAliasing::kMultisample;

  const std::filesystem::path tmp = std::filesystem::temp_directory_path() /
                                    ("voxbench-bench-render-" + std::to_string(::getpid()) + ".png");
  std::vector<double> draw, readback, encode, drawCpu, readbackCpu;
  for (int i = 0; i < a.frames + 1; ++i) {  // the first frame warms up (shader JIT, allocation)
    double c0 = processCpuMs();
    t0 = Clock::now();
    if (auto st = r.beginFrame(frame); !st) return st;
    r.drawScene(scene, camera);
    r.finish();
    const double d = msSince(t0);
    const double dc = processCpuMs() - c0;
    c0 = processCpuMs();
    t0 = Clock::now();
    auto image = r.endFrame();
    if (!image) return image.error();
    const double rb = msSince(t0);
    const double rbc = processCpuMs() - c0;
    t0 = Clock::now();
    if (auto st = render::writePng(*image, tmp); !st) return st;
    const double enc = msSince(t0);
    if (i > 0) {
      draw.push_back(d), readback.push_back(rb), encode.push_back(enc);
      drawCpu.push_back(dc), readbackCpu.push_back(rbc);
    }
  }
  std::error_code ec;
  std::filesystem::remove(tmp, ec);

  const auto& info = r.contextInfo();
  std::printf("map:              %s\n", a.map.c_str());
  std::printf("renderer:         %s (%s) via %s\n", info.renderer.c_str(), info.version.c_str(),
              info.platform.c_str());
  std::printf(
      "image:            %dx%d, %d samples per pixel (%s), %d frames (median)\n", a.width, a.height,
      r.stats().samples,
      r.stats().supersample > 1 ? "2x2 supersampled" : (r.stats().samples > 1 ? "multisampled" : "no AA"),
      a.frames);
  std::printf("full detail:      %zu triangles, mesh built in %.1f ms\n", fullTriangles, fullMeshMs);
  std::printf("level of detail:  %d (cells %.3f m, automatic: cells up to 2.5 px at the fitted distance)\n",
              mesh->lodLevel, mesh->resolution);
  std::printf("cells meshed:     %zu (exposed faces %zu, merged quads %zu)\n", mesh->cells,
              mesh->exposedFaces, mesh->quadCount());
  std::printf("triangles:        %zu (%zu chunks)\n", mesh->triangleCount(), mesh->chunks.size());
  std::printf("drawn per frame:  %zu triangles (%.0f%%; the rest face away or lie outside the view)\n",
              r.stats().mapTrianglesDrawn,
              mesh->empty() ? 0.0
                            : 100.0 * static_cast<double>(r.stats().mapTrianglesDrawn) /
                                  static_cast<double>(mesh->triangleCount()));
  std::printf("mesh build:       %.1f ms\n", meshMs);
  std::printf("mesh upload:      %.1f ms\n", uploadMs);
  std::printf("draw:             %.1f ms (cpu %.1f ms, all threads)\n", median(draw), median(drawCpu));
  std::printf("readback:         %.1f ms (cpu %.1f ms)\n", median(readback), median(readbackCpu));
  std::printf("png encode:       %.1f ms\n", median(encode));
  std::printf("frame (draw+rb):  %.1f ms\n", median(draw) + median(readback));
  std::printf("mesh memory:      %.1f MiB\n", static_cast<double>(mesh->memoryBytes()) / (1 << 20));
  std::printf("gpu memory:       %.1f MiB (mesh + framebuffers)\n",
              static_cast<double>(r.stats().gpuBytes) / (1 << 20));
  return {};
}

}  // namespace

void addBenchRenderCommand(CLI::App& bench, int& exitCode) {
  auto args = std::make_shared<BenchRenderArgs>();
  auto* cmd =
      bench.add_subcommand("render", "Time mesh building, drawing, readback and PNG encoding of a map");
  addGlOption(cmd, args->gl);
  cmd->add_option("--map", args->map, "OctoMap file (.bt or .ot)")->required();
  cmd->add_option("--width", args->width, "image width")->capture_default_str();
  cmd->add_option("--height", args->height, "image height")->capture_default_str();
  cmd->add_option("--frames", args->frames, "timed frames (after one warm-up)")->capture_default_str();
  cmd->add_option("--samples", args->samples, "samples per pixel (1 = no anti-aliasing)")
      ->capture_default_str();
  cmd->add_option("--aa", args->aa,
                  "how samples are taken: supersample (2x2, with --samples 4) | multisample")
      ->capture_default_str();
  cmd->add_option("--lod", args->lod, "level of detail (default: automatic)");
  cmd->callback([args, &exitCode] {
    if (auto st = runBenchRender(*args); !st) {
      std::fprintf(stderr, "error: bench render: %s\n", st.error().describe().c_str());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
