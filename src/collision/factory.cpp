#include "voxbench/collision/checker.hpp"

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {

const char* checkerNames() noexcept {
  return "fcl, voxel";
}

core::Result<std::unique_ptr<CollisionChecker>> makeChecker(std::string_view kind, const env::Map& map,
                                                            const core::BoxSize& box) {
  if (kind == "fcl") {
    if (!map.hasTree()) {
      return core::Error{
          map.source().string() +
          ": the fcl checker needs the map's OcTree, and it was loaded without it (leaves only)"};
    }
    return std::unique_ptr<CollisionChecker>(std::make_unique<FclChecker>(map, box));
  }
  if (kind == "voxel") {
    if (auto fits = checkVoxelBuild(map, box); !fits) return fits.error();
    return std::unique_ptr<CollisionChecker>(std::make_unique<VoxelChecker>(map, box));
  }
  return core::Error{"unknown collision checker '" + std::string(kind) + "' (valid: " + checkerNames() + ")"};
}

}  // namespace voxbench::collision
