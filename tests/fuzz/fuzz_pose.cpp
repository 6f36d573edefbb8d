// Fuzzes the pose CSV reader (`collide`'s input) and the --box parser, line by line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "voxbench/collision/tools/pose_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)voxbench::collision::parseBoxSize(text);
  while (!text.empty()) {
    const auto eol = text.find('\n');
    (void)voxbench::collision::parsePoseLine(text.substr(0, eol));
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return 0;
}
