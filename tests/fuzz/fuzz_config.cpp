// Fuzzes the config reader: any text gives a config or an Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "voxbench/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  voxbench::config::ParseOptions options;
  options.requireFiles = false;
  auto config = voxbench::config::parseConfig(text, "fuzz.yaml", "/", options);
  if (config) (void)voxbench::config::toYaml(config.value());
  return 0;
}
