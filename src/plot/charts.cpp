// Figure drawing with ImGui draw lists: text, axes, bars, boxes and curves in pixels.
#include "voxbench/plot/charts.hpp"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "voxbench/render/color.hpp"
#include "voxbench/ui/explorer.hpp"

namespace voxbench::plot {
namespace {

constexpr ImU32 kInk = IM_COL32(25, 25, 25, 255);
constexpr ImU32 kGrey = IM_COL32(110, 110, 110, 255);
constexpr ImU32 kGrid = IM_COL32(225, 225, 225, 255);
constexpr ImU32 kRefColor = IM_COL32(200, 30, 30, 255);

ImU32 col(const render::Color& c, float alpha = -1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha < 0 ? c.a : alpha));
}

render::Color outcomeColor(Outcome o) {
  switch (o) {
    case Outcome::kExact:
      return render::rgb(0, 158, 115);
    case Outcome::kApproximate:
      return render::rgb(230, 159, 0);
    case Outcome::kNone:
      return render::rgb(200, 200, 200);
    case Outcome::kCrash:
      return render::rgb(213, 94, 0);
    case Outcome::kAbort:
      return render::rgb(204, 121, 167);
  }
  return {};
}

enum class Align { kLeft, kCenter, kRight };

// Draws `text` at size `size` anchored at `pos`: horizontally by `align`, vertically centred.
ImVec2 text(ImDrawList& dl, float size, ImVec2 pos, ImU32 color, const std::string& s,
            Align align = Align::kLeft) {
  ImFont* font = ImGui::GetFont();
  const ImVec2 sz = font->CalcTextSizeA(size, FLT_MAX, 0.0f, s.c_str());
  float x = pos.x;
  if (align == Align::kCenter) x -= sz.x / 2;
  if (align == Align::kRight) x -= sz.x;
  dl.AddText(font, size, ImVec2(std::round(x), std::round(pos.y - sz.y / 2)), color, s.c_str());
  return sz;
}

float textWidth(float size, const std::string& s) {
  return ImGui::GetFont()->CalcTextSizeA(size, FLT_MAX, 0.0f, s.c_str()).x;
}

// Text rotated 90 degrees counter-clockwise (reading bottom to top), centred at `centre`.
void verticalText(ImDrawList& dl, float size, ImVec2 centre, ImU32 color, const std::string& s) {
  // Drawn horizontally where no glyph is clipped (the display centre), then rotated into place.
  const ImVec2 drawAt(ImGui::GetIO().DisplaySize.x / 2, ImGui::GetIO().DisplaySize.y / 2);
  const int first = dl.VtxBuffer.Size;
  text(dl, size, drawAt, color, s, Align::kCenter);
  for (int i = first; i < dl.VtxBuffer.Size; ++i) {
    ImVec2& p = dl.VtxBuffer[i].pos;
    const float dx = p.x - drawAt.x, dy = p.y - drawAt.y;
    p = ImVec2(centre.x + dy, centre.y - dx);
  }
}

std::string formatTick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// Maps values of `axis` to pixels [p0, p1].
struct Scale {
  Axis axis;
  float p0 = 0, p1 = 1;
  [[nodiscard]] float operator()(double v) const {
    return p0 + static_cast<float>((v - axis.min) / (axis.max - axis.min)) * (p1 - p0);
  }
};

void title(ImDrawList& dl, float f, const Rect& area, const std::string& s) {
  text(dl, f * 1.25f, ImVec2((area.x0 + area.x1) / 2, area.y0 + f * 1.1f), kInk, s, Align::kCenter);
}

// Vertical grid lines, tick labels below the plot and the axis label.
void valueAxisX(ImDrawList& dl, float f, const Rect& plotArea, const Scale& x, const std::string& label) {
  for (double t : x.axis.ticks) {
    const float px = x(t);
    dl.AddLine(ImVec2(px, plotArea.y0), ImVec2(px, plotArea.y1), kGrid, 1.0f);
    dl.AddLine(ImVec2(px, plotArea.y1), ImVec2(px, plotArea.y1 + f * 0.3f), kInk, 1.5f);
    text(dl, f, ImVec2(px, plotArea.y1 + f * 0.95f), kInk, formatTick(t, x.axis.step), Align::kCenter);
  }
  text(dl, f, ImVec2((plotArea.x0 + plotArea.x1) / 2, plotArea.y1 + f * 2.3f), kInk, label, Align::kCenter);
}

void frame(ImDrawList& dl, const Rect& r) {
  dl.AddRect(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), kInk, 0.0f, 0, 1.5f);
}

