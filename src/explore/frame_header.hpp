#pragma once
// Internal: the header of each frame the frame loop sends (the widgets' values, the camera, the
// frame's timings) and its pick points: for each drawn path, a pixel where a click picks it.
//
// Index:
//   widgetValue - a widget's value as the header and the widgets message carry it.
//   ScreenPath  - a drawn path projected into a frame; screenPaths() makes them.
//   pickPath    - the path a click picks; pickPoints() the header's point of each path.
//   FrameInfo   - what the header says beyond the explorer's state; frameHeader() builds it.
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxbench/ui/explorer.hpp"

namespace voxbench::explore::detail {

/// A widget's value: a JSON bool, number or (an enum's choice) string.
[[nodiscard]] nlohmann::json widgetValue(const ui::Widget& w);

/// A drawn path projected into a frame: pixels per state (none for a state behind the camera).
struct ScreenPath {
  std::string planner;
  std::vector<std::optional<glm::dvec2>> points;
};

/// The explorer's selected runs projected by its last camera into a `width` x `height` frame;
/// none while the Paths layer is off. Reads `explorer` only.
[[nodiscard]] std::vector<ScreenPath> screenPaths(ui::Explorer& explorer, int width, int height);

/// The planner of the path nearest `p` within 10 pixels, or "" when none is.
[[nodiscard]] std::string pickPath(const std::vector<ScreenPath>& paths, glm::dvec2 p);

/// For each path, the point inside the `width` x `height` frame nearest its centre where a click
/// picks that path (6 pixels from every other planner's path): {planner: [x, y]}, rounded.
/// Paths with no such point are left out.
[[nodiscard]] nlohmann::json pickPoints(const std::vector<ScreenPath>& paths, int width, int height);

/// A frame's facts that the explorer does not hold.
struct FrameInfo {
  long long seq = 0;                    // the newest client event applied
  const char* kind = "moving";          // or "sharp"
  int frame = 0;                        // frames the tab has rendered
  int viewWidth = 0, viewHeight = 0;    // the tab's view (the pick points' frame)
  int imageWidth = 0, imageHeight = 0;  // the picture sent
  double renderMs = 0, encodeMs = 0;
  bool playing = false;
  std::string_view status;  // the last error shown in the status line
};

/// The frame's header: `info`, the explorer's widget values, last camera and selected trial,
/// and the pick points of its drawn paths. Reads `explorer` only.
[[nodiscard]] nlohmann::json frameHeader(ui::Explorer& explorer, const FrameInfo& info);

}  // namespace voxbench::explore::detail
