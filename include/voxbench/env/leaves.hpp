#pragma once
// voxbench::env occupied leaves: a map's occupied cubes as plain data, without an octomap::OcTree.
//
// Index:
//   OccupiedLeaf            - one occupied leaf: its lowest key, its depth, whether FCL reaches it.
//   OccupiedLeaves          - every occupied leaf of a tree, in the tree's depth-first order.
//   collectOccupiedLeaves() - the occupied leaves of an octomap::OcTree.
//   MapHeader, readMapHeader() - a .bt or .ot file's header, read with every line bounded.
//   LeafStream              - what streamBinaryLeaves() read: the leaves and the tree's statistics.
//   streamBinaryLeaves()    - the occupied leaves of a .bt file, read straight from its bytes.
//   checkBinaryData()       - the same walk, keeping nothing (before octomap reads the file).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::env {

/// Keys per axis of an OctoMap (tree depth 16); key k's cell spans [(k - 2^15) r, (k - 2^15 + 1) r).
inline constexpr int kTreeDepth = 16;

/// The leaf sizes a map may have (m): beyond them the key space (2^16 cells per axis) spans under
/// 6.5 m or beyond what float coordinates resolve.
inline constexpr double kMinResolution = 1e-4;
inline constexpr double kMaxResolution = 1000.0;

/// One occupied leaf: the cube of 2^(16 - depth) cells per side from key `key`.
struct OccupiedLeaf {
  std::uint16_t key[3]{};   // the cube's lowest key per axis
  std::uint8_t depth = 0;   // 0 (the root) .. 16 (one cell)
  bool fclVisible = false;  // every inner node above it is occupied: FCL's traversal reaches it

  /// Cells per side.
  [[nodiscard]] int size() const noexcept { return 1 << (kTreeDepth - depth); }
};

/// A tree's occupied leaves (occupancy by the tree's threshold), depth first, children in index
/// order (x bit lowest, z bit highest), as octomap's leaf iterator visits them.
struct OccupiedLeaves {
  double resolution = 0.0;  // m
  std::vector<OccupiedLeaf> leaves;

  [[nodiscard]] std::size_t memoryBytes() const noexcept { return leaves.capacity() * sizeof(OccupiedLeaf); }
};

/// The occupied leaves of `tree`. FCL's traversal (fcl::OcTree) descends only inner nodes whose
/// log-odds is positive and at least the occupancy threshold; leaves below any other are not
/// fclVisible.
[[nodiscard]] OccupiedLeaves collectOccupiedLeaves(const octomap::OcTree& tree);

/// An OctoMap file's header.
struct MapHeader {
  std::string id;                // `id` (the deprecated "1" read as "OcTree")
  std::size_t nodes = 0;         // `size`
  double resolution = 0.0;       // `res`, m
  std::uint64_t dataOffset = 0;  // where the data begins
  std::uint64_t fileBytes = 0;
};

/// The header of the .bt (`binary`) or .ot file at `path`, read as octomap reads it (comments,
/// `id`, `size`, `res`, then `data`), with every line bounded to 4 KiB and the header to 256 lines.
/// Errors name the file: not found, not a regular file (a device, a FIFO), not an OctoMap of that
/// kind, no `id`, a resolution outside 1e-4 .. 1000 m, no `data` line.
[[nodiscard]] core::Result<MapHeader> readMapHeader(const std::filesystem::path& path, bool binary);

/// What streamBinaryLeaves() read.
struct LeafStream {
  OccupiedLeaves occupied;
  std::size_t nodes = 0;           // every node, as OcTree::size() counts them
  std::size_t leaves = 0;          // every leaf, free ones included
  std::size_t occupiedLeaves = 0;  // == occupied.leaves.size()
  double occupiedVolume = 0.0;     // m^3, summed in the leaf iterator's order
  core::Aabb bounds{};             // every leaf's cube, as octomap's leaf iterator gives it
  std::string headerId;            // the header's `id`
  std::size_t declaredNodes = 0;   // the header's `size`
};

/// The occupied leaves of the .bt file at `path`, decoded as OcTree::readBinary() decodes them
/// (inner nodes get the largest of their children's log-odds, the root is occupied), without
/// building the tree. Reads no more than the file holds and the header promises: a file that is not
/// a regular file, a header line longer than 4 KiB, a node count beyond what the file's bytes can
/// encode, or data that ends before the last node are errors naming the file.
/// `maxLeafBytes` bounds the leaves' memory before they are read (0: no bound); beyond it the
/// error gives the estimate.
[[nodiscard]] core::Result<LeafStream> streamBinaryLeaves(const std::filesystem::path& path,
                                                          std::size_t maxLeafBytes = 0);

/// The .bt file's records walked as streamBinaryLeaves() walks them, keeping nothing: the same
/// errors. OcTree::readBinary() reads on past the end of the data with whatever its bytes held
/// and nests without a bound, so the loader checks the data this way first.
[[nodiscard]] core::Status checkBinaryData(const std::filesystem::path& path);

}  // namespace voxbench::env
