#include "voxbench/env/leaves.hpp"

#include <octomap/OcTree.h>

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

namespace voxbench::env {
namespace fs = std::filesystem;
using core::Error;

namespace {

constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
constexpr const char* kTextHeader = "# Octomap OcTree file";
constexpr std::size_t kMaxHeaderLine = 4096;
constexpr int kMaxHeaderLines = 256;

void collect(const octomap::OcTree& tree, const octomap::OcTreeNode* node, const std::uint16_t key[3],
             int depth, bool visible, OccupiedLeaves& out) {
  if (!tree.nodeHasChildren(node)) {
    if (tree.isNodeOccupied(node)) {
      OccupiedLeaf leaf;
      std::copy(key, key + 3, leaf.key);
      leaf.depth = static_cast<std::uint8_t>(depth);
      leaf.fclVisible = visible;
      out.leaves.push_back(leaf);
    }
    return;
  }
  // FCL descends an inner node only when its log-odds is positive and at least the threshold.
  const double logOdds = node->getLogOdds();
  visible = visible && logOdds > 0.0 && logOdds >= static_cast<double>(tree.getOccupancyThresLog());
  const int half = 1 << (kTreeDepth - depth - 1);
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const std::uint16_t child[3] = {static_cast<std::uint16_t>(key[0] + ((i & 1) ? half : 0)),
                                    static_cast<std::uint16_t>(key[1] + ((i & 2) ? half : 0)),
                                    static_cast<std::uint16_t>(key[2] + ((i & 4) ? half : 0))};
    collect(tree, tree.getNodeChild(node, i), child, depth + 1, visible, out);
  }
}

// One line of the header, at most kMaxHeaderLine characters; false at the end of the file or on a
// longer line (`tooLong`).
bool headerLine(std::istream& in, std::string& line, bool& tooLong) {
  line.clear();
  tooLong = false;
  for (int c = in.get(); c != EOF; c = in.get()) {
    if (c == '\n') return true;
    if (line.size() >= kMaxHeaderLine) {
      tooLong = true;
      return false;
    }
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

// OcTree::readBinaryNode()'s decoding, without the tree: each node is two bytes holding two bits
// per child (child i's are bits 2i and 2i + 1 of the little-endian pair: 1 a free leaf, 2 an
// occupied leaf, 3 an inner node, 0 none), followed by the records of its inner children in index
// order.
class Decoder {
 public:
  // `collect` false: the records are only walked (counts, no leaves, no bounds).
  Decoder(const std::vector<unsigned char>& data, double resolution, LeafStream& out, bool collect)
      : p_(data.data()),
        end_(data.data() + data.size()),
        scratch_(resolution),
        out_(out),
        collect_(collect) {}

  // Reads the record of the node at `key`, `depth`; false when the data ends early or nests too
  // deep. Sets `hasChildren`.
  bool node(const std::uint16_t key[3], int depth, bool& hasChildren) {
    if (end_ - p_ < 2) return fail("the data ends before the last node");
    if (depth >= kTreeDepth) return fail("a node below the tree's depth of 16");
    const unsigned bits = static_cast<unsigned>(p_[0]) | (static_cast<unsigned>(p_[1]) << 8);
    p_ += 2;
    hasChildren = false;
    const int half = 1 << (kTreeDepth - depth - 1);
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = (bits >> (2 * i)) & 3u;
      if (code == 0) continue;
      hasChildren = true;
      ++out_.nodes;
      const std::uint16_t child[3] = {static_cast<std::uint16_t>(key[0] + ((i & 1) ? half : 0)),
                                      static_cast<std::uint16_t>(key[1] + ((i & 2) ? half : 0)),
                                      static_cast<std::uint16_t>(key[2] + ((i & 4) ? half : 0))};
      if (code == 3) {
        bool grandchildren = false;
        if (!node(child, depth + 1, grandchildren)) return false;
        // An inner record without children leaves a leaf below every log-odds: free.
        if (!grandchildren) leaf(child, depth + 1, false);
      } else {
        leaf(child, depth + 1, code == 2);
      }
    }
    return true;
  }

  // A leaf, in the leaf iterator's order: its statistics, and the leaf itself when occupied. In a
  // .bt tree every inner node above an occupied leaf is occupied (it takes its children's largest
  // log-odds), so FCL reaches every occupied leaf.
  void leaf(const std::uint16_t key[3], int depth, bool occupied) {
    ++out_.leaves;
    if (!collect_) return;
    const double half = scratch_.getNodeSize(static_cast<unsigned>(depth)) / 2.0;
    double c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<float>(scratch_.keyToCoord(key[a], static_cast<unsigned>(depth)));
    }
    lo_ = {std::min(lo_.x, c[0] - half), std::min(lo_.y, c[1] - half), std::min(lo_.z, c[2] - half)};
    hi_ = {std::max(hi_.x, c[0] + half), std::max(hi_.y, c[1] + half), std::max(hi_.z, c[2] + half)};
    if (!occupied) return;
    const double size = 2.0 * half;
    out_.occupiedVolume += size * size * size;
    OccupiedLeaf l;
    std::copy(key, key + 3, l.key);
    l.depth = static_cast<std::uint8_t>(depth);
    l.fclVisible = true;
    out_.occupied.leaves.push_back(l);
  }

  void finish() {
    if (out_.leaves > 0) out_.bounds = {lo_, hi_};
    out_.occupiedLeaves = out_.occupied.leaves.size();
  }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  bool fail(const char* why) {
    error_ = why;
    return false;
  }

  const unsigned char* p_;
  const unsigned char* end_;
  octomap::OcTree scratch_;  // no nodes: its key-to-coordinate arithmetic only
  LeafStream& out_;
  bool collect_ = true;
  core::Vec3 lo_{1e300, 1e300, 1e300}, hi_{-1e300, -1e300, -1e300};
  std::string error_;
};

}  // namespace

