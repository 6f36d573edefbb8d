#pragma once
// voxbench::ui widget registry: the scene state as named ImGui widgets.
//
// Index:
//   WidgetType     - bool (checkbox), int / float (slider with range), enum (combo).
//   WidgetValue    - a value a script or a person gives: bool, integer, number or text.
//   Widget         - path ("View/Camera/Yaw"), type, current value, range or choices.
//   WidgetRegistry - ordered widgets; typed getters; set() validates type and range;
//                    drawPanels() draws them as real ImGui widgets, one panel per first path
//                    segment ("View", "Layers", "Trial", "Replay").
//
// A registry is plain data (copyable, so a script can be validated on a copy). Not thread-safe.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/render/color.hpp"

namespace voxbench::ui {

enum class WidgetType { kBool, kInt, kFloat, kEnum };
/// "bool", "int", "float", "enum".
[[nodiscard]] const char* widgetTypeName(WidgetType t) noexcept;

/// A value to set: YAML scalars map to bool (true/false), long long, double or string.
using WidgetValue = std::variant<bool, long long, double, std::string>;

/// One widget. `min`/`max` bound int and float widgets; `choices` are an enum's values.
struct Widget {
  std::string path;
  WidgetType type = WidgetType::kBool;
  bool boolValue = false;
  long long intValue = 0;
  double floatValue = 0.0;
  std::size_t enumIndex = 0;
  double min = 0.0, max = 1.0;
  std::vector<std::string> choices;
  std::string help;                  // tooltip / error hint
  render::Color swatch{0, 0, 0, 0};  // drawn before the label when alpha > 0 (planner colours)
  bool hidden = false;               // set by scripts and code (camera drags), not drawn in panels

  /// "bool", "int in [0, 3]", "float in [-180, 180]", "one of orbit, top, fit".
  [[nodiscard]] std::string describeDomain() const;
};

/// The widgets of a scene, in insertion order.
class WidgetRegistry {
 public:
  /// Adds a widget; asserts the path is new and non-empty (programmer error).
  Widget& addBool(std::string path, bool value, std::string help = {});
  Widget& addInt(std::string path, long long value, long long min, long long max, std::string help = {});
  Widget& addFloat(std::string path, double value, double min, double max, std::string help = {});
  Widget& addEnum(std::string path, std::vector<std::string> choices, std::size_t index,
                  std::string help = {});

  /// The widget at `path`, or null.
  [[nodiscard]] const Widget* find(std::string_view path) const;
  [[nodiscard]] Widget* find(std::string_view path);
  /// All widgets in order.
  [[nodiscard]] const std::vector<Widget>& widgets() const noexcept { return widgets_; }
  /// Every path, one per line with its domain (for "valid paths are ..." messages).
  [[nodiscard]] std::vector<std::string> describePaths() const;

  /// Sets a widget. Errors (message without location; callers prefix file:line): unknown path
  /// (details list every valid path), wrong value type, value out of range or not a choice.
  /// An integer given to a float widget is accepted.
  [[nodiscard]] core::Status set(std::string_view path, const WidgetValue& value);

  /// Typed reads; assert the path exists with that type (programmer error).
  [[nodiscard]] bool getBool(std::string_view path) const;
  [[nodiscard]] long long getInt(std::string_view path) const;
  [[nodiscard]] double getFloat(std::string_view path) const;
  [[nodiscard]] const std::string& getEnum(std::string_view path) const;

  /// Draws one ImGui window per first path segment with Checkbox / SliderInt / SliderFloat /
  /// Combo widgets labelled by the rest of the path, stacked from (x, y) downwards at the left;
  /// panels named in `rightColumn` stack at the right edge of a `width` wide frame instead.
  /// Edits made through ImGui are written back. Call inside an ImGui frame.
  void drawPanels(float width, float x, float y, const std::vector<std::string>& rightColumn = {});

 private:
  Widget& add(Widget w);
  std::vector<Widget> widgets_;
};

}  // namespace voxbench::ui
