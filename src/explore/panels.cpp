// The analysis panels: metrics table and charts, drawn with ImGui and the plot module.
#include "voxbench/explore/panels.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "voxbench/plot/charts.hpp"

namespace voxbench::explore {
namespace {

std::string formatNumber(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

void addAnalysisWidgets(ui::WidgetRegistry& widgets, const std::vector<std::string>& planners) {
  widgets.addBool("Layers/Metrics", false, "the metrics table of the shown problem");
  widgets.addEnum("Layers/Charts", {"off", "status", "length", "smoothness", "cost over time"}, 0,
                  "a chart of the chosen space");
  std::vector<std::string> choices{"none"};
  choices.insert(choices.end(), planners.begin(), planners.end());
  widgets.addEnum("Trial/Selected", choices, 0, "the planner picked by clicking its path").hidden = true;
}

void drawAnalysisPanels(ui::Overlay& o, const ui::WidgetRegistry& w, const Dataset& dataset, int width,
                        int height) {
  const std::string& selected = w.getEnum("Trial/Selected");
  const std::string& space = w.getEnum("Trial/Space");
  const long long problem = w.getInt("Trial/Problem");
  const float font = o.fontSize();
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoResize;
  if (w.getBool("Layers/Metrics") && !dataset.metrics.empty()) {
    // The metrics of the shown problem, sortable by any column.
    std::vector<const RunMetrics*> rows;
    for (const auto& m : dataset.metrics) {
      if (m.space == space && m.problem == problem) rows.push_back(&m);
    }
    // Between the left column of widget panels and the chart at the bottom right.
    const float left = font * 15.0f;
    const float chartSpace = std::min(static_cast<float>(width) * 0.4f, font * 28.0f) + font;
    const float tableW =
        std::max(font * 16.0f, std::min(font * 34.0f, static_cast<float>(width) - left - chartSpace));
    const float tableH = std::min(static_cast<float>(height) * 0.3f,
                                  font * (2.5f + 1.4f * std::min<float>(rows.size(), 8.0f)));
    ImGui::SetNextWindowPos(ImVec2(left, static_cast<float>(height) - font * 0.5f), ImGuiCond_Always,
                            ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowSize(ImVec2(tableW, tableH + font * 2.0f), ImGuiCond_Always);
    ImGui::PushStyleColor(ImGuiCol_TitleBgActive, ImGui::GetStyleColorVec4(ImGuiCol_TitleBg));
    ImGui::Begin("Metrics", nullptr, flags);
    ImGui::PopStyleColor();
    ImGui::SetWindowFontScale(0.85f);
    constexpr ImGuiTableFlags tableFlags = ImGuiTableFlags_Sortable | ImGuiTableFlags_RowBg |
                                           ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                           ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("runs", 7, tableFlags, ImVec2(0, tableH))) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("planner", ImGuiTableColumnFlags_DefaultSort);
      for (const char* c : {"run", "status", "time s", "metres", "norm. %", "smooth."})
        ImGui::TableSetupColumn(c);
      ImGui::TableHeadersRow();
      if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs(); specs && specs->SpecsCount > 0) {
        const int col = specs->Specs[0].ColumnIndex;
        const bool asc = specs->Specs[0].SortDirection == ImGuiSortDirection_Ascending;
        auto keyOf = [col](const RunMetrics* m) -> std::pair<std::string, double> {
          switch (col) {
            case 0:
              return {m->planner, m->run};
            case 1:
              return {"", m->run};
            case 2:
              return {m->status, 0};
            case 3:
              return {"", m->timeS};
            case 4:
              return {"", m->metres};
            case 5:
              return {"", std::isfinite(m->normalized) ? m->normalized : 1e300};
            default:
              return {"", std::isfinite(m->smoothness) ? m->smoothness : 1e300};
          }
        };
        std::stable_sort(rows.begin(), rows.end(), [&](const RunMetrics* a, const RunMetrics* b) {
          return asc ? keyOf(a) < keyOf(b) : keyOf(b) < keyOf(a);
        });
      }
      for (const RunMetrics* m : rows) {
        ImGui::TableNextRow();
        if (m->planner == selected) {
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg1,
                                 ImGui::GetColorU32(ImVec4(1.0f, 0.85f, 0.3f, 0.6f)));
        }
        const std::string cells[7] = {m->planner,
                                      std::to_string(m->run),
                                      m->status,
                                      formatNumber(m->timeS, "%.2f"),
                                      formatNumber(m->metres, "%.1f"),
                                      formatNumber(m->normalized, "%.1f"),
                                      formatNumber(m->smoothness, "%.3f")};
        for (const auto& c : cells) {
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(c.c_str());
        }
      }
      ImGui::EndTable();
    }
    ImGui::End();
  }
  auto chartData = dataset.charts.find(space);
  const std::string& chart = w.getEnum("Layers/Charts");
  if (chart != "off" && chartData != dataset.charts.end() && !chartData->second.runs.empty()) {
    // The charts of the chosen space, drawn by the plot module into this window's area.
    const float chartW = std::min(static_cast<float>(width) * 0.4f, font * 28.0f);
    const float chartH = std::min(static_cast<float>(height) * 0.38f, font * 16.0f);
    ImGui::SetNextWindowPos(
        ImVec2(static_cast<float>(width) - font * 0.5f, static_cast<float>(height) - font * 0.5f),
        ImGuiCond_Always, ImVec2(1.0f, 1.0f));
    ImGui::SetNextWindowSize(ImVec2(chartW, chartH + font * 2.0f), ImGuiCond_Always);
    ImGui::PushStyleColor(ImGuiCol_TitleBgActive, ImGui::GetStyleColorVec4(ImGuiCol_TitleBg));
    ImGui::Begin("Charts", nullptr, flags);
    ImGui::PopStyleColor();
    ImGui::SetWindowFontScale(0.85f);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImGui::Dummy(avail);
    const plot::Rect area{p.x, p.y, p.x + avail.x, p.y + avail.y};
    const plot::SpaceRuns& runs = chartData->second;
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(area.x0, area.y0), ImVec2(area.x1, area.y1),
                                              IM_COL32_WHITE);
    if (chart == "status") {
      plot::drawStatusChart(o, area, plot::statusRows(runs), "status, " + space);
    } else if (chart == "length") {
      plot::drawBoxChart(
          o, area,
          {"length, " + space, "normalized length [%]",
           plot::boxSeries(runs, plot::Metric::kNormalizedLength), 100.0, "ground truth", std::nullopt});
    } else if (chart == "smoothness") {
      plot::drawBoxChart(o, area,
                         {"smoothness, " + space, "smoothness",
                          plot::boxSeries(runs, plot::Metric::kSmoothness), std::nullopt, "", 0.0});
    } else {
      plot::drawProgressChart(o, area,
                              {"cost over time, " + space, "time [s]", "best cost [% of ground truth]",
                               plot::progressCurves(runs), runs.timeLimit, 100.0});
    }
    ImGui::End();
  }
}

}  // namespace voxbench::explore