core::Result<MapHeader> readMapHeader(const fs::path& path, bool binary) {
  const std::string name = path.string();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Error{name + ": map file not found"};
  if (S_ISDIR(st.st_mode)) return Error{name + ": is a directory, expected a .bt or .ot map file"};
  if (!S_ISREG(st.st_mode)) {
    return Error{name + ": not a regular file (a device, FIFO or socket), expected a .bt or .ot map file"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open for reading"};
  const char* first = binary ? kBinaryHeader : kTextHeader;
  std::string line;
  bool tooLong = false;
  if (!headerLine(in, line, tooLong) || line.rfind(first, 0) != 0) {
    return Error{name + ": not an OctoMap " + (binary ? "binary" : ".ot") + " file (first line is not '" +
                 first + "')"};
  }
  MapHeader h;
  h.fileBytes = static_cast<std::uint64_t>(st.st_size);
  // OctoMap's AbstractOcTree::readHeader reads whitespace-separated tokens across lines (so "id"
  // at a line's end takes the next line's first word), skips the rest of the line after "data", a
  // '#' token or an unknown keyword, and reads size as an unsigned int: the same walk here, so that
  // the data starts where octomap's reader starts it. Bounded: tokens and skipped lines.
  const auto tooLongError = [&] {
    return Error{name + ": OctoMap header: a word or line longer than " + std::to_string(kMaxHeaderLine) +
                 " characters"};
  };
  auto word = [&](std::string& out) {
    in >> std::setw(static_cast<int>(kMaxHeaderLine)) >> out;
    return out.size() < kMaxHeaderLine;
  };
  auto skipLine = [&] {
    for (std::size_t k = 0; k <= kMaxHeaderLine; ++k) {
      const int c = in.get();
      if (!in.good() || c == '\n') return true;
    }
    return false;
  };
  std::string token;
  unsigned size = 0;
  for (int n = 0; n < kMaxHeaderLines * 8 && in.good(); ++n) {
    if (!word(token)) return tooLongError();
    if (token == "data") {
      if (!skipLine()) return tooLongError();
      h.nodes = size;
      if (h.id.empty()) return Error{name + ": OctoMap header has no 'id' line"};
      if (h.id == "1") h.id = "OcTree";
      if (!(h.resolution >= kMinResolution && h.resolution <= kMaxResolution)) {
        std::ostringstream e;
        e << name << ": OctoMap header: res " << h.resolution << " m, expected a leaf size from "
          << kMinResolution << " to " << kMaxResolution << " m";
        return Error{e.str()};
      }
      if (!in.good()) return Error{name + ": truncated OctoMap header (nothing after its 'data' line)"};
      h.dataOffset = static_cast<std::uint64_t>(in.tellg());
      return h;
    }
    if (token.compare(0, 1, "#") == 0) {
      if (!skipLine()) return tooLongError();
    } else if (token == "id") {
      if (!word(h.id)) return tooLongError();
    } else if (token == "size" || token == "res") {
      if (token == "size") {
        in >> size;
      } else {
        in >> h.resolution;
      }
      if (in.fail() && !in.eof()) {
        return Error{name + ": OctoMap header: '" + token + "' is not followed by a number" +
                     (token == "size" ? " (an unsigned int)" : "")};
      }
    } else if (!skipLine()) {  // an unknown keyword: octomap skips the line
      return tooLongError();
    }
  }
  if (!in.good()) return Error{name + ": truncated OctoMap header (no 'data' line)"};
  return Error{name + ": OctoMap header has no 'data' line within " + std::to_string(kMaxHeaderLines * 8) +
               " words"};
}

OccupiedLeaves collectOccupiedLeaves(const octomap::OcTree& tree) {
  OccupiedLeaves out;
  out.resolution = tree.getResolution();
  if (tree.getRoot() == nullptr) return out;
  const std::uint16_t root[3] = {0, 0, 0};
  collect(tree, tree.getRoot(), root, 0, true, out);
  out.leaves.shrink_to_fit();
  return out;
}

namespace {

core::Result<LeafStream> decodeBinary(const fs::path& path, std::size_t maxLeafBytes, bool collect) {
  const std::string name = path.string();
  auto header = readMapHeader(path, true);
  if (!header) return header.error();
  const MapHeader& h = header.value();
  if (h.id != "OcTree" && h.id != "ColorOcTree" && h.id != "OcTreeStamped") {
    return Error{name + ": unsupported tree type '" + h.id + "' (expected OcTree or ColorOcTree)"};
  }
  LeafStream out;
  out.headerId = h.id;
  out.declaredNodes = h.nodes;
  out.occupied.resolution = h.resolution;
  if (h.nodes == 0) return Error{name + ": the OctoMap is empty (no nodes)"};
  // Each node's two bytes create at most 8 nodes: the header cannot promise more than that.
  const std::uint64_t dataBytes = h.fileBytes - std::min(h.fileBytes, h.dataOffset);
  const std::uint64_t possible = 1 + 4 * dataBytes;
  if (h.nodes > possible) {
    return Error{name + ": the header declares " + std::to_string(h.nodes) + " nodes, but its " +
                 std::to_string(dataBytes) + " bytes of data can hold at most " + std::to_string(possible) +
                 " (truncated or corrupt)"};
  }
  if (maxLeafBytes != 0 && h.nodes * sizeof(OccupiedLeaf) > maxLeafBytes) {
    return Error{name + ": its " + std::to_string(h.nodes) + " nodes would take up to " +
                 std::to_string((h.nodes * sizeof(OccupiedLeaf)) >> 20) +
                 " MiB as occupied leaves, more than the " + std::to_string(maxLeafBytes >> 20) +
                 " MiB allowed"};
  }
  // The records of `size` nodes take at most 2 bytes each: read no more.
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.dataOffset));
  if (!in) return Error{name + ": cannot open for reading"};
  std::vector<unsigned char> data(static_cast<std::size_t>(std::min<std::uint64_t>(dataBytes, 2 * h.nodes)));
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  data.resize(static_cast<std::size_t>(in.gcount()));

  Decoder decoder(data, h.resolution, out, collect);
  out.nodes = 1;  // the root
  const std::uint16_t root[3] = {0, 0, 0};
  bool hasChildren = false;
  if (!decoder.node(root, 0, hasChildren)) {
    return Error{name + ": truncated or corrupt OctoMap data (" + decoder.error() + ")"};
  }
  // A root without children is one leaf, occupied (readBinary marks the root occupied).
  if (!hasChildren) decoder.leaf(root, 0, true);
  decoder.finish();
  if (out.nodes != h.nodes) {
    return Error{name + ": truncated or corrupt OctoMap data (read " + std::to_string(out.nodes) +
                 " nodes, the header declares " + std::to_string(h.nodes) + ")"};
  }
  out.occupied.leaves.shrink_to_fit();
  return out;
}

}  // namespace

core::Result<LeafStream> streamBinaryLeaves(const fs::path& path, std::size_t maxLeafBytes) {
  return decodeBinary(path, maxLeafBytes, true);
}

core::Status checkBinaryData(const fs::path& path) {
  auto walked = decodeBinary(path, 0, false);
  if (!walked) return walked.error();
  return {};
}

}  // namespace voxbench::env
