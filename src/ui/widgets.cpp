// The widget registry and its ImGui panels.
#include "voxbench/ui/widgets.hpp"

#include <imgui.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>

namespace voxbench::ui {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string valueText(const WidgetValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) return fmt(*d);
  return "'" + std::get<std::string>(v) + "'";
}

const char* valueTypeName(const WidgetValue& v) {
  if (std::holds_alternative<bool>(v)) return "a bool";
  if (std::holds_alternative<long long>(v)) return "an integer";
  if (std::holds_alternative<double>(v)) return "a number";
  return "a string";
}

std::string firstSegment(const std::string& path) {
  return path.substr(0, path.find('/'));
}
std::string restOfPath(const std::string& path) {
  const auto slash = path.find('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

const char* widgetTypeName(WidgetType t) noexcept {
  switch (t) {
    case WidgetType::kBool:
      return "bool";
    case WidgetType::kInt:
      return "int";
    case WidgetType::kFloat:
      return "float";
    case WidgetType::kEnum:
      return "enum";
  }
  return "?";
}

std::string Widget::describeDomain() const {
  switch (type) {
    case WidgetType::kBool:
      return "bool (true/false)";
    case WidgetType::kInt:
      return "int in [" + fmt(min) + ", " + fmt(max) + "]";
    case WidgetType::kFloat:
      return "float in [" + fmt(min) + ", " + fmt(max) + "]";
    case WidgetType::kEnum: {
      std::string s = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
  }
  return {};
}

Widget& WidgetRegistry::add(Widget w) {
  assert(!w.path.empty());
  assert(find(w.path) == nullptr);
  widgets_.push_back(std::move(w));
  return widgets_.back();
}

Widget& WidgetRegistry::addBool(std::string path, bool value, std::string help) {
  Widget w;
  w.path = std::move(path);
  w.type = WidgetType::kBool;
  w.boolValue = value;
  w.help = std::move(help);
  return add(std::move(w));
}

Widget& WidgetRegistry::addInt(std::string path, long long value, long long min, long long max,
                               std::string help) {
  Widget w;
  w.path = std::move(path);
  w.type = WidgetType::kInt;
  w.intValue = value;
  w.min = static_cast<double>(min);
  w.max = static_cast<double>(max);
  w.help = std::move(help);
  return add(std::move(w));
}

Widget& WidgetRegistry::addFloat(std::string path, double value, double min, double max, std::string help) {
  Widget w;
  w.path = std::move(path);
  w.type = WidgetType::kFloat;
  w.floatValue = value;
  w.min = min;
  w.max = max;
  w.help = std::move(help);
  return add(std::move(w));
}

Widget& WidgetRegistry::addEnum(std::string path, std::vector<std::string> choices, std::size_t index,
                                std::string help) {
  assert(index < choices.size());
  Widget w;
  w.path = std::move(path);
  w.type = WidgetType::kEnum;
  w.choices = std::move(choices);
  w.enumIndex = index;
  w.help = std::move(help);
  return add(std::move(w));
}

const Widget* WidgetRegistry::find(std::string_view path) const {
  for (const auto& w : widgets_) {
    if (w.path == path) return &w;
  }
  return nullptr;
}

Widget* WidgetRegistry::find(std::string_view path) {
  return const_cast<Widget*>(static_cast<const WidgetRegistry*>(this)->find(path));
}

std::vector<std::string> WidgetRegistry::describePaths() const {
  std::vector<std::string> out;
  for (const auto& w : widgets_) out.push_back(w.path + ": " + w.describeDomain());
  return out;
}

core::Status WidgetRegistry::set(std::string_view path, const WidgetValue& value) {
  Widget* w = find(path);
  if (!w) {
    core::Error e{"unknown widget '" + std::string(path) + "'; valid paths are:"};
    e.details = describePaths();
    return e;
  }
  const std::string where = w->path + ": ";
  auto wrongType = [&] {
    return core::Error{where + "expected " + w->describeDomain() + ", got " + valueTypeName(value) + " " +
                       valueText(value)};
  };
  switch (w->type) {
    case WidgetType::kBool:
      if (!std::holds_alternative<bool>(value)) return wrongType();
      w->boolValue = std::get<bool>(value);
      return {};
    case WidgetType::kInt: {
      if (!std::holds_alternative<long long>(value)) return wrongType();
      const long long v = std::get<long long>(value);
      if (static_cast<double>(v) < w->min || static_cast<double>(v) > w->max) {
        return core::Error{where + valueText(value) + " is out of range: expected " + w->describeDomain()};
      }
      w->intValue = v;
      return {};
    }
    case WidgetType::kFloat: {
      double v = 0;
      if (const long long* i = std::get_if<long long>(&value)) {
        v = static_cast<double>(*i);
      } else if (const double* d = std::get_if<double>(&value)) {
        v = *d;
      } else {
        return wrongType();
      }
      if (!std::isfinite(v) || v < w->min || v > w->max) {
        return core::Error{where + valueText(value) + " is out of range: expected " + w->describeDomain()};
      }
      w->floatValue = v;
      return {};
    }
    case WidgetType::kEnum: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return wrongType();
      const auto it = std::find(w->choices.begin(), w->choices.end(), *s);
      if (it == w->choices.end()) {
        return core::Error{where + valueText(value) + " is not a choice: expected " + w->describeDomain()};
      }
      w->enumIndex = static_cast<std::size_t>(it - w->choices.begin());
      return {};
    }
  }
  return {};
}

bool WidgetRegistry::getBool(std::string_view path) const {
  const Widget* w = find(path);
  assert(w && w->type == WidgetType::kBool);
  return w->boolValue;
}

long long WidgetRegistry::getInt(std::string_view path) const {
  const Widget* w = find(path);
  assert(w && w->type == WidgetType::kInt);
  return w->intValue;
}

double WidgetRegistry::getFloat(std::string_view path) const {
  const Widget* w = find(path);
  assert(w && w->type == WidgetType::kFloat);
  return w->floatValue;
}

const std::string& WidgetRegistry::getEnum(std::string_view path) const {
  const Widget* w = find(path);
  assert(w && w->type == WidgetType::kEnum);
  return w->choices[w->enumIndex];
}

void WidgetRegistry::drawPanels(float width, float x, float y, const std::vector<std::string>& rightColumn) {
  std::vector<std::string> panels;
  for (const auto& w : widgets_) {
    const std::string s = firstSegment(w.path);
    if (std::find(panels.begin(), panels.end(), s) == panels.end()) panels.push_back(s);
  }
  const ImGuiWindowFlags flags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoFocusOnAppearing;
  float leftY = y, rightY = y;
  const float pad = ImGui::GetFontSize() * 0.5f;
  for (const auto& panel : panels) {
    const bool right = std::find(rightColumn.begin(), rightColumn.end(), panel) != rightColumn.end();
    float& cy = right ? rightY : leftY;
    ImGui::SetNextWindowPos(ImVec2(right ? width - x : x, cy), ImGuiCond_Always,
                            ImVec2(right ? 1.0f : 0.0f, 0.0f));
    // A focused panel's title looks like the others: a picture must not depend on the last click.
    ImGui::PushStyleColor(ImGuiCol_TitleBgActive, ImGui::GetStyleColorVec4(ImGuiCol_TitleBg));
    ImGui::Begin(panel.c_str(), nullptr, flags);
    ImGui::PopStyleColor();
    // Panels read at 13 px or 0.7 of the overlay font, whichever is larger.
    ImGui::SetWindowFontScale(std::min(1.0f, std::max(0.7f, 13.0f / ImGui::GetFontSize())));
    ImGui::PushItemWidth(ImGui::GetFontSize() * 9.0f);
    for (auto& w : widgets_) {
      if (firstSegment(w.path) != panel || w.hidden) continue;
      const std::string label = restOfPath(w.path);
      if (w.swatch.a > 0) {
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const float s = ImGui::GetFrameHeight();
        ImGui::GetWindowDrawList()->AddRectFilled(
            ImVec2(p.x, p.y + s * 0.2f), ImVec2(p.x + s * 0.6f, p.y + s * 0.8f),
            ImGui::ColorConvertFloat4ToU32(ImVec4(w.swatch.r, w.swatch.g, w.swatch.b, 1.0f)));
        ImGui::Dummy(ImVec2(s * 0.6f, s));
        ImGui::SameLine();
      }
      switch (w.type) {
        case WidgetType::kBool:
          ImGui::Checkbox(label.c_str(), &w.boolValue);
          break;
        case WidgetType::kInt: {
          int v = static_cast<int>(w.intValue);
          if (ImGui::SliderInt(label.c_str(), &v, static_cast<int>(w.min), static_cast<int>(w.max)))
            w.intValue = v;
          break;
        }
        case WidgetType::kFloat: {
          float v = static_cast<float>(w.floatValue);
          if (ImGui::SliderFloat(label.c_str(), &v, static_cast<float>(w.min), static_cast<float>(w.max),
                                 "%.2f")) {
            w.floatValue = v;
          }
          break;
        }
        case WidgetType::kEnum: {
          int v = static_cast<int>(w.enumIndex);
          std::vector<const char*> items;
          for (const auto& c : w.choices) items.push_back(c.c_str());
          if (ImGui::Combo(label.c_str(), &v, items.data(), static_cast<int>(items.size()))) {
            w.enumIndex = static_cast<std::size_t>(v);
          }
          break;
        }
      }
    }
    ImGui::PopItemWidth();
    cy += ImGui::GetWindowHeight() + pad;
    ImGui::End();
  }
}

}  // namespace voxbench::ui
