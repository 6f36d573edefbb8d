#pragma once
// The app's adapters from a results database (TrialSource) to the explorer's plain data.
#include <string>

#include "trial_source.hpp"
#include "voxbench/explore/server.hpp"
#include "voxbench/plot/figure_data.hpp"

namespace voxbench::app {

/// The runs of `space` as plot samples, planners in database order (cmd_figures.cpp).
[[nodiscard]] plot::SpaceRuns spaceRuns(const TrialSource& src, const std::string& space);

/// What the explorer shows: the database `db` (`map` overriding its map), or the map alone when
/// `db` is empty (cmd_explore.cpp). An error when both are empty.
[[nodiscard]] core::Result<TrialSource> loadExploreSource(const std::string& db, const std::string& map);

/// The explorer's dataset of a loaded database: trials, metrics table rows, charts per space
/// (cmd_explore.cpp). `db` and the map path are made absolute.
[[nodiscard]] explore::Dataset exploreDataset(const TrialSource& src, const std::filesystem::path& db);

}  // namespace voxbench::app
