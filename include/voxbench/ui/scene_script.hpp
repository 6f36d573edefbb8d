#pragma once
// voxbench::ui scene scripts: YAML that sets explorer widgets and takes pictures.
//
// Index:
//   ScriptSetting     - one `path: value` with its line.
//   ScriptStep        - set / snapshot / animate, with its line.
//   SceneScript       - the data source (map and/or results database), image size, steps.
//   parseSceneScript()     - reads a script file (paths inside resolve against its folder).
//   parseSceneScriptText() - the same from text.
//   validateSceneScript()  - applies every setting to a copy of a registry: unknown paths,
//                            wrong types and out-of-range values are errors with file:line.
//   runSceneScript()       - applies the steps to a registry and writes the pictures.
//
// Format:
//   results: ../../tests/data/small.db   # a results database (map from its vb_meta), or
//   map: ../../assets/maps/forest_gen_forest0.bt   # a map (also overrides the database's)
//   width: 1600                          # default 1600
//   height: 900                          # default 900
//   title: "..."                         # optional title drawn at the top
//   steps:
//     - set: {View/Camera/Yaw: 30, Layers/UI: false}
//     - snapshot: out.png                # relative to the output folder
//     - animate: {widget: Replay/Time, from: 0, to: 1, frames: 30, out: "frames/%04d.png"}
// Pure parsing/validation is thread-safe; runSceneScript calls `render` on the caller's thread.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/render/image.hpp"
#include "voxbench/ui/widgets.hpp"

namespace voxbench::ui {

/// `path: value` of a `set` step; `line` is 1-based in the script.
struct ScriptSetting {
  std::string path;
  WidgetValue value;
  int line = 0;
};

/// One step.
struct ScriptStep {
  enum class Kind { kSet, kSnapshot, kAnimate };
  Kind kind = Kind::kSet;
  int line = 0;
  std::vector<ScriptSetting> settings;  // kSet
  std::string out;                      // kSnapshot: file; kAnimate: printf pattern with one %d
  std::string widget;                   // kAnimate: an int or float widget
  double from = 0.0, to = 1.0;
  int frames = 2;
};

/// A parsed script. `map`/`results` are absolute or relative to the working directory.
struct SceneScript {
  std::string file;  // for messages
  std::filesystem::path map, results;
  int width = 1600, height = 900;
  std::string title;
  std::vector<ScriptStep> steps;
};

/// Parses a script file. Errors name file:line (YAML syntax, unknown keys, bad values).
[[nodiscard]] core::Result<SceneScript> parseSceneScript(const std::filesystem::path& path);
/// Parses script text; `name` is used in messages, `baseDir` resolves relative paths.
[[nodiscard]] core::Result<SceneScript> parseSceneScriptText(const std::string& text, const std::string& name,
                                                             const std::filesystem::path& baseDir);

/// Checks every step against `widgets` (a copy is modified): errors are "file:line: ...",
/// and an unknown path's error lists every valid path in its details.
[[nodiscard]] core::Status validateSceneScript(const SceneScript& script, WidgetRegistry widgets);

/// Runs the steps on `widgets`, calling `render(width, height)` for each picture and writing
/// it under `outDir` (folders are created). Returns the files written.
[[nodiscard]] core::Result<std::vector<std::filesystem::path>> runSceneScript(
    const SceneScript& script, WidgetRegistry& widgets,
    const std::function<core::Result<render::Image>(int, int)>& render, const std::filesystem::path& outDir);

/// The file name of animation frame `index` from a printf pattern such as "frames/%04d.png".
[[nodiscard]] std::string frameFileName(const std::string& pattern, int index);

}  // namespace voxbench::ui
