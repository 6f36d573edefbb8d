// Scene scripts: YAML (yaml-cpp) -> steps, validated against the widget registry.
#include "voxbench/ui/scene_script.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "voxbench/config/yaml_guard.hpp"
#include "voxbench/render/image.hpp"

namespace voxbench::ui {
namespace {

struct Ctx {
  std::string name;
  std::filesystem::path baseDir;
  std::vector<std::string> errors;

  std::string at(const YAML::Node& n) const { return name + ":" + std::to_string(n.Mark().line + 1); }
  void error(const YAML::Node& n, const std::string& msg) { errors.push_back(at(n) + ": " + msg); }
};

// A YAML scalar as a widget value: quoted -> string; true/false -> bool; integer; number; text.
WidgetValue scalarValue(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  long long i = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec == std::errc() && p == s.data() + s.size()) return i;
  try {
    std::size_t used = 0;
    const double d = std::stod(s, &used);
    if (used == s.size()) return d;
  } catch (const std::exception&) {
  }
  return s;
}

bool number(Ctx& c, const YAML::Node& n, const std::string& key, double& out) {
  if (!n.IsScalar()) {
    c.error(n, key + ": expected a number");
    return false;
  }
  const WidgetValue v = scalarValue(n);
  if (const auto* i = std::get_if<long long>(&v)) {
    out = static_cast<double>(*i);
  } else if (const auto* d = std::get_if<double>(&v)) {
    out = *d;
  } else {
    c.error(n, key + ": expected a number, got '" + n.Scalar() + "'");
    return false;
  }
  return true;
}

bool integer(Ctx& c, const YAML::Node& n, const std::string& key, int& out, int lo, int hi) {
  if (!n.IsScalar()) {
    c.error(n, key + ": expected an integer");
    return false;
  }
  const WidgetValue v = scalarValue(n);
  const auto* i = std::get_if<long long>(&v);
  if (!i || *i < lo || *i > hi) {
    c.error(n, key + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "], got '" + n.Scalar() + "'");
    return false;
  }
  out = static_cast<int>(*i);
  return true;
}

bool text(Ctx& c, const YAML::Node& n, const std::string& key, std::string& out) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    c.error(n, key + ": expected a non-empty string");
    return false;
  }
  out = n.Scalar();
  return true;
}

std::filesystem::path resolve(const Ctx& c, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : (c.baseDir / path).lexically_normal();
}

void parseSettings(Ctx& c, const YAML::Node& n, std::vector<ScriptSetting>& out) {
  if (!n.IsMap()) {
    c.error(n, "set: expected a map of widget paths to values, e.g. {View/Camera/Yaw: 30}");
    return;
  }
  for (const auto& kv : n) {
    if (!kv.second.IsScalar()) {
      c.error(kv.second, kv.first.Scalar() + ": expected a single value");
      continue;
    }
    out.push_back({kv.first.Scalar(), scalarValue(kv.second), kv.first.Mark().line + 1});
  }
}

const std::regex kFramePattern(R"([^%]*%0?\d*d[^%]*)");

