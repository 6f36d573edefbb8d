#pragma once
// voxbench::explore scene export: the scene script of an explorer's current view, which
// `voxbench scene` renders to the same picture.
//
// Index:
//   SceneSource      - the map and results database the script names (absolute paths).
//   sceneScriptText()- YAML: the source, the image size, one `set` of every widget, a snapshot.
// Pure and thread-safe.
#include <filesystem>
#include <string>

#include "voxbench/ui/widgets.hpp"

namespace voxbench::explore {

struct SceneSource {
  std::filesystem::path map;      // always written
  std::filesystem::path results;  // written when not empty
  std::string title;              // written when not empty
};

/// A scene script that sets every widget of `widgets` to its value and writes `snapshot`
/// at `width` x `height`. Floats are written with 17 significant digits (exact round trip).
[[nodiscard]] std::string sceneScriptText(const ui::WidgetRegistry& widgets, const SceneSource& source,
                                          int width, int height, const std::string& snapshot);

}  // namespace voxbench::explore
