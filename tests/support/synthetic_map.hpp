#pragma once
// Test support: small synthetic OctoMaps with known geometry, written to a temporary folder.
#include <octomap/OcTree.h>

#include <filesystem>
#include <random>
#include <string>

namespace voxbench::testing {

/// A temporary folder removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("voxbench_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Marks every voxel centre in [lo, hi] occupied.
inline void fillBox(octomap::OcTree& tree, double x0, double y0, double z0, double x1, double y1, double z1) {
  const double r = tree.getResolution();
  for (double x = x0 + r / 2; x < x1; x += r)
    for (double y = y0 + r / 2; y < y1; y += r)
      for (double z = z0 + r / 2; z < z1; z += r)
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
}

/// A 20 x 20 m world at 0.2 m: free space from z 0 to 2 m everywhere (so the map's extent
/// covers it), and a wall across x = 0 from y = -10 to 6 (a 4 m gap at y 6..10), 2 m high.
inline octomap::OcTree wallWithGap() {
  octomap::OcTree tree(0.2);
  const double r = tree.getResolution();
  for (double x = -10 + r / 2; x < 10; x += r)
    for (double y = -10 + r / 2; y < 10; y += r)
      for (double z = r / 2; z < 2; z += r)
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), false);
  fillBox(tree, -0.2, -10, 0, 0.2, 6, 2);
  tree.updateInnerOccupancy();
  return tree;
}

/// Writes `tree` as a .bt file and returns its path.
inline std::filesystem::path writeBt(const octomap::OcTree& tree, const std::filesystem::path& path) {
  const_cast<octomap::OcTree&>(tree).writeBinary(path.string());
  return path;
}

}  // namespace voxbench::testing
