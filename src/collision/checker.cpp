#include "voxbench/collision/checker.hpp"

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {

const char* checkerNames() noexcept { return "fcl"; }

core::Result<std::unique_ptr<CollisionChecker>> makeChecker(std::string_view kind, const env::Map& map,
                                                            const core::BoxSize& box) {
  if (kind == "fcl") return std::unique_ptr<CollisionChecker>(std::make_unique<FclChecker>(map, box));
  return core::Error{"unknown collision checker '" + std::string(kind) + "' (valid: " + checkerNames() + ")"};
}

}  // namespace voxbench::collision
