#include "voxbench/env/map.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <bit>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace voxbench::env {
namespace fs = std::filesystem;
using core::Error;

namespace {

// Occupied leaves under `node` that have a non-occupied ancestor (`hidden`) or are below one.
std::size_t hiddenOccupied(const octomap::OcTree& tree, const octomap::OcTreeNode* node, bool hidden) {
  if (!tree.nodeHasChildren(node)) return hidden && tree.isNodeOccupied(node) ? 1 : 0;
  hidden = hidden || !tree.isNodeOccupied(node);
  std::size_t n = 0;
  for (unsigned int i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) n += hiddenOccupied(tree, tree.getNodeChild(node, i), hidden);
  }
  return n;
}

MapStats computeStats(const octomap::OcTree& tree, std::string headerId) {
  MapStats s;
  s.resolution = tree.getResolution();
  s.nodes = tree.size();
  s.memoryBytes = tree.memoryUsage();
  s.headerId = std::move(headerId);
  bool any = false;
  core::Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    ++s.leaves;
    const double half = it.getSize() / 2.0;
    const auto c = it.getCoordinate();
    lo = {std::min(lo.x, c.x() - half), std::min(lo.y, c.y() - half), std::min(lo.z, c.z() - half)};
    hi = {std::max(hi.x, c.x() + half), std::max(hi.y, c.y() + half), std::max(hi.z, c.z() + half)};
    any = true;
    if (tree.isNodeOccupied(*it)) {
      ++s.occupiedLeaves;
      s.occupiedVolume += it.getSize() * it.getSize() * it.getSize();
    } else {
      ++s.freeLeaves;
    }
  }
  if (any) s.bounds = {lo, hi};
  if (tree.getRoot() != nullptr) s.hiddenOccupiedLeaves = hiddenOccupied(tree, tree.getRoot(), false);
  return s;
}

// octomap prints its complaints to stderr (both std::cerr and fprintf). While loading, capture
// file descriptor 2 into a temporary file so the reason can go into our error message instead.
class CaptureStderr {
 public:
  CaptureStderr() {
    std::fflush(stderr);
    std::cerr.flush();
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(2) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), 2);
  }
  ~CaptureStderr() {
    restore();
    if (file_) std::fclose(file_);
  }
  CaptureStderr(const CaptureStderr&) = delete;
  CaptureStderr& operator=(const CaptureStderr&) = delete;

  /// Restores stderr and returns what was written meanwhile.
  std::string text() {
    restore();
    std::string out;
    if (!file_) return out;
    std::rewind(file_);
    char buf[512];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) out.append(buf, n);
    return out;
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
  }
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

// The most telling line octomap printed: its ERROR line if any, else the last line.
std::string reasonFrom(const std::string& text) {
  std::istringstream lines(text);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (line.find("ERROR") != std::string::npos) return line;
    if (!line.empty()) last = line;
  }
  return last;
}

core::Result<std::shared_ptr<octomap::OcTree>> loadBinary(const fs::path& path, const std::string& name,
                                                          const std::string& id) {
  if (id != "OcTree" && id != "ColorOcTree" && id != "OcTreeStamped") {
    return Error{name + ": unsupported tree type '" + id + "' (expected OcTree or ColorOcTree)"};
  }
  if (auto st = checkBinaryData(path); !st) return st.error();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open for reading"};
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  CaptureStderr capture;
  // readBinary re-reads the header; the .bt format has no colour, so a ColorOcTree header
  // loads as a plain occupancy tree.
  const bool ok = tree->readBinary(in);
  // A truncated stream ends before the tree does: the reader stops at EOF.
  if (!ok || in.fail() || in.bad()) {
    const std::string why = reasonFrom(capture.text());
    return Error{name + ": truncated or corrupt OctoMap data" + (why.empty() ? "" : " (" + why + ")")};
  }
  return tree;
}

// Converts any occupancy tree (e.g. a ColorOcTree from a .ot file) to a plain OcTree through
// the binary format, which keeps occupancy only: the same result as loading its .bt file.
core::Result<std::shared_ptr<octomap::OcTree>> toOcTree(const octomap::AbstractOccupancyOcTree& src,
                                                        const std::string& name) {
  std::stringstream buffer;
  if (!src.writeBinaryConst(buffer)) return Error{name + ": cannot convert the tree to occupancy"};
  auto out = std::make_shared<octomap::OcTree>(src.getResolution());
  if (!out->readBinary(buffer)) return Error{name + ": cannot convert the tree to occupancy"};
  return out;
}