// Planner names right-aligned left of the plot, one per row band; returns the band height.
float plannerRows(ImDrawList& dl, float f, const Rect& plotArea, const std::vector<std::string>& names) {
  const float band = plotArea.height() / static_cast<float>(std::max<std::size_t>(1, names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const float cy = plotArea.y0 + band * (static_cast<float>(i) + 0.5f);
    text(dl, f, ImVec2(plotArea.x0 - f * 0.5f, cy), kInk, names[i], Align::kRight);
    if (i % 2 == 1) {
      dl.AddRectFilled(ImVec2(plotArea.x0, cy - band / 2), ImVec2(plotArea.x1, cy + band / 2),
                       IM_COL32(246, 246, 246, 255));
    }
  }
  return band;
}

float maxWidth(float f, const std::vector<std::string>& names) {
  float w = 0;
  for (const auto& n : names) w = std::max(w, textWidth(f, n));
  return w;
}

// A horizontal legend row centred at y: swatch + label per item.
void legendRow(ImDrawList& dl, float f, float cx, float y,
               const std::vector<std::pair<std::string, ImU32>>& items, bool lines = false) {
  float total = 0;
  for (const auto& [label, c] : items) total += f * 1.6f + textWidth(f, label) + f * 1.2f;
  float x = cx - total / 2;
  for (const auto& [label, c] : items) {
    if (lines) {
      dl.AddLine(ImVec2(x, y), ImVec2(x + f * 1.2f, y), c, std::max(2.0f, f * 0.18f));
    } else {
      dl.AddRectFilled(ImVec2(x, y - f * 0.4f), ImVec2(x + f * 1.2f, y + f * 0.4f), c);
      dl.AddRect(ImVec2(x, y - f * 0.4f), ImVec2(x + f * 1.2f, y + f * 0.4f), kGrey);
    }
    x += f * 1.6f;
    text(dl, f, ImVec2(x, y), kInk, label);
    x += textWidth(f, label) + f * 1.2f;
  }
}

}  // namespace

Axis niceAxis(double lo, double hi, int targetTicks) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) {
    const double pad = std::max(std::abs(lo) * 0.1, 1.0);
    lo -= pad, hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, targetTicks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw * (1 - 1e-9)) break;
  }
  Axis a;
  a.step = step;
  a.min = std::floor(lo / step + 1e-9) * step;
  a.max = std::ceil(hi / step - 1e-9) * step;
  for (double t = a.min; t <= a.max + step * 1e-6; t += step)
    a.ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return a;
}

void drawStatusChart(ui::Overlay& overlay, const Rect& area, const std::vector<StatusRow>& rows,
                     const std::string& chartTitle) {
  ImDrawList& dl = overlay.drawList();
  const float f = overlay.fontSize();
  std::vector<std::string> names;
  int maxTotal = 1;
  std::array<bool, kOutcomeCount> present{true, true, true, false, false};
  for (const auto& r : rows) {
    names.push_back(r.planner);
    maxTotal = std::max(maxTotal, r.total());
    for (std::size_t k = 0; k < kOutcomeCount; ++k) present[k] = present[k] || r.counts[k] > 0;
  }
  title(dl, f, area, chartTitle);
  std::vector<std::pair<std::string, ImU32>> items;
  for (std::size_t k = 0; k < kOutcomeCount; ++k) {
    if (present[k])
      items.emplace_back(outcomeName(static_cast<Outcome>(k)), col(outcomeColor(static_cast<Outcome>(k))));
  }
  legendRow(dl, f, (area.x0 + area.x1) / 2, area.y0 + f * 2.8f, items);

  const Rect plot{area.x0 + maxWidth(f, names) + f * 1.5f, area.y0 + f * 4.2f, area.x1 - f * 1.5f,
                  area.y1 - f * 3.3f};
  const float band = plannerRows(dl, f, plot, names);
  Axis axis = niceAxis(0.0, maxTotal, std::min(maxTotal, 8));
  if (axis.step < 1.0) axis = niceAxis(0.0, maxTotal, 1);
  const Scale x{axis, plot.x0, plot.x1};
  valueAxisX(dl, f, plot, x, "runs");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const float cy = plot.y0 + band * (static_cast<float>(i) + 0.5f);
    const float h = std::min(band * 0.36f, f * 1.2f);
    int acc = 0;
    for (std::size_t k = 0; k < kOutcomeCount; ++k) {
      const int c = rows[i].counts[k];
      if (c == 0) continue;
      const float xa = x(acc), xb = x(acc + c);
      dl.AddRectFilled(ImVec2(xa, cy - h), ImVec2(xb, cy + h), col(outcomeColor(static_cast<Outcome>(k))));
      dl.AddRect(ImVec2(xa, cy - h), ImVec2(xb, cy + h), IM_COL32(255, 255, 255, 255), 0.0f, 0, 1.0f);
      const std::string label = std::to_string(c);
      if (textWidth(f * 0.85f, label) + f * 0.4f < xb - xa) {
        const ImU32 tc =
            static_cast<Outcome>(k) == Outcome::kNone || static_cast<Outcome>(k) == Outcome::kApproximate
                ? kInk
                : IM_COL32(255, 255, 255, 255);
        text(dl, f * 0.85f, ImVec2((xa + xb) / 2, cy), tc, label, Align::kCenter);
      }
      acc += c;
    }
  }
  frame(dl, plot);
}

