#include "voxbench/env/map.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace voxbench::env {
namespace fs = std::filesystem;
using core::Error;

namespace {

constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
constexpr const char* kTextHeader = "# Octomap OcTree file";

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

// Reads the header block of a .bt file: returns the `id` value, or an error.
core::Result<std::string> readBinaryHeader(std::istream& in, const std::string& name) {
  std::string line;
  std::getline(in, line);
  if (line.rfind(kBinaryHeader, 0) != 0) {
    return Error{name + ": not an OctoMap binary file (first line is not '" + kBinaryHeader + "')"};
  }
  std::string id;
  while (in.good()) {
    const auto pos = in.tellg();
    std::getline(in, line);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string token;
    words >> token;
    if (token == "id") {
      words >> id;
    } else if (token == "data") {
      (void)pos;
      break;
    }
  }
  if (!in.good()) return Error{name + ": truncated OctoMap header (no 'data' line)"};
  if (id.empty()) return Error{name + ": OctoMap header has no 'id' line"};
  return id;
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

core::Result<std::shared_ptr<octomap::OcTree>> loadBinary(const fs::path& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open for reading"};
  auto id = readBinaryHeader(in, name);
  if (!id) return id.error();
  if (id.value() != "OcTree" && id.value() != "ColorOcTree" && id.value() != "OcTreeStamped") {
    return Error{name + ": unsupported tree type '" + id.value() + "' (expected OcTree or ColorOcTree)"};
  }
  in.clear();
  in.seekg(0);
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

core::Result<std::shared_ptr<octomap::OcTree>> loadText(const fs::path& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open for reading"};
  std::string line;
  std::getline(in, line);
  if (line.rfind(kTextHeader, 0) != 0) {
    return Error{name + ": not an OctoMap .ot file (first line is not '" + kTextHeader + "')"};
  }
  in.seekg(0);
  CaptureStderr capture;
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  if (!abstract) {
    const std::string why = reasonFrom(capture.text());
    return Error{name + ": truncated or corrupt OctoMap data" + (why.empty() ? "" : " (" + why + ")")};
  }
  // The reader does not notice data that ends early: compare with the header's node count.
  std::size_t declared = 0;
  {
    std::ifstream header(path, std::ios::binary);
    std::string l;
    while (std::getline(header, l) && l != "data") {
      if (l.rfind("size ", 0) == 0) declared = std::strtoul(l.c_str() + 5, nullptr, 10);
    }
  }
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

bool Map::occupiedAt(const core::Vec3& p) const {
  const octomap::OcTreeNode* node = tree_->search(p.x, p.y, p.z);
  return node != nullptr && tree_->isNodeOccupied(node);
}

core::Result<Map> loadMap(const fs::path& path, LoadOptions options) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{name + ": map file not found"};
  if (fs::is_directory(path, ec)) return Error{name + ": is a directory, expected a .bt or .ot map file"};
  const std::string ext = path.extension().string();
  core::Result<std::shared_ptr<octomap::OcTree>> tree =
      ext == ".ot" ? loadText(path, name) : loadBinary(path, name);
  if (!tree) return tree.error();
  if (tree.value()->size() == 0) return Error{name + ": the OctoMap is empty (no nodes)"};
  std::string headerId = ext == ".ot" ? std::string(tree.value()->getTreeType()) : std::string();
  if (ext != ".ot") {
    std::ifstream in(path, std::ios::binary);
    auto id = readBinaryHeader(in, name);
    headerId = id ? id.value() : "OcTree";
  }
  if (options.updateInnerOccupancy) tree.value()->updateInnerOccupancy();
  return Map(std::move(tree.value()), path, headerId, options.updateInnerOccupancy);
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
    << "memory:          " << static_cast<double>(s.memoryBytes) / (1024.0 * 1024.0) << " MiB\n";
  if (s.innerRepaired) o << "inner nodes:     recomputed from their children (map_repair)\n";
  if (const std::string w = staleInnerWarning(map); !w.empty()) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace voxbench::env
