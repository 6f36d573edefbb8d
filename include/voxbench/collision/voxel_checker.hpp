#pragma once
// voxbench::collision::VoxelChecker: the fast checker. It answers what FclChecker answers for the
// same map, box and pose, from its own compact structures of the map's occupied cells. How a query
// works, and what each structure is: docs/collision.md.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "voxbench/collision/checker.hpp"

namespace voxbench::collision {

/// True when this CPU runs the query's code for x86-64-v3 (AVX2, BMI2: VoxelStrategy::code).
[[nodiscard]] bool x86v3Available() noexcept;

/// How yaw-only poses are decided after the rotation-free tests (docs/collision.md, "Strategy").
enum class YawOnlyPath : std::uint8_t {
  kWalk,       // the inscribed shapes moved within the box, then the fallback (VoxelStrategy::fallback)
  kSweep,      // the upright row sweep (needs the dense bitmap; else kWalk)
  kFlatSweep,  // its flat form (a map no higher than two bricks; else kSweep)
};

/// How other (rotated) poses are decided after the rotation-free tests.
enum class RotatedPath : std::uint8_t {
  kWalk,       // the inscribed shapes moved within the box, then the fallback
  kSweep,      // the rotated row sweep (needs the dense bitmap; else kWalk)
  kFlatSweep,  // the flat sweep (a map no higher than two bricks; else kSweep)
};

/// What decides where no sweep does.
enum class Fallback : std::uint8_t {
  kWalk,     // the probes (where they pay) and the tree walk
  kColumns,  // the occupied cells by column (a map with cells; else kWalk)
};

/// Whether yaw-only poses ask the upright hit maps before their path.
enum class UprightMaps : std::uint8_t {
  kAsked,
  kSkipped,  // only where yaw-only poses take a sweep or the columns (VoxelStrategy::valid())
};

/// The instruction set the query's code was compiled for.
enum class Code : std::uint8_t {
  kX86V3,     // x86-64-v3 where the CPU has it (x86v3Available()); else kBaseline
  kBaseline,  // baseline x86-64
};

/// The paths a query takes. Every valid strategy gives the same answers; only the speed differs.
/// A checker runs what its map allows of the strategy it is given (the comments of each enum), and
/// reports that (VoxelChecker::strategy()).
struct VoxelStrategy {
  YawOnlyPath yawOnly = YawOnlyPath::kWalk;
  RotatedPath rotated = RotatedPath::kWalk;
  Fallback fallback = Fallback::kWalk;
  UprightMaps uprightMaps = UprightMaps::kAsked;
  Code code = Code::kX86V3;

  /// False for the one combination that is not a strategy: yaw-only poses that would go to the
  /// walk without the upright hit maps (the walk's core test reads them).
  [[nodiscard]] constexpr bool valid() const noexcept {
    return uprightMaps == UprightMaps::kAsked || yawOnly != YawOnlyPath::kWalk ||
           fallback == Fallback::kColumns;
  }
  friend bool operator==(const VoxelStrategy&, const VoxelStrategy&) = default;
};

/// What `voxbench bench collision` prints about a voxel checker: its structures, their memory and
/// the strategy it chose (names as in docs/collision.md).
struct VoxelCheckerReport {
  // One of the hit maps (the ball's, the upright cylinder's, the circumscribed cylinder's).
  struct MapReport {
    bool present = false;
    int cellsPerUnit = 0;
    std::size_t bytes = 0;
    bool everyBrick = false;  // every brick stored (one load a lookup)
  };
  // The tree.
  double resolution = 0.0;  // metres per cell
  std::size_t occupiedCells = 0, blocks = 0;
  std::vector<std::size_t> nodes;  // nodes per level, level 1 first
  std::vector<int> nodeSides;      // their side, in cells
  std::array<int, 3> rootDims{};   // the root table's nodes per axis
  bool denseBitmap = false;        // the dense bitmap of the cells' bounds is kept
  bool flatColumns = false;        // the map is no higher than two bricks (the flat sweeps)
  int denseLayers = 0;             // the dense bitmap's layers of cells
  // The rest of the query.
  VoxelStrategy strategy;
  bool probes = false;  // points inside the box are probed before the walk
  int clearBlock = 0;   // cells per clearance block side (0: no clearance field)
  std::size_t clearTiles = 0;
  int columnSide = 0;  // cells per cell column side (0: no cell columns)
  MapReport ball, upright, nearUpright;
  // Bytes per structure (memoryBytes() is their sum).
  std::size_t treeBytes = 0, clearBitsBytes = 0, distanceFieldBytes = 0, columnsBytes = 0;
  std::size_t planarBytes = 0;  // the planar fields built so far (not in memoryBytes())
  std::chrono::nanoseconds buildTime{};
};

class VoxelChecker final : public CollisionChecker {
 public:
  using Strategy = VoxelStrategy;

  /// Builds the checker's structures from `map`'s octree (FCL's occupancy semantics). The map may be
  /// destroyed afterwards. The strategy follows from the map's cell size against the box and from
  /// the size of the map.
  VoxelChecker(const env::Map& map, const core::BoxSize& box);
  /// The same with a given strategy (asserted valid()).
  VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy& strategy);
  ~VoxelChecker() override;
  VoxelChecker(const VoxelChecker&) = delete;
  VoxelChecker& operator=(const VoxelChecker&) = delete;

  /// Thread-safe; allocation-free.
  [[nodiscard]] bool collides(const core::Pose& pose) const override;
  /// From the clearance field (docs/collision.md, "Clearance"). Thread-safe; allocation-free.
  [[nodiscard]] double clearance(const core::Pose& pose) const noexcept override;
  /// From the planar field of the box's z band (docs/collision.md, "Planar clearance"), built on the
  /// first query at a height (a few ms; up to 8 heights, beyond them clearance()). Thread-safe.
  [[nodiscard]] double planarClearance(const core::Pose& pose) const noexcept override;
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "voxel"; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept override;

  /// The strategy the queries take (the one given or chosen, as this map allows it).
  [[nodiscard]] const Strategy& strategy() const noexcept;
  /// Wall time spent building the structures.
  [[nodiscard]] std::chrono::nanoseconds buildTime() const noexcept;
  /// The structures, their memory and the choices made at build.
  [[nodiscard]] VoxelCheckerReport report() const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
  core::BoxSize box_;
};

/// The largest box diagonal, in cells of the map, that the voxel checker builds for: its hit maps'
/// stamps grow with the box in cells (a 99 m box took 3 s at 0.1 m, 34 s at 0.05 m).
inline constexpr double kMaxVoxelBoxCells = 2048.0;
/// The voxel checker's build memory: its fixed tables, and bytes per occupied leaf (the 1000 x
/// 1000 m world at 0.2 m took 11 B per leaf beyond the leaves).
inline constexpr std::size_t kVoxelFixedBytes = std::size_t{64} << 20;
inline constexpr double kVoxelBytesPerLeaf = 16.0;

/// The voxel checker's estimated build memory for `map` (bytes).
[[nodiscard]] std::size_t estimateVoxelBytes(const env::Map& map) noexcept;

/// Refuses, before building, a voxel checker whose box spans more than kMaxVoxelBoxCells cells of
/// `map`, or whose estimated memory exceeds `limitBytes` (0: the memory available now); the error
/// gives the figure and the limit.
[[nodiscard]] core::Status checkVoxelBuild(const env::Map& map, const core::BoxSize& box,
                                           std::size_t limitBytes = 0);

}  // namespace voxbench::collision