void drawBoxChart(ui::Overlay& overlay, const Rect& area, const BoxChart& chart) {
  ImDrawList& dl = overlay.drawList();
  const float f = overlay.fontSize();
  std::vector<std::string> names;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : chart.series) {
    names.push_back(s.planner);
    if (s.stats.n == 0) continue;
    lo = std::min(lo, s.stats.min);
    hi = std::max(hi, s.stats.max);
  }
  if (chart.referenceLine) lo = std::min(lo, *chart.referenceLine), hi = std::max(hi, *chart.referenceLine);
  if (chart.minValue) lo = std::min(lo, *chart.minValue);
  if (!std::isfinite(lo)) lo = chart.minValue.value_or(0.0), hi = lo + 1.0;
  title(dl, f, area, chart.title);
  const bool legend = chart.referenceLine.has_value() && !chart.referenceLabel.empty();
  const float top = area.y0 + (legend ? f * 4.2f : f * 2.8f);
  if (legend)
    legendRow(dl, f, (area.x0 + area.x1) / 2, area.y0 + f * 2.8f, {{chart.referenceLabel, kRefColor}}, true);
  const float nWidth = textWidth(f * 0.85f, "n = 000") + f;
  const Rect plot{area.x0 + maxWidth(f, names) + f * 1.5f, top, area.x1 - nWidth - f, area.y1 - f * 3.3f};
  const float band = plannerRows(dl, f, plot, names);
  const Scale x{niceAxis(lo, hi, 8), plot.x0, plot.x1};
  valueAxisX(dl, f, plot, x, chart.valueLabel);
  if (chart.referenceLine) {
    const float px = x(*chart.referenceLine);
    dl.AddLine(ImVec2(px, plot.y0), ImVec2(px, plot.y1), kRefColor, std::max(1.5f, f * 0.1f));
  }
  const float lw = std::max(1.5f, f * 0.09f);
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto& s = chart.series[i];
    const float cy = plot.y0 + band * (static_cast<float>(i) + 0.5f);
    const float h = std::min(band * 0.34f, f * 1.1f);
    text(dl, f * 0.85f, ImVec2(plot.x1 + f * 0.5f, cy), kGrey, "n = " + std::to_string(s.stats.n));
    if (s.stats.n == 0) {
      text(dl, f * 0.85f, ImVec2(plot.x0 + f * 0.5f, cy), kGrey, "no exact solution");
      continue;
    }
    const render::Color c = ui::plannerColor(i);
    const BoxStats& b = s.stats;
    dl.AddLine(ImVec2(x(b.whiskerLow), cy), ImVec2(x(b.q1), cy), kInk, lw);
    dl.AddLine(ImVec2(x(b.q3), cy), ImVec2(x(b.whiskerHigh), cy), kInk, lw);
    for (double w : {b.whiskerLow, b.whiskerHigh})
      dl.AddLine(ImVec2(x(w), cy - h * 0.5f), ImVec2(x(w), cy + h * 0.5f), kInk, lw);
    const float xa = x(b.q1), xb = std::max(x(b.q3), x(b.q1) + 1.0f);
    dl.AddRectFilled(ImVec2(xa, cy - h), ImVec2(xb, cy + h), col(c, 0.55f));
    dl.AddRect(ImVec2(xa, cy - h), ImVec2(xb, cy + h), kInk, 0.0f, 0, lw);
    dl.AddLine(ImVec2(x(b.median), cy - h), ImVec2(x(b.median), cy + h), kInk, lw * 2.0f);
    for (double o : b.outliers) dl.AddCircle(ImVec2(x(o), cy), f * 0.25f, kInk, 12, lw);
  }
  frame(dl, plot);
}

