#pragma once
// voxbench::plot charts: the paper's figures drawn as 2D geometry with the ImGui draw list of a
// ui::Overlay, into the renderer's frame (so text uses the overlay's DejaVuSans font).
//
// Index:
//   Rect            - a pixel rectangle, top-left origin.
//   Axis / niceAxis() - a value range widened to "nice" tick values (1, 2, 5 x 10^k). Pure.
//   drawStatusChart()   - horizontal stacked bars of outcome counts per planner, with legend.
//   BoxChart / drawBoxChart()       - horizontal box plots per planner (+ optional reference line).
//   ProgressChart / drawProgressChart() - median lines and quartile bands over time, with legend.
//   renderChart()   - one white frame of `width` x `height` with `draw` run inside the overlay.
//
// Planner colours are ui::plannerColor(i) by the planner's index in the series given.
// Drawing functions must run inside ui::Overlay::draw(); not thread-safe (ImGui state).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/plot/figure_data.hpp"
#include "voxbench/render/image.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/ui/overlay.hpp"

namespace voxbench::plot {

/// A rectangle in pixels (x right, y down).
struct Rect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] float width() const noexcept { return x1 - x0; }
  [[nodiscard]] float height() const noexcept { return y1 - y0; }
};

/// A value range with tick positions inside it.
struct Axis {
  double min = 0.0, max = 1.0;
  std::vector<double> ticks;
  double step = 0.1;
};
/// The smallest range containing [lo, hi] whose ends are multiples of a nice step (1, 2 or 5
/// x 10^k) giving about `targetTicks` intervals. A degenerate range is widened around lo.
[[nodiscard]] Axis niceAxis(double lo, double hi, int targetTicks = 6);

/// Stacked horizontal bars of each planner's outcome counts (exact, approximate, none, crash,
/// abort), the number of runs on the axis, a legend of the outcomes shown.
void drawStatusChart(ui::Overlay& overlay, const Rect& area, const std::vector<StatusRow>& rows,
                     const std::string& title);

/// A horizontal box-plot chart.
struct BoxChart {
  std::string title;
  std::string valueLabel;               // axis label with unit, e.g. "normalized length [%]"
  std::vector<BoxSeries> series;        // top to bottom
  std::optional<double> referenceLine;  // e.g. 100 = ground truth
  std::string referenceLabel;           // legend text of the reference line
  std::optional<double> minValue;       // lower end of the axis when given (e.g. 0)
};
/// Boxes (Q1-Q3), median bar, whiskers, outlier dots and "n = k" per planner.
void drawBoxChart(ui::Overlay& overlay, const Rect& area, const BoxChart& chart);

/// A chart of curves over time.
struct ProgressChart {
  std::string title;
  std::string timeLabel = "time [s]";
  std::string valueLabel;  // e.g. "best cost [% of ground truth]"
  std::vector<ProgressCurve> curves;
  double timeLimit = 1.0;
  std::optional<double> referenceLine;
};
/// Median lines with translucent quartile bands; planners with no solution are listed as such.
void drawProgressChart(ui::Overlay& overlay, const Rect& area, const ProgressChart& chart);

/// Renders a white `width` x `height` frame whose content is drawn by `draw(overlay, area)`
/// (area = the whole frame). `renderer`'s context must be current.
[[nodiscard]] core::Result<render::Image> renderChart(
    render::Renderer& renderer, ui::Overlay& overlay, int width, int height,
    const std::function<void(ui::Overlay&, const Rect&)>& draw);

}  // namespace voxbench::plot
