#pragma once
// voxbench::config private: the schema's key tables that both the reader (config.cpp) and the
// writer (config_writer.cpp) walk, so that they name the same keys in the same order.
#include <array>
#include <string_view>

#include "voxbench/config/config.hpp"

namespace voxbench::config::detail {

/// A state_space_bounds key and the Bounds field it sets.
struct BoundKey {
  std::string_view name;
  double Bounds::*field;
};
/// Every state_space_bounds key in the written order (each minimum before its maximum).
inline constexpr std::array<BoundKey, 8> kBoundKeys = {{{"minx", &Bounds::minx},
                                                        {"maxx", &Bounds::maxx},
                                                        {"miny", &Bounds::miny},
                                                        {"maxy", &Bounds::maxy},
                                                        {"minz", &Bounds::minz},
                                                        {"maxz", &Bounds::maxz},
                                                        {"minyaw", &Bounds::minyaw},
                                                        {"maxyaw", &Bounds::maxyaw}}};

}  // namespace voxbench::config::detail
