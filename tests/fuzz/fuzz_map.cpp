// Fuzzes the .bt and .ot loaders: the first byte picks the format, the rest is the file.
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
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
