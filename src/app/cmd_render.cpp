// `voxbench render`: a quick picture of a map, a start/goal box and paths, without a results
// database. `voxbench bench render` (cmd_bench_render.cpp) times the same pipeline.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <tuple>

#include "command.hpp"
#include "gl_option.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/render/camera.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/render/voxel_mesh.hpp"
#include "voxbench/ui/overlay.hpp"

namespace voxbench::app {
namespace {

constexpr int kMaxImageSide = 16384;

// "3", "3 or 4", "3, 4 or 6": the counts an error message says were expected.
std::string countsText(std::initializer_list<std::size_t> counts) {
  std::string text;
  std::size_t k = 0;
  for (const std::size_t c : counts) {
    if (k > 0) text += k + 1 == counts.size() ? " or " : ", ";
    text += std::to_string(c);
    ++k;
  }
  return text;
}

// Splits "a,b,c" into finite numbers, as many as one of `counts`; errors name the option and,
// when given, the `form` expected.
core::Result<std::vector<double>> parseNumbers(const std::string& text, const std::string& option,
                                               std::initializer_list<std::size_t> counts,
                                               const std::string& form = {}) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      return core::Error{option + ": '" + item + "' is not a number (in '" + text + "')"};
    }
    if (!std::isfinite(v.back())) return core::Error{option + ": '" + item + "' is not finite"};
  }
  if (std::find(counts.begin(), counts.end(), v.size()) == counts.end()) {
    return core::Error{option + ": expected " + countsText(counts) + " comma-separated numbers" +
                       (form.empty() ? std::string() : " (" + form + ")") + ", got '" + text + "'"};
  }
  return v;
}

core::Result<core::Vec3> parseVec3(const std::string& text, const std::string& option) {
  auto v = parseNumbers(text, option, {3});
  if (!v) return v.error();
  return core::Vec3{(*v)[0], (*v)[1], (*v)[2]};
}

constexpr const char* kPoseForm = "x,y,z[,yaw[,roll,pitch]], angles in radians";

// x,y,z[,yaw[,roll,pitch]]: yaw first, so the older x,y,z,yaw form keeps its meaning.
core::Pose poseOf(const std::vector<double>& v) {
  core::Pose p;
  p.x = v[0], p.y = v[1], p.z = v[2];
  if (v.size() > 3) p.yaw = v[3];
  if (v.size() > 5) p.roll = v[4], p.pitch = v[5];
  return p;
}

core::Result<core::Pose> parsePose(const std::string& text, const std::string& option) {
  auto v = parseNumbers(text, option, {3, 4, 6}, kPoseForm);
  if (!v) return v.error();
  return poseOf(*v);
}

// A path file's points and, when its lines carry x,y,z,yaw,roll,pitch, its poses.
struct PathFile {
  std::vector<core::Vec3> points;
  std::vector<core::Pose> poses;  // empty for x,y,z[,yaw] lines
};

// Reads "x,y,z[,yaw]" or "x,y,z,yaw,roll,pitch" lines (the first data line decides which, for
// the whole file); blank lines, '#' comments and a non-numeric header line are skipped.
core::Result<PathFile> readPathCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return core::Error{"cannot open path file " + path + ": " + std::strerror(errno)};
  PathFile file;
  std::string line;
  int lineNo = 0, firstLine = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (lineNo == 1 && (std::isalpha(static_cast<unsigned char>(line[first])) != 0)) continue;  // header
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = path + ":" + std::to_string(lineNo);
    auto v =
        firstLine == 0 ? parseNumbers(line, where, {3, 4, 6}, "x,y,z[,yaw] or x,y,z,yaw,roll,pitch")
        : file.poses.empty()
            ? parseNumbers(line, where, {3, 4}, "x,y,z[,yaw], as line " + std::to_string(firstLine))
            : parseNumbers(line, where, {6}, "x,y,z,yaw,roll,pitch, as line " + std::to_string(firstLine));
    if (!v) return v.error();
    if (firstLine == 0) firstLine = lineNo;
    file.points.push_back({(*v)[0], (*v)[1], (*v)[2]});
    if (v->size() == 6) file.poses.push_back(poseOf(*v));
  }
  if (file.points.size() < 2) return core::Error{"path file " + path + " has fewer than 2 points"};
  return file;
}

