#include "voxbench/collision/voxel_checker.hpp"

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