void parseStep(Ctx& c, const YAML::Node& n, std::vector<ScriptStep>& steps) {
  if (!n.IsMap() || n.size() != 1) {
    c.error(n, "a step is one of `set: {...}`, `snapshot: FILE.png`, `animate: {...}`");
    return;
  }
  const auto kv = *n.begin();
  const std::string kind = kv.first.Scalar();
  ScriptStep s;
  s.line = kv.first.Mark().line + 1;
  if (kind == "set") {
    s.kind = ScriptStep::Kind::kSet;
    parseSettings(c, kv.second, s.settings);
  } else if (kind == "snapshot") {
    s.kind = ScriptStep::Kind::kSnapshot;
    if (!text(c, kv.second, "snapshot", s.out)) return;
  } else if (kind == "animate") {
    s.kind = ScriptStep::Kind::kAnimate;
    const YAML::Node& a = kv.second;
    if (!a.IsMap()) {
      c.error(a, "animate: expected {widget: PATH, from: A, to: B, frames: N, out: \"dir/%04d.png\"}");
      return;
    }
    bool ok = true;
    for (const auto& e : a) {
      const std::string key = e.first.Scalar();
      if (key == "widget") {
        ok = text(c, e.second, "animate.widget", s.widget) && ok;
      } else if (key == "from") {
        ok = number(c, e.second, "animate.from", s.from) && ok;
      } else if (key == "to") {
        ok = number(c, e.second, "animate.to", s.to) && ok;
      } else if (key == "frames") {
        ok = integer(c, e.second, "animate.frames", s.frames, 1, 100000) && ok;
      } else if (key == "out") {
        ok = text(c, e.second, "animate.out", s.out) && ok;
        if (ok && !std::regex_match(s.out, kFramePattern)) {
          c.error(e.second,
                  "animate.out: '" + s.out + "' must contain exactly one %d (e.g. frames/%04d.png)");
          ok = false;
        }
      } else {
        c.error(e.first, "animate: unknown key '" + key + "' (valid: widget, from, to, frames, out)");
        ok = false;
      }
    }
    if (ok && (s.widget.empty() || s.out.empty())) {
      c.error(a, "animate: `widget` and `out` are required");
      ok = false;
    }
    if (!ok) return;
  } else {
    c.error(kv.first, "unknown step '" + kind + "' (valid: set, snapshot, animate)");
    return;
  }
  steps.push_back(std::move(s));
}

}  // namespace

std::string frameFileName(const std::string& pattern, int index) {
  std::vector<char> buf(pattern.size() + 32);
  std::snprintf(buf.data(), buf.size(), pattern.c_str(), index);  // pattern checked by the parser
  return buf.data();
}

