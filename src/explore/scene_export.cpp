// The scene script of the current widget values.
#include "voxbench/explore/scene_export.hpp"

#include <cstdio>
#include <sstream>

namespace voxbench::explore {
namespace {

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string value(const ui::Widget& w) {
  switch (w.type) {
    case ui::WidgetType::kBool:
      return w.boolValue ? "true" : "false";
    case ui::WidgetType::kInt:
      return std::to_string(w.intValue);
    case ui::WidgetType::kFloat: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", w.floatValue);
      std::string s = buf;
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    case ui::WidgetType::kEnum:
      return quoted(w.choices[w.enumIndex]);
  }
  return "null";
}

}  // namespace

std::string sceneScriptText(const ui::WidgetRegistry& widgets, const SceneSource& source, int width,
                            int height, const std::string& snapshot) {
  std::ostringstream out;
  out << "# Saved by voxbench explore: `voxbench scene THIS.yaml` renders this view.\n";
  if (!source.results.empty()) out << "results: " << quoted(source.results.string()) << "\n";
  out << "map: " << quoted(source.map.string()) << "\n";
  out << "width: " << width << "\nheight: " << height << "\n";
  if (!source.title.empty()) out << "title: " << quoted(source.title) << "\n";
  out << "steps:\n  - set:\n";
  for (const ui::Widget& w : widgets.widgets()) out << "      " << quoted(w.path) << ": " << value(w) << "\n";
  out << "  - snapshot: " << quoted(snapshot) << "\n";
  return out.str();
}

}  // namespace voxbench::explore
