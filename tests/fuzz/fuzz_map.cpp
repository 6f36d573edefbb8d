// Fuzzes the .bt and .ot loaders: the first byte picks the format, the rest is the file. A .bt
// that loads both with its tree and as leaves decoded from its bytes must give the same leaves.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "voxbench/env/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const std::string base = "/tmp/voxbench_fuzz_map_" + std::to_string(::getpid());
  const std::filesystem::path path = base + ((data[0] & 1) != 0 ? ".ot" : ".bt");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  auto map = voxbench::env::loadMap(path);
  if (map) (void)voxbench::env::describe(map.value());
  voxbench::env::LoadOptions leavesOnly;
  leavesOnly.keepTree = false;
  auto leaves = voxbench::env::loadMap(path, leavesOnly);
  if (leaves) (void)voxbench::env::describe(leaves.value());
  if (map && leaves && (data[0] & 1) == 0) {
    const auto a = voxbench::env::collectOccupiedLeaves(map->tree());
    const auto& b = *leaves->heldLeaves();
    if (a.leaves.size() != b.leaves.size() || map->stats().nodes != leaves->stats().nodes) __builtin_trap();
    for (std::size_t i = 0; i < a.leaves.size(); ++i) {
      const auto &x = a.leaves[i], &y = b.leaves[i];
      if (x.key[0] != y.key[0] || x.key[1] != y.key[1] || x.key[2] != y.key[2] || x.depth != y.depth ||
          x.fclVisible != y.fclVisible) {
        __builtin_trap();
      }
    }
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