// octomap's .ot reader recurses once per level without a bound and reads on past the end of the
// data: walk the records first (each the node's payload, then a byte of child bits), refusing
// children below depth 16 and data that ends early.
core::Status checkTextNodes(const fs::path& path, const MapHeader& h, const std::string& name) {
  std::size_t payload = 0;
  if (h.id == "OcTree") {
    payload = 4;  // log-odds
  } else if (h.id == "ColorOcTree") {
    payload = 7;  // log-odds, rgb
  } else if (h.id == "OcTreeStamped") {
    payload = 8;  // log-odds, time stamp
  } else {
    return Error{name + ": unsupported tree type '" + h.id + "' (expected OcTree or ColorOcTree)"};
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.dataOffset));
  std::vector<unsigned char> data(
      static_cast<std::size_t>(h.fileBytes - std::min(h.fileBytes, h.dataOffset)));
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  data.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t at = 0;
  std::vector<int> pending{1};  // per open level, the records still to read (the root)
  while (!pending.empty()) {
    if (pending.back() == 0) {
      pending.pop_back();
      continue;
    }
    --pending.back();
    if (data.size() - at < payload + 1) {
      return Error{name + ": truncated or corrupt OctoMap data (the data ends before the last node)"};
    }
    at += payload;
    const int children = std::popcount(static_cast<unsigned>(data[at++]));
    if (children == 0) continue;
    if (pending.size() > static_cast<std::size_t>(kTreeDepth)) {
      return Error{name + ": truncated or corrupt OctoMap data (a node below the tree's depth of 16)"};
    }
    pending.push_back(children);
  }
  return {};
}

core::Result<std::shared_ptr<octomap::OcTree>> loadText(const fs::path& path, const std::string& name,
                                                        const MapHeader& header) {
  if (auto st = checkTextNodes(path, header, name); !st) return st.error();
  const std::size_t declared = header.nodes;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open for reading"};
  CaptureStderr capture;
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  if (!abstract) {
    const std::string why = reasonFrom(capture.text());
    return Error{name + ": truncated or corrupt OctoMap data" + (why.empty() ? "" : " (" + why + ")")};
  }
  // The reader does not notice data that ends early: compare with the header's node count.
  if (declared != 0 && abstract->size() != declared) {
    return Error{name + ": truncated or corrupt OctoMap data (read " + std::to_string(abstract->size()) +
                 " nodes, the header declares " + std::to_string(declared) + ")"};
  }
  if (auto* plain = dynamic_cast<octomap::OcTree*>(abstract.get())) {
    abstract.release();
    return std::shared_ptr<octomap::OcTree>(plain);
  }
  if (auto* occupancy = dynamic_cast<octomap::AbstractOccupancyOcTree*>(abstract.get())) {
    return toOcTree(*occupancy, name);
  }
  return Error{name + ": unsupported tree type '" + abstract->getTreeType() +
               "' (expected OcTree or ColorOcTree)"};
}

}  // namespace

Map::Map(std::shared_ptr<const octomap::OcTree> tree, fs::path source, std::string headerId,
         bool innerRepaired)
    : tree_(std::move(tree)), source_(std::move(source)), stats_(computeStats(*tree_, std::move(headerId))) {
  stats_.innerRepaired = innerRepaired;
}

Map::Map(std::shared_ptr<const OccupiedLeaves> leaves, fs::path source, MapStats stats)
    : leaves_(std::move(leaves)), source_(std::move(source)), stats_(std::move(stats)) {}

bool Map::occupiedAt(const core::Vec3& p) const {
  assert(tree_ != nullptr);
  const octomap::OcTreeNode* node = tree_->search(p.x, p.y, p.z);
  return node != nullptr && tree_->isNodeOccupied(node);
}

std::shared_ptr<const OccupiedLeaves> occupiedLeaves(const Map& map) {
  if (map.heldLeaves()) return map.heldLeaves();
  return std::make_shared<const OccupiedLeaves>(collectOccupiedLeaves(map.tree()));
}

std::size_t estimateLoadBytes(std::size_t nodes, std::uint64_t dataBytes, bool keepTree) noexcept {
  const double n = static_cast<double>(nodes);
  // Without the tree: the data read at once, and at most one occupied leaf per node.
  const double bytes = keepTree ? n * kBytesPerTreeNode
                                : static_cast<double>(std::min<std::uint64_t>(dataBytes, 2 * nodes)) +
                                      n * static_cast<double>(sizeof(OccupiedLeaf));
  return bytes >= 1.8e19 ? ~std::size_t{0} : static_cast<std::size_t>(bytes);
}

std::size_t availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double kb = 0.0;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return static_cast<std::size_t>(kb * 1024.0);
  }
  return 0;
}

