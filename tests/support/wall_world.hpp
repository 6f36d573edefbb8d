#pragma once
// Test support: a gtest fixture whose suite shares the wall-with-a-gap map (synthetic_map.hpp),
// written to a temporary folder and loaded once per suite.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <filesystem>

#include <string>
#include <utility>

#include "synthetic_map.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::testing {

class WallWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);  // in-process planners stay quiet
    dir_ = new TempDir();
    mapPath_ = new std::filesystem::path(writeBt(wallWithGap(), *dir_ / "wall.bt"));
    auto loaded = env::loadMap(*mapPath_);
    ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
    map_ = new env::Map(std::move(loaded.value()));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete mapPath_;
    delete dir_;
    map_ = nullptr;
    mapPath_ = nullptr;
    dir_ = nullptr;
  }

  /// An SE2 trial of `planner` on the wall map from `start` to `goal` within `timeLimit` seconds.
  static bench::TrialSpec trial(const config::BenchmarkConfig& cfg,
                                const collision::CollisionChecker& checker, std::string planner,
                                double timeLimit, const core::Pose& start, const core::Pose& goal) {
    bench::TrialSpec spec;
    spec.config = &cfg;
    spec.checker = &checker;
    spec.mapResolution = map_->resolution();
    spec.planner = std::move(planner);
    spec.timeLimit = timeLimit;
    spec.start = start;
    spec.goal = goal;
    return spec;
  }

  static inline TempDir* dir_ = nullptr;
  static inline std::filesystem::path* mapPath_ = nullptr;
  static inline env::Map* map_ = nullptr;
};

}  // namespace voxbench::testing
