#include "voxbench/collision/voxel_checker.hpp"

#include <cmath>
#include <sstream>

#include "voxbench/env/map.hpp"
#include "voxel/engine.hpp"

namespace voxbench::collision {

struct VoxelChecker::Impl : detail::VoxelEngine {
  using VoxelEngine::VoxelEngine;
};

bool x86v3Available() noexcept {
  return detail::x86v3Supported();
}

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box)
    : impl_(std::make_unique<const Impl>(map, box)), box_(box) {}

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy& strategy)
    : impl_(std::make_unique<const Impl>(map, box, &strategy)), box_(box) {}

VoxelChecker::~VoxelChecker() = default;

bool VoxelChecker::collides(const core::Pose& pose) const {
  countCheck();
  return impl_->collides(pose);
}

double VoxelChecker::clearance(const core::Pose& pose) const noexcept {
  return impl_->clearance(pose);
}

double VoxelChecker::planarClearance(const core::Pose& pose) const noexcept {
  return impl_->planarClearance(pose);
}

std::size_t VoxelChecker::memoryBytes() const noexcept {
  return impl_->memoryBytes();
}

const VoxelChecker::Strategy& VoxelChecker::strategy() const noexcept {
  return impl_->strategy();
}

std::chrono::nanoseconds VoxelChecker::buildTime() const noexcept {
  return impl_->buildTime();
}

VoxelCheckerReport VoxelChecker::report() const {
  return impl_->report();
}

}  // namespace voxbench::collision

namespace voxbench::collision {

std::size_t estimateVoxelBytes(const env::Map& map) noexcept {
  return kVoxelFixedBytes +
         static_cast<std::size_t>(static_cast<double>(map.stats().occupiedLeaves) * kVoxelBytesPerLeaf);
}

core::Status checkVoxelBuild(const env::Map& map, const core::BoxSize& box, std::size_t limitBytes) {
  const double cells = std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z) / map.resolution();
  if (!(cells <= kMaxVoxelBoxCells)) {
    std::ostringstream e;
    e << map.source().string() << ": the voxel checker's box (" << box.x << " x " << box.y << " x " << box.z
      << " m) spans " << cells << " cells of " << map.resolution() << " m across its diagonal, more than "
      << kMaxVoxelBoxCells
      << " (its structures grow with the box in cells); use a coarser map or the fcl checker";
    return core::Error{e.str()};
  }
  const std::size_t limit = limitBytes != 0 ? limitBytes : env::availableMemoryBytes();
  const std::size_t estimate = estimateVoxelBytes(map);
  if (limit != 0 && estimate > limit) {
    std::ostringstream e;
    e << map.source().string() << ": the voxel checker for its " << map.stats().occupiedLeaves
      << " occupied leaves needs about " << (estimate >> 20) << " MiB, more than the " << (limit >> 20)
      << " MiB " << (limitBytes != 0 ? "allowed" : "available now");
    return core::Error{e.str()};
  }
  return {};
}

}  // namespace voxbench::collision