// Fails early (before any rendering) when the PNG could not be written.
core::Status checkOutputPath(const std::string& out) {
  const std::filesystem::path p(out);
  if (p.filename().empty()) return core::Error{"--out " + out + " names a directory, not a file"};
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return core::Error{"cannot write " + out + ": no directory " + dir.string()};
  if (::access(dir.c_str(), W_OK) != 0)
    return core::Error{"cannot write " + out + ": " + std::strerror(errno)};
  if (std::filesystem::is_directory(p, ec)) return core::Error{"--out " + out + " is a directory"};
  return {};
}

std::string formatVec(const glm::dvec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f, %.2f, %.2f", v.x, v.y, v.z);
  return buf;
}

struct RenderArgs {
  std::string map, out, title;
  int width = 1280, height = 720, samples = 4;
  std::string camera = "fit", fitTo = "auto";
  double yaw = -60.0, pitch = 35.0, fov = 40.0, distance = NAN;
  std::string target, start, goal, box = "1.5,1.5,0.5";
  double cutZ = NAN, boxStep = 0.0;
  int lod = -1;
  std::vector<std::string> paths, labels;
  bool noUi = false, transparent = false;
  std::string aa = "supersample";
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

double pathLength(const std::vector<core::Vec3>& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    len += std::sqrt((p[i].x - p[i - 1].x) * (p[i].x - p[i - 1].x) +
                     (p[i].y - p[i - 1].y) * (p[i].y - p[i - 1].y) +
                     (p[i].z - p[i - 1].z) * (p[i].z - p[i - 1].z));
  }
  return len;
}