void drawProgressChart(ui::Overlay& overlay, const Rect& area, const ProgressChart& chart) {
  ImDrawList& dl = overlay.drawList();
  const float f = overlay.fontSize();
  double lo = INFINITY, hi = -INFINITY;
  std::vector<std::string> labels;
  for (const auto& c : chart.curves) {
    bool any = false;
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      if (!std::isfinite(c.median[k])) continue;
      any = true;
      lo = std::min(lo, c.q1[k]);
      hi = std::max(hi, c.q3[k]);
    }
    labels.push_back(any ? c.planner : c.planner + " (no cost progress)");
  }
  if (chart.referenceLine) lo = std::min(lo, *chart.referenceLine), hi = std::max(hi, *chart.referenceLine);
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  title(dl, f, area, chart.title);
  const float legendW = maxWidth(f, labels) + f * 3.0f;
  const Rect plot{area.x0 + f * 6.0f, area.y0 + f * 2.8f, area.x1 - legendW - f, area.y1 - f * 3.3f};
  const Scale x{niceAxis(0.0, chart.timeLimit, 8), plot.x0, plot.x1};
  const Scale y{niceAxis(lo, hi, 6), plot.y1, plot.y0};
  valueAxisX(dl, f, plot, x, chart.timeLabel);
  for (double t : y.axis.ticks) {
    const float py = y(t);
    dl.AddLine(ImVec2(plot.x0, py), ImVec2(plot.x1, py), kGrid, 1.0f);
    dl.AddLine(ImVec2(plot.x0 - f * 0.3f, py), ImVec2(plot.x0, py), kInk, 1.5f);
    text(dl, f, ImVec2(plot.x0 - f * 0.5f, py), kInk, formatTick(t, y.axis.step), Align::kRight);
  }
  verticalText(dl, f, ImVec2(area.x0 + f * 1.0f, (plot.y0 + plot.y1) / 2), kInk, chart.valueLabel);
  if (chart.referenceLine) {
    const float py = y(*chart.referenceLine);
    dl.AddLine(ImVec2(plot.x0, py), ImVec2(plot.x1, py), kRefColor, std::max(1.5f, f * 0.1f));
  }
  dl.PushClipRect(ImVec2(plot.x0, plot.y0), ImVec2(plot.x1, plot.y1), true);
  for (std::size_t i = 0; i < chart.curves.size(); ++i) {
    const auto& c = chart.curves[i];
    const ImU32 band = col(ui::plannerColor(i), 0.16f);
    for (std::size_t k = 1; k < c.time.size(); ++k) {
      if (!std::isfinite(c.median[k - 1]) || !std::isfinite(c.median[k])) continue;
      dl.AddQuadFilled(ImVec2(x(c.time[k - 1]), y(c.q3[k - 1])), ImVec2(x(c.time[k]), y(c.q3[k])),
                       ImVec2(x(c.time[k]), y(c.q1[k])), ImVec2(x(c.time[k - 1]), y(c.q1[k - 1])), band);
    }
  }
  for (std::size_t i = 0; i < chart.curves.size(); ++i) {
    const auto& c = chart.curves[i];
    std::vector<ImVec2> pts;
    auto flush = [&] {
      if (pts.size() >= 2)
        dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), col(ui::plannerColor(i)), 0,
                       std::max(2.0f, f * 0.14f));
      pts.clear();
    };
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      if (!std::isfinite(c.median[k])) {
        flush();
        continue;
      }
      pts.emplace_back(x(c.time[k]), y(c.median[k]));
    }
    flush();
  }
  dl.PopClipRect();
  frame(dl, plot);
  // Legend column at the right.
  float ly = plot.y0 + f * 0.6f;
  for (std::size_t i = 0; i < chart.curves.size(); ++i) {
    const float lx = plot.x1 + f;
    dl.AddLine(ImVec2(lx, ly), ImVec2(lx + f * 1.4f, ly), col(ui::plannerColor(i)),
               std::max(2.0f, f * 0.18f));
    text(dl, f, ImVec2(lx + f * 1.9f, ly), kInk, labels[i]);
    ly += f * 1.45f;
  }
}

core::Result<render::Image> renderChart(render::Renderer& renderer, ui::Overlay& overlay, int width,
                                        int height,
                                        const std::function<void(ui::Overlay&, const Rect&)>& draw) {
  render::FrameOptions frameOptions;
  frameOptions.width = width;
  frameOptions.height = height;
  frameOptions.samples = 4;
  frameOptions.background = {1.0f, 1.0f, 1.0f, 1.0f};
  if (auto st = renderer.beginFrame(frameOptions); !st) return st.error();
  const Rect area{0.0f, 0.0f, static_cast<float>(width), static_cast<float>(height)};
  if (auto st = overlay.draw(width, height, [&](ui::Overlay& o) { draw(o, area); }); !st) return st.error();
  return renderer.endFrame();
}

}  // namespace voxbench::plot
