#pragma once
// voxbench::explore panels: the analysis panels beside the scene (a sortable metrics table of
// the shown problem, the charts of the chosen space), as widgets a scene script can set too.
//
// Index:
//   addAnalysisWidgets() - Layers/Metrics (bool), Layers/Charts (off | status | length |
//                          smoothness | cost over time), Trial/Selected (hidden: none or a
//                          planner, picked by clicking its path; its table row is highlighted).
//   drawAnalysisPanels() - draws them inside an Overlay frame (Explorer::setPanelHook).
// Not thread-safe (ImGui state).
#include <string>
#include <vector>

#include "voxbench/explore/server.hpp"
#include "voxbench/ui/overlay.hpp"
#include "voxbench/ui/widgets.hpp"

namespace voxbench::explore {

/// Registers the panels' widgets (off by default, so existing scene scripts draw as before).
void addAnalysisWidgets(ui::WidgetRegistry& widgets, const std::vector<std::string>& planners);

/// Draws the metrics table (bottom left) and the chart (bottom right) of a `width` x `height`
/// frame for the problem and space the widgets select.
void drawAnalysisPanels(ui::Overlay& overlay, const ui::WidgetRegistry& widgets, const Dataset& dataset,
                        int width, int height);

}  // namespace voxbench::explore