core::Status runRender(const RenderArgs& a) {
  if (a.width <= 0 || a.height <= 0 || a.width > kMaxImageSide || a.height > kMaxImageSide) {
    return core::Error{"image size " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                       " is invalid: each side must be 1.." + std::to_string(kMaxImageSide)};
  }
  if (auto st = checkOutputPath(a.out); !st) return st;
  if (a.labels.size() > a.paths.size()) return core::Error{"more --label options than --path options"};
  if (a.aa != "supersample" && a.aa != "multisample") {
    return core::Error{"--aa must be supersample or multisample (got '" + a.aa + "')"};
  }

  auto map = env::loadMap(a.map);
  if (!map) return map.error();

  render::Scene scene;
  core::BoxSize boxSize;
  if (auto b = parseVec3(a.box, "--box"); !b) {
    return b.error();
  } else {
    boxSize = {b->x, b->y, b->z};
    if (!(boxSize.x > 0 && boxSize.y > 0 && boxSize.z > 0))
      return core::Error{"--box: extents must be positive"};
  }
  std::vector<core::Vec3> problemPoints, pathPoints;
  for (const auto& [text, color, name] : {std::tuple{a.start, render::kStartColor, "--start"},
                                          std::tuple{a.goal, render::kGoalColor, "--goal"}}) {
    if (text.empty()) continue;
    auto pose = parsePose(text, name);
    if (!pose) return pose.error();
    scene.boxes.push_back({*pose, boxSize, color});
    problemPoints.push_back({pose->x, pose->y, pose->z});
  }
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    auto pts = readPathCsv(a.paths[i]);
    if (!pts) return pts.error();
    render::PathLayer layer;
    layer.label = i < a.labels.size() ? a.labels[i] : std::filesystem::path(a.paths[i]).stem().string();
    layer.points = std::move(pts->points);
    layer.color = render::okabeIto(i);
    pathPoints.insert(pathPoints.end(), layer.points.begin(), layer.points.end());
    if (a.boxStep > 0) {
      render::Color ghost = layer.color;
      ghost.a = 0.35f;
      auto boxes = pts->poses.empty() ? render::boxesAlongPath(layer.points, boxSize, ghost, a.boxStep)
                                      : render::boxesAlongPath(pts->poses, boxSize, ghost, a.boxStep);
      scene.boxes.insert(scene.boxes.end(), boxes.begin(), boxes.end());
    }
    scene.paths.push_back(std::move(layer));
  }

  const core::Aabb mapBox = render::occupiedBounds(map->tree(), std::isnan(a.cutZ) ? INFINITY : a.cutZ);
  const bool mapEmpty = !(mapBox.min.x <= mapBox.max.x);
  if (mapEmpty && scene.boxes.empty() && scene.paths.empty()) {
    return core::Error{"nothing to draw: " + a.map + " has no occupied voxels" +
                       (std::isnan(a.cutZ) ? std::string() : " below --cut-z")};
  }

  const double aspect = static_cast<double>(a.width) / a.height;
  const double boxPad =
      0.5 * std::sqrt(boxSize.x * boxSize.x + boxSize.y * boxSize.y + boxSize.z * boxSize.z);
  core::Aabb sceneBox = mapEmpty ? render::boundsOfPoints(problemPoints, boxPad) : mapBox;
  if (!problemPoints.empty())
    sceneBox = render::merge(sceneBox, render::boundsOfPoints(problemPoints, boxPad));
  if (!pathPoints.empty()) sceneBox = render::merge(sceneBox, render::boundsOfPoints(pathPoints, boxPad));
  core::Aabb fitBox = sceneBox;
  std::string fitTo = a.fitTo;
  if (fitTo == "auto") fitTo = !pathPoints.empty() || !problemPoints.empty() ? "problem" : "map";
  if (fitTo == "map" && !mapEmpty) {
    fitBox = mapBox;
  } else if (fitTo == "problem" || fitTo == "paths") {
    std::vector<core::Vec3> pts = fitTo == "paths" ? pathPoints : problemPoints;
    if (fitTo == "problem") pts.insert(pts.end(), pathPoints.begin(), pathPoints.end());
    if (pts.empty()) return core::Error{"--fit-to " + fitTo + ": no start/goal or paths given"};
    fitBox = render::boundsOfPoints(pts, std::max(2.0 * boxPad, 1.0));
  } else if (fitTo != "map") {
    return core::Error{"--fit-to must be map, problem, paths or auto (got '" + a.fitTo + "')"};
  }

  render::Framing framing;
  framing.fit = fitBox;
  framing.scene = sceneBox;
  framing.aspect = aspect;
  core::Vec3 target{};
  if (a.camera == "top") {
    framing.mode = render::Framing::Mode::kTop;
  } else if (a.camera == "orbit" || a.camera == "fit") {
    framing.yawDeg = a.yaw;
    framing.pitchDeg = a.pitch;
    framing.fovYDeg = a.fov;
    if (!a.target.empty()) {
      auto t = parseVec3(a.target, "--target");
      if (!t) return t.error();
      target = *t;
      framing.target = &target;
    }
    if (!std::isnan(a.distance)) {
      if (!(a.distance > 0)) return core::Error{"--distance must be positive"};
      framing.distance = a.distance;
    }
  } else {
    return core::Error{"--camera must be orbit, top or fit (got '" + a.camera + "')"};
  }
  const render::Camera camera = render::frameCamera(framing);
  if (map->occupiedAt({camera.eye.x, camera.eye.y, camera.eye.z}) &&
      (std::isnan(a.cutZ) || camera.eye.z <= a.cutZ)) {
    return core::Error{"the camera eye (" + formatVec(camera.eye) +
                       ") is inside an occupied voxel; change --distance, --pitch or --target"};
  }
  if (auto st = render::checkCamera(camera, sceneBox, aspect); !st) return st;

  render::VoxelMeshOptions meshOptions;
  if (!std::isnan(a.cutZ)) meshOptions.cutAboveZ = a.cutZ;
  meshOptions.lodLevel =
      a.lod >= 0 ? a.lod
                 : render::chooseLodLevel(
                       map->resolution(), glm::length(camera.target - camera.eye),
                       camera.projection == render::Projection::kPerspective ? camera.fovYDeg : 0.0,
                       camera.orthoHeight, a.height);
  auto mesh = render::buildVoxelMesh(map->tree(), meshOptions);
  if (!mesh) return mesh.error();

  auto context = render::createContext(glContextOptions(a.gl));
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  render::Renderer& r = **renderer;
  if (auto st = r.setMap(*mesh); !st) return st;

  std::unique_ptr<ui::Overlay> overlay;
  if (!a.noUi) {
    auto o = ui::Overlay::create(r);
    if (!o) return o.error();
    overlay = std::move(o.value());
  }
  render::FrameOptions frame;
  frame.width = a.width;
  frame.height = a.height;
  frame.samples = a.samples;
  frame.transparent = a.transparent;
  frame.antiAliasing =
      a.aa == "supersample" ? render::AntiAliasing::kSupersample : render::AntiAliasing::kMultisample;
  if (auto st = r.beginFrame(frame); !st) return st;
  r.drawScene(scene, camera);
  if (overlay) {
    std::vector<ui::LegendEntry> legend;
    for (const auto& p : scene.paths) legend.push_back({p.label, p.color});
    if (!a.start.empty()) legend.push_back({"start", render::kStartColor, true});
    if (!a.goal.empty()) legend.push_back({"goal", render::kGoalColor, true});
    ui::MetricsTable table{{"path", "length [m]", "waypoints"}, {}};
    for (const auto& p : scene.paths) {
      char len[32];
      std::snprintf(len, sizeof len, "%.2f", pathLength(p.points));
      table.rows.push_back({p.label, len, std::to_string(p.points.size())});
    }
    auto st = overlay->draw(a.width, a.height, [&](ui::Overlay& o) {
      if (!a.title.empty()) o.title(a.title);
      o.legend(legend);
      if (!table.rows.empty()) o.metrics(table);
    });
    if (!st) return st;
  }
  auto image = r.endFrame();
  if (!image) return image.error();
  return render::writePng(*image, a.out);
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Render a map, start/goal boxes and paths to a PNG (headless)");
  addGlOption(cmd, args->gl);
  cmd->add_option("--map", args->map, "OctoMap file (.bt or .ot)")->required();
  cmd->add_option("--out", args->out, "output PNG file")->required();
  cmd->add_option("--width", args->width, "image width in pixels (1..16384)")->capture_default_str();
  cmd->add_option("--height", args->height, "image height in pixels (1..16384)")->capture_default_str();
  cmd->add_option("--samples", args->samples, "samples per pixel (1 = no anti-aliasing)")
      ->capture_default_str();
  cmd->add_option("--aa", args->aa,
                  "how samples are taken: supersample (2x2, with --samples 4) | multisample")
      ->capture_default_str();
  cmd->add_option("--camera", args->camera, "orbit | top | fit")->capture_default_str();
  cmd->add_option("--fit-to", args->fitTo, "what fit/top frame: map | problem | paths | auto")
      ->capture_default_str();
  // A finite number: CLI::Range lets NaN through (every comparison with it is false).
  const CLI::Validator finite(
      [](std::string& v) {
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        return end != v.c_str() && *end == '\0' && std::isfinite(d) ? std::string()
                                                                    : "expected a finite number";
      },
      "FINITE");
  cmd->add_option("--yaw", args->yaw, "orbit azimuth of the eye, degrees from +x")
      ->capture_default_str()
      ->check(finite);
  cmd->add_option("--pitch", args->pitch, "orbit elevation, degrees (positive looks down)")
      ->capture_default_str()
      ->check(finite);
  cmd->add_option("--distance", args->distance, "orbit distance in metres (default: fitted)");
  cmd->add_option("--target", args->target, "orbit target x,y,z (default: fitted centre)");
  cmd->add_option("--fov", args->fov, "vertical field of view, degrees (1 to 170)")
      ->capture_default_str()
      ->check(finite & CLI::Range(1.0, 170.0));
  cmd->add_option("--cut-z", args->cutZ, "hide voxels above this height (m)");
  cmd->add_option("--lod", args->lod,
                  "level of detail: 0 = finest cells, L = cells 2^L larger; default: automatic (cells up to "
                  "2.5 px at the target)")
      ->check(CLI::Range(0, 15));
  cmd->add_option("--path", args->paths,
                  "path CSV, per line x,y,z[,yaw] or x,y,z,yaw,roll,pitch (radians: --box-step boxes "
                  "then take these poses, else the path's heading and slope); repeatable");
  cmd->add_option("--label", args->labels, "legend label of the matching --path; repeatable");
  cmd->add_option("--start", args->start, "start pose x,y,z[,yaw[,roll,pitch]] (radians)");
  cmd->add_option("--goal", args->goal, "goal pose x,y,z[,yaw[,roll,pitch]] (radians)");
  cmd->add_option("--box", args->box, "robot box extents X,Y,Z (m)")->capture_default_str();
  cmd->add_option("--box-step", args->boxStep, "also draw translucent boxes every STEP m along paths");
  cmd->add_option("--title", args->title, "title drawn at the top");
  cmd->add_flag("--no-ui", args->noUi, "no title, legend or metrics overlay");
  cmd->add_flag("--transparent", args->transparent, "transparent background");
  cmd->callback([args, &exitCode] {
    if (auto st = runRender(*args); !st) {
      std::fprintf(stderr, "error: render: %s\n", st.error().describe().c_str());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
  addBenchRenderCommand(*benchCommand(app), exitCode);
}

}  // namespace voxbench::app
