#pragma once
// Test support: a gtest fixture whose suite shares the wall-with-a-gap map (synthetic_map.hpp),
// written to a temporary folder and loaded once per suite.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <filesystem>

#include "synthetic_map.hpp"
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

  static inline TempDir* dir_ = nullptr;
  static inline std::filesystem::path* mapPath_ = nullptr;
  static inline env::Map* map_ = nullptr;
};

}  // namespace voxbench::testing