core::Result<SceneScript> parseSceneScriptText(const std::string& textIn, const std::string& name,
                                               const std::filesystem::path& baseDir) {
  Ctx c{name, baseDir, {}};
  YAML::Node root;
  if (const auto refusal = config::refuseUnreadableYaml(textIn)) {
    return core::Error{name + (refusal->line > 0 ? ":" + std::to_string(refusal->line) : "") +
                       ": YAML syntax error: " + refusal->message};
  }
  try {
    root = YAML::Load(textIn);
  } catch (const YAML::Exception& e) {
    return core::Error{name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg};
  }
  SceneScript script;
  script.file = name;
  if (!root.IsMap())
    return core::Error{name + ": a scene script is a YAML map (results/map, width, height, steps)"};
  try {
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      std::string s;
      if (key == "results") {
        if (text(c, kv.second, key, s)) script.results = resolve(c, s);
      } else if (key == "map") {
        if (text(c, kv.second, key, s)) script.map = resolve(c, s);
      } else if (key == "title") {
        text(c, kv.second, key, script.title);
      } else if (key == "width") {
        integer(c, kv.second, key, script.width, 16, 16384);
      } else if (key == "height") {
        integer(c, kv.second, key, script.height, 16, 16384);
      } else if (key == "steps") {
        if (!kv.second.IsSequence()) {
          c.error(kv.second, "steps: expected a list of steps");
          continue;
        }
        for (const auto& step : kv.second) parseStep(c, step, script.steps);
      } else {
        c.error(kv.first, "unknown key '" + key + "' (valid: results, map, title, width, height, steps)");
      }
    }
  } catch (const YAML::Exception& e) {
    c.errors.push_back(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (script.map.empty() && script.results.empty()) {
    c.errors.push_back(name + ": give `results: DB` and/or `map: FILE`");
  }
  if (!c.errors.empty()) {
    core::Error e{c.errors.front()};
    e.details.assign(c.errors.begin() + 1, c.errors.end());
    return e;
  }
  return script;
}

core::Result<SceneScript> parseSceneScript(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return core::Error{path.string() + ": cannot open scene script"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSceneScriptText(ss.str(), path.string(), path.parent_path());
}

namespace {

core::Status applySettings(const SceneScript& script, const ScriptStep& step, WidgetRegistry& widgets) {
  for (const auto& s : step.settings) {
    if (auto st = widgets.set(s.path, s.value); !st) {
      core::Error e = st.error();
      e.message = script.file + ":" + std::to_string(s.line) + ": " + e.message;
      return e;
    }
  }
  return {};
}

// Checks the animated widget and the range; sets it to `to` (where the animation ends).
core::Status checkAnimate(const SceneScript& script, const ScriptStep& step, WidgetRegistry& widgets) {
  const std::string where = script.file + ":" + std::to_string(step.line) + ": animate: ";
  const Widget* w = widgets.find(step.widget);
  if (!w) {
    core::Error e{where + "unknown widget '" + step.widget + "'; valid paths are:"};
    e.details = widgets.describePaths();
    return e;
  }
  if (w->type != WidgetType::kFloat && w->type != WidgetType::kInt) {
    return core::Error{where + step.widget + " is " + w->describeDomain() +
                       "; only int and float widgets animate"};
  }
  for (double v : {step.from, step.to}) {
    const WidgetValue value =
        w->type == WidgetType::kInt ? WidgetValue(static_cast<long long>(std::llround(v))) : WidgetValue(v);
    if (auto st = widgets.set(step.widget, value); !st) return core::Error{where + st.error().message};
  }
  return {};
}

double frameValue(const ScriptStep& step, int k) {
  return step.frames <= 1 ? step.to : step.from + (step.to - step.from) * k / (step.frames - 1);
}

}  // namespace

core::Status validateSceneScript(const SceneScript& script, WidgetRegistry widgets) {
  for (const auto& step : script.steps) {
    if (step.kind == ScriptStep::Kind::kSet) {
      if (auto st = applySettings(script, step, widgets); !st) return st;
    } else if (step.kind == ScriptStep::Kind::kAnimate) {
      if (auto st = checkAnimate(script, step, widgets); !st) return st;
    }
  }
  return {};
}

core::Result<std::vector<std::filesystem::path>> runSceneScript(
    const SceneScript& script, WidgetRegistry& widgets,
    const std::function<core::Result<render::Image>(int, int)>& render, const std::filesystem::path& outDir) {
  if (auto st = validateSceneScript(script, widgets); !st) return st.error();
  std::vector<std::filesystem::path> written;
  auto shoot = [&](const std::filesystem::path& file, int line) -> core::Status {
    std::error_code ec;
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
    auto image = render(script.width, script.height);
    if (!image)
      return core::Error{script.file + ":" + std::to_string(line) + ": " + image.error().message,
                         image.error().details};
    if (auto st = render::writePng(*image, file); !st) return st;
    written.push_back(file);
    return {};
  };
  for (const auto& step : script.steps) {
    switch (step.kind) {
      case ScriptStep::Kind::kSet:
        if (auto st = applySettings(script, step, widgets); !st) return st.error();
        break;
      case ScriptStep::Kind::kSnapshot:
        if (auto st = shoot(outDir / step.out, step.line); !st) return st.error();
        break;
      case ScriptStep::Kind::kAnimate: {
        const Widget* w = widgets.find(step.widget);
        for (int k = 0; k < step.frames; ++k) {
          const double v = frameValue(step, k);
          const WidgetValue value = w->type == WidgetType::kInt
                                        ? WidgetValue(static_cast<long long>(std::llround(v)))
                                        : WidgetValue(v);
          if (auto st = widgets.set(step.widget, value); !st) return st.error();
          if (auto st = shoot(outDir / frameFileName(step.out, k), step.line); !st) return st.error();
        }
        break;
      }
    }
  }
  return written;
}

}  // namespace voxbench::ui
