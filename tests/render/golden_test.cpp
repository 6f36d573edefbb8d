// Golden-image snapshot tests (label gl). Regenerate with:
//   ./scripts/update-golden
// Each scene is described in tests/golden/README.md.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cstdlib>
#include <filesystem>

#include "gl_test_support.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/render/camera.hpp"
#include "voxbench/render/voxel_mesh.hpp"
#include "voxbench/ui/overlay.hpp"

namespace voxbench::render {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;

// Golden thresholds: absorb llvmpipe differences between CPUs (a few anti-aliased edge pixels),
// catch a moved box, a missing path, a wrong colour or a wrong camera.
CompareOptions goldenThresholds() {
  return {40, 0.0005, 0.5};
}

const VoxelMesh& forestMesh(double cutZ) {
  static std::map<double, VoxelMesh> meshes;
  auto it = meshes.find(cutZ);
  if (it != meshes.end()) return it->second;
  auto map = env::loadMap(VOXBENCH_ASSETS_DIR "/maps/forest_gen_forest0.bt");
  EXPECT_TRUE(map) << map.error().describe();
  VoxelMeshOptions o;
  o.cutAboveZ = cutZ;
  auto mesh = buildVoxelMesh(map->tree(), o);
  EXPECT_TRUE(mesh);
  return meshes.emplace(cutZ, std::move(mesh.value())).first->second;
}

// A synthetic map: a 4 x 4 m floor, a staircase, and a pruned 1.6 m block (depth-12 leaf).
const VoxelMesh& syntheticMesh() {
  static const VoxelMesh mesh = [] {
    octomap::OcTree tree(0.1);
    for (int x = -20; x < 20; ++x)
      for (int y = -20; y < 20; ++y) tree.updateNode(x * 0.1 + 0.05, y * 0.1 + 0.05, 0.05, true);
    for (int s = 0; s < 8; ++s)
      for (int y = -15; y < -5; ++y)
        for (int z = 1; z <= s + 1; ++z)
          tree.updateNode(-1.45 + s * 0.1, y * 0.1 + 0.05, z * 0.1 + 0.05, true);
    for (int x = 0; x < 16; ++x)
      for (int y = 0; y < 16; ++y)
        for (int z = 0; z < 16; ++z)
          tree.setNodeValue(x * 0.1 + 0.05, y * 0.1 + 0.05, 0.1 + z * 0.1 + 0.05, 2.0f);
    tree.prune();
    auto m = buildVoxelMesh(tree);
    return std::move(m.value());
  }();
  return mesh;
}

struct ForestScene {
  Scene scene;
  Camera camera;
};

// The reference forest scene: cut at 2.5 m, start and goal boxes, two planners' paths.
ForestScene forestScene() {
  ForestScene s;
  s.scene.boxes.push_back({{-3.0, -3.0, 1.0, 0.0, 0.0, 0.7}, {1.5, 0.9, 0.5}, kStartColor});
  s.scene.boxes.push_back({{3.0, 3.0, 1.0, 0.0, 0.0, 1.57}, {1.5, 0.9, 0.5}, kGoalColor});
  s.scene.paths.push_back({"RRT*", {{-3, -3, 1}, {-1, -2, 1.5}, {1, 0, 1.2}, {3, 3, 1}}, okabeIto(0), true});
  s.scene.paths.push_back({"BIT*", {{-3, -3, 1}, {-3, 1, 2}, {0, 3, 2.2}, {3, 3, 1}}, okabeIto(1), true});
  s.scene.style.lineWidthPx = 3.0f;
  const core::Aabb box = forestMesh(2.5).bounds;
  const OrbitView view = fitOrbit(box, double(kWidth) / kHeight, -70.0, 45.0, 40.0);
  s.camera = orbitCamera(view, 10.0);
  return s;
}

Image render(const VoxelMesh& mesh, const Scene& scene, const Camera& camera, bool transparent = false,
             const std::function<void(ui::Overlay&)>& overlay = {},
             AntiAliasing antiAliasing = AntiAliasing::kMultisample) {
  auto& r = *test::GlFixture::get().renderer;
  EXPECT_TRUE(r.setMap(mesh));
  FrameOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.transparent = transparent;
  o.antiAliasing = antiAliasing;
  EXPECT_TRUE(r.beginFrame(o));
  r.drawScene(scene, camera);
  if (overlay) {
    static auto ui = ui::Overlay::create(r);
    EXPECT_TRUE(ui) << ui.error().describe();
    EXPECT_TRUE((*ui)->draw(kWidth, kHeight, overlay));
  }
  auto img = r.endFrame();
  EXPECT_TRUE(img);
  return std::move(img.value());
}

// Compares with tests/golden/<name>.png, or rewrites it when VOXBENCH_UPDATE_GOLDEN=1.
void expectMatchesGolden(const Image& actual, const std::string& name) {
  const std::filesystem::path golden = std::filesystem::path(VOXBENCH_GOLDEN_DIR) / (name + ".png");
  const char* update = std::getenv("VOXBENCH_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    ASSERT_TRUE(writePng(actual, golden));
    return;
  }
  auto expected = readPng(golden);
  ASSERT_TRUE(expected) << expected.error().describe()
                        << "\n(create it with ./scripts/update-golden; see tests/golden/README.md)";
  const CompareOptions options = goldenThresholds();
  const CompareResult r = compareImages(actual, *expected, options);
  if (!r.passed) {
    const std::filesystem::path out(VOXBENCH_GOLDEN_OUT_DIR);
    std::filesystem::create_directories(out);
    (void)writePng(actual, out / (name + ".actual.png"));
    if (r.sizeMatches) (void)writePng(r.diff, out / (name + ".diff.png"));
  }
  EXPECT_TRUE(r.passed) << name << ": " << r.summary(options) << "\n  actual and diff images in "
                        << VOXBENCH_GOLDEN_OUT_DIR;
}

CompareResult compareWithReference(const Image& perturbed) {
  auto s = forestScene();
  const Image reference = render(forestMesh(2.5), s.scene, s.camera);
  const CompareResult r = compareImages(perturbed, reference, goldenThresholds());
  std::printf("  perturbed vs reference: %s\n", r.summary(goldenThresholds()).c_str());
  return r;
}

TEST(Golden, ForestOrbitWithBoxesAndPaths) {
  auto s = forestScene();
  expectMatchesGolden(render(forestMesh(2.5), s.scene, s.camera), "forest_orbit");
}

TEST(Golden, ForestTopDownWithOverlay) {
  Scene scene;
  scene.paths.push_back({"RRT*", {{-3, -3, 1}, {-1, -2, 1.5}, {1, 0, 1.2}, {3, 3, 1}}, okabeIto(0), true});
  scene.boxes.push_back({{-3.0, -3.0, 1.0, 0.0, 0.0, 0.7}, {1.5, 0.9, 0.5}, kStartColor});
  scene.boxes.push_back({{3.0, 3.0, 1.0, 0.0, 0.0, 1.57}, {1.5, 0.9, 0.5}, kGoalColor});
  const Camera cam = topDownCamera(forestMesh(1.5).bounds, double(kWidth) / kHeight);
  const Image img = render(forestMesh(1.5), scene, cam, false, [](ui::Overlay& o) {
    o.title("forest0, cut at 1.5 m");
    o.legend({{"RRT*", okabeIto(0)}, {"start", kStartColor, true}, {"goal", kGoalColor, true}},
             ui::Corner::kTopLeft);
    o.metrics({{"planner", "length"}, {{"RRT*", "9.1 m"}}}, ui::Corner::kBottomRight);
  });
  expectMatchesGolden(img, "forest_top_ui");
}

// The overlay kept between interactive frames (FrameOptions::keepOverlay) looks like the one
// drawn on the scene, after its first frame, after a panel changed, after it changed back, and
// over a scene seen from elsewhere with the overlay unchanged.
TEST(KeptOverlay, LooksLikeTheOverlayDrawnOnTheScene) {
  auto& r = *test::GlFixture::get().renderer;
  static auto ui = ui::Overlay::create(r);
  ASSERT_TRUE(ui) << ui.error().describe();
  Scene scene;
  scene.paths.push_back({"RRT*", {{-3, -3, 1}, {-1, -2, 1.5}, {1, 0, 1.2}, {3, 3, 1}}, okabeIto(0), true});
  scene.boxes.push_back({{-3.0, -3.0, 1.0, 0.0, 0.0, 0.7}, {1.5, 0.9, 0.5}, kStartColor});
  const OrbitView view = fitOrbit(forestMesh(1.5).bounds, double(kWidth) / kHeight, -70.0, 45.0, 40.0);
  auto frame = [&](bool keep, const Camera& camera, const std::string& length) {
    EXPECT_TRUE(r.setMap(forestMesh(1.5)));
    FrameOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.samples = 1;
    o.keepOverlay = keep;
    EXPECT_TRUE(r.beginFrame(o));
    r.drawScene(scene, camera);
    EXPECT_TRUE((*ui)->draw(kWidth, kHeight, [&](ui::Overlay& u) {
      u.title("forest0, cut at 1.5 m");
      u.legend({{"RRT*", okabeIto(0)}, {"start", kStartColor, true}}, ui::Corner::kTopLeft);
      u.metrics({{"planner", "length"}, {{"RRT*", length}}}, ui::Corner::kBottomRight);
    }));
    auto img = r.endFrame();
    EXPECT_TRUE(img);
    return std::move(img.value());
  };
  // Blending into the layer and then over the scene rounds twice: a level or two apart.
  const CompareOptions close{3, 0.0, 0.1};
  auto expectClose = [&](const Image& kept, const Image& direct, const char* what) {
    const CompareResult c = compareImages(kept, direct, close);
    std::printf("  kept vs drawn on the scene, %s: %s\n", what, c.summary(close).c_str());
    EXPECT_TRUE(c.passed) << what;
  };
  const Camera a = orbitCamera(view, 10.0), b = orbitCamera(view, 8.0);
  const Image first = frame(true, a, "9.1 m");
  expectClose(first, frame(false, a, "9.1 m"), "first frame");
  const Image changed = frame(true, a, "12.3 m");
  expectClose(changed, frame(false, a, "12.3 m"), "a panel changed");
  EXPECT_FALSE(compareImages(changed, first, close).passed) << "the changed panel must be redrawn";
  expectClose(frame(true, a, "9.1 m"), frame(false, a, "9.1 m"), "changed back");
  expectClose(frame(true, b, "9.1 m"), frame(false, b, "9.1 m"), "another view, the same overlay");
}

TEST(Golden, SyntheticCoarseLeavesAndRotatedBoxOnTransparent) {
  Scene scene;
  // Pitched and rolled: R = Rz(0.5) Ry(0.3) Rx(0.4); the light front face shows the heading.
  scene.boxes.push_back({{0.6, -1.2, 0.6, 0.4, 0.3, 0.5}, {1.2, 0.6, 0.4}, kStartColor});
  const OrbitView view = fitOrbit(syntheticMesh().bounds, double(kWidth) / kHeight, -50.0, 35.0, 40.0);
  const Image img = render(syntheticMesh(), scene, orbitCamera(view, 4.0), true);
  EXPECT_EQ(img.at(0, 0)[3], 0) << "background must be transparent";
  expectMatchesGolden(img, "synthetic_transparent");
}

// 2x2 supersampling takes its samples differently from 4x MSAA, so edge pixels differ a little;
// line widths, box outlines and the overlay must still match the MSAA golden closely.
TEST(Supersampling, LooksLikeTheMultisampledGolden) {
  auto s = forestScene();
  const Image img = render(forestMesh(2.5), s.scene, s.camera, false, {}, AntiAliasing::kSupersample);
  EXPECT_EQ(test::GlFixture::get().renderer->stats().supersample, 2);
  auto golden = readPng(std::filesystem::path(VOXBENCH_GOLDEN_DIR) / "forest_orbit.png");
  ASSERT_TRUE(golden);
  const CompareOptions loose{40, 0.015, 1.5};
  const CompareResult r = compareImages(img, *golden, loose);
  std::printf("  supersampled vs multisampled golden: %s\n", r.summary(loose).c_str());
  if (!r.passed || std::getenv("VOXBENCH_KEEP_SSAA")) {
    std::filesystem::create_directories(VOXBENCH_GOLDEN_OUT_DIR);
    (void)writePng(img, std::filesystem::path(VOXBENCH_GOLDEN_OUT_DIR) / "forest_orbit.supersampled.png");
    (void)writePng(r.diff,
                   std::filesystem::path(VOXBENCH_GOLDEN_OUT_DIR) / "forest_orbit.supersampled.diff.png");
  }
  EXPECT_TRUE(r.passed) << r.summary(loose);
  // Supersampled frames are deterministic and a moved box fails the golden thresholds.
  const Image again = render(forestMesh(2.5), s.scene, s.camera, false, {}, AntiAliasing::kSupersample);
  EXPECT_EQ(compareImages(again, img, goldenThresholds()).differingPixels, 0u);
  s.scene.boxes[1].pose.x -= 0.5;
  const Image moved = render(forestMesh(2.5), s.scene, s.camera, false, {}, AntiAliasing::kSupersample);
  EXPECT_FALSE(compareImages(moved, img, goldenThresholds()).passed);
}

TEST(Supersampling, KeepsATransparentBackgroundAndDrawsTheOverlayOnTop) {
  Scene scene;
  scene.boxes.push_back({{0.6, -1.2, 0.6, 0.4, 0.3, 0.5}, {1.2, 0.6, 0.4}, kStartColor});
  const OrbitView view = fitOrbit(syntheticMesh().bounds, double(kWidth) / kHeight, -50.0, 35.0, 40.0);
  const Image img = render(
      syntheticMesh(), scene, orbitCamera(view, 4.0), true, [](ui::Overlay& o) { o.title("supersampled"); },
      AntiAliasing::kSupersample);
  EXPECT_EQ(img.at(kWidth - 1, kHeight - 1)[3], 0) << "background must stay transparent";
  auto golden = readPng(std::filesystem::path(VOXBENCH_GOLDEN_DIR) / "synthetic_transparent.png");
  ASSERT_TRUE(golden);
  // The title covers the top rows; below them the picture must match the MSAA golden loosely.
  auto below = [](const Image& full, int top) {
    Image out(full.width, full.height - top);
    std::copy(full.pixels.begin() + static_cast<std::ptrdiff_t>(top) * full.width * 4, full.pixels.end(),
              out.pixels.begin());
    return out;
  };
  const CompareOptions loose{40, 0.01, 1.5};
  const CompareResult r = compareImages(below(img, 40), below(*golden, 40), loose);
  std::printf("  supersampled vs multisampled golden below the title: %s\n", r.summary(loose).c_str());
  EXPECT_TRUE(r.passed);
  const CompareResult top = compareImages(img, *golden, loose);
  if (!r.passed || std::getenv("VOXBENCH_KEEP_SSAA")) {
    std::filesystem::create_directories(VOXBENCH_GOLDEN_OUT_DIR);
    (void)writePng(img, std::filesystem::path(VOXBENCH_GOLDEN_OUT_DIR) / "synthetic.supersampled.png");
  }
  EXPECT_GT(top.differingPixels, r.differingPixels + 200) << "the overlay title must be visible";
}

TEST(GoldenSensitivity, AMovedBoxFails) {
  auto s = forestScene();
  s.scene.boxes[1].pose.x -= 0.5;
  EXPECT_FALSE(compareWithReference(render(forestMesh(2.5), s.scene, s.camera)).passed);
}

TEST(GoldenSensitivity, ARotatedBoxFails) {
  auto s = forestScene();
  s.scene.boxes[0].pose.yaw += 0.8;
  EXPECT_FALSE(compareWithReference(render(forestMesh(2.5), s.scene, s.camera)).passed);
}

TEST(GoldenSensitivity, AMissingPathFails) {
  auto s = forestScene();
  s.scene.paths.pop_back();
  EXPECT_FALSE(compareWithReference(render(forestMesh(2.5), s.scene, s.camera)).passed);
}

TEST(GoldenSensitivity, AWrongPathColourFails) {
  auto s = forestScene();
  s.scene.paths[0].color = okabeIto(2);
  EXPECT_FALSE(compareWithReference(render(forestMesh(2.5), s.scene, s.camera)).passed);
}

TEST(GoldenSensitivity, AWrongCameraFails) {
  auto s = forestScene();
  const OrbitView view = fitOrbit(forestMesh(2.5).bounds, double(kWidth) / kHeight, -65.0, 45.0, 40.0);
  EXPECT_FALSE(compareWithReference(render(forestMesh(2.5), s.scene, orbitCamera(view, 10.0))).passed);
}

TEST(GoldenSensitivity, RenderingTwiceIsIdentical) {
  auto s = forestScene();
  const CompareResult r = compareWithReference(render(forestMesh(2.5), s.scene, s.camera));
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.differingPixels, 0u);
}

}  // namespace
}  // namespace voxbench::render