core::Result<Map> loadMap(const fs::path& path, LoadOptions options) {
  const std::string name = path.string();
  const bool binary = path.extension() != ".ot";
  auto header = readMapHeader(path, binary);
  if (!header) return header.error();
  const MapHeader& h = header.value();
  const std::uint64_t dataBytes = h.fileBytes - std::min(h.fileBytes, h.dataOffset);
  // A .bt node's two bytes create at most 8 nodes; an .ot node takes at least 5 bytes.
  if (binary && h.nodes > 1 + 4 * dataBytes) {
    return Error{name + ": truncated or corrupt OctoMap data (the header declares " +
                 std::to_string(h.nodes) + " nodes; its " + std::to_string(dataBytes) +
                 " bytes of data hold at most " + std::to_string(1 + 4 * dataBytes) + ")"};
  }
  const std::size_t nodes =
      binary ? h.nodes : static_cast<std::size_t>(std::max<std::uint64_t>(h.nodes, dataBytes / 5));
  const bool streamed = binary && !options.keepTree;
  const std::size_t estimate = estimateLoadBytes(nodes, dataBytes, !streamed);
  const std::size_t limit = options.memoryLimitBytes != 0 ? options.memoryLimitBytes : availableMemoryBytes();
  if (limit != 0 && estimate > limit) {
    std::ostringstream e;
    e << name << ": loading its " << nodes << " nodes needs about " << (estimate >> 20) << " MiB ("
      << (streamed ? "occupied leaves decoded from the file" : "an OcTree") << "), more than the "
      << (limit >> 20) << " MiB " << (options.memoryLimitBytes != 0 ? "allowed" : "available now");
    return Error{e.str()};
  }
  if (streamed) {
    auto stream = streamBinaryLeaves(path);
    if (!stream) return stream.error();
    LeafStream& s = stream.value();
    MapStats stats;
    stats.resolution = s.occupied.resolution;
    stats.bounds = s.bounds;
    stats.nodes = s.nodes;
    stats.leaves = s.leaves;
    stats.occupiedLeaves = s.occupiedLeaves;
    stats.freeLeaves = s.leaves - s.occupiedLeaves;
    stats.occupiedVolume = s.occupiedVolume;
    stats.memoryBytes = s.occupied.memoryBytes();
    stats.headerId = s.headerId;
    stats.innerRepaired = options.updateInnerOccupancy;  // a .bt's inner nodes are recomputed as read
    stats.treeKept = false;
    return Map(std::make_shared<const OccupiedLeaves>(std::move(s.occupied)), path, std::move(stats));
  }
  core::Result<std::shared_ptr<octomap::OcTree>> tree =
      binary ? loadBinary(path, name, h.id) : loadText(path, name, h);
  if (!tree) return tree.error();
  if (tree.value()->size() == 0) return Error{name + ": the OctoMap is empty (no nodes)"};
  const std::string headerId = binary ? h.id : std::string(tree.value()->getTreeType());
  if (options.updateInnerOccupancy) tree.value()->updateInnerOccupancy();
  Map map(std::move(tree.value()), path, headerId, options.updateInnerOccupancy);
  if (options.keepTree) return map;
  // An .ot without its tree: its leaves and statistics, then the tree is freed.
  auto leaves = std::make_shared<const OccupiedLeaves>(collectOccupiedLeaves(map.tree()));
  MapStats stats = map.stats();
  stats.memoryBytes = leaves->memoryBytes();
  stats.treeKept = false;
  return Map(std::move(leaves), path, std::move(stats));
}

std::string staleInnerWarning(const Map& map) {
  const std::size_t n = map.stats().hiddenOccupiedLeaves;
  if (n == 0) return "";
  return std::to_string(n) +
         " occupied leaves are invisible to FCL because their parents are marked free (stale inner nodes); "
         "set map_repair: update_inner_occupancy in the config to recompute them";
}

std::string describe(const Map& map) {
  const MapStats& s = map.stats();
  const core::Vec3 size = s.bounds.size();
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(3);
  o << "map:             " << map.source().string() << "\n"
    << "tree type:       " << s.headerId << "\n"
    << "resolution:      " << s.resolution << " m\n"
    << "extent min:      (" << s.bounds.min.x << ", " << s.bounds.min.y << ", " << s.bounds.min.z << ") m\n"
    << "extent max:      (" << s.bounds.max.x << ", " << s.bounds.max.y << ", " << s.bounds.max.z << ") m\n"
    << "size:            " << size.x << " x " << size.y << " x " << size.z << " m\n"
    << "nodes:           " << s.nodes << "\n"
    << "leaves:          " << s.leaves << "\n"
    << "occupied leaves: " << s.occupiedLeaves << "\n"
    << "free leaves:     " << s.freeLeaves << "\n"
    << "occupied volume: " << s.occupiedVolume << " m^3\n"
    << "memory:          " << static_cast<double>(s.memoryBytes) / (1024.0 * 1024.0) << " MiB"
    << (s.treeKept ? "" : " (occupied leaves only, no OcTree)") << "\n";
  if (s.innerRepaired) o << "inner nodes:     recomputed from their children (map_repair)\n";
  if (const std::string w = staleInnerWarning(map); !w.empty()) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace voxbench::env
