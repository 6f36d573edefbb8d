// `voxbench figures DB --out DIR`: the paper's figures per state space (status bars, normalized
// length and smoothness box plots, a sample result render) plus best cost over time and time
// to first solution, as PNG with the plotted numbers as CSV beside each.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "command.hpp"
#include "explore_data.hpp"
#include "gl_option.hpp"
#include "trial_source.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/plot/charts.hpp"
#include "voxbench/plot/figure_data.hpp"
#include "voxbench/render/context.hpp"
#include "voxbench/render/renderer.hpp"
#include "voxbench/ui/explorer.hpp"

namespace voxbench::app {
namespace {

struct FiguresArgs {
  std::string db, out, map;
  int width = 1600, height = 900;
  bool noRenders = false;
  render::ContextBackend gl = render::ContextBackend::kAuto;
};

core::Status writeText(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) return core::Error{"cannot write " + path.string()};
    f << text;
    if (!f.flush()) return core::Error{"cannot write " + path.string()};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return core::Error{"cannot write " + path.string() + ": " + ec.message()};
  return {};
}

// The gaps (upper / lower - 1) of `space`'s problems that have both bounds.
std::vector<double> spaceGaps(const TrialSource& src, const std::string& space) {
  std::vector<double> out;
  for (const auto& [key, ref] : src.references) {
    if (key.first == space && std::isfinite(ref.bounds.gap())) out.push_back(ref.bounds.gap());
  }
  return out;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvReal(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// One row per problem of `space`: its references (ground truth, whether degraded, the bounds).
std::string problemsCsv(const TrialSource& src, const std::string& space) {
  std::string csv =
      "space,problem,ground_truth_metres,reference_degraded,lower_bound_metres,lower_bound_method,"
      "lower_bound_seconds,best_known_metres,best_known_source,gap\n";
  for (const auto& [key, ref] : src.references) {
    if (key.first != space) continue;
    const bench::ProblemBounds& b = ref.bounds;
    csv += csvField(space) + "," + std::to_string(key.second) + "," + csvReal(ref.groundTruthMetres) + "," +
           (ref.degraded ? "1" : "0") + "," + csvReal(b.lower) + "," + csvField(b.lowerMethod) + "," +
           csvReal(b.lowerSeconds) + "," + csvReal(b.upper) + "," + csvField(b.upperSource) + "," +
           csvReal(b.gap()) + "\n";
  }
  return csv;
}

// The problem of `space` with the most exact solutions (lowest index on ties), or -1.
int bestProblem(const TrialSource& src, const std::string& space) {
  std::map<int, int> exact;
  for (const auto& p : src.data.problems) {
    if (p.space == space) exact[p.index] = 0;
  }
  for (const auto& r : src.runs) {
    if (r.space == space && r.status == bench::RunStatus::ExactSolution && exact.count(r.problemIndex)) {
      ++exact[r.problemIndex];
    }
  }
  int best = -1, most = -1;
  for (const auto& [index, n] : exact) {
    if (n > most) best = index, most = n;
  }
  return best;
}

core::Status runFigures(const FiguresArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.width < 200 || a.height < 150 || a.width > 16384 || a.height > 16384) {
    return core::Error{"image size " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                       " is invalid: width 200..16384, height 150..16384"};
  }
  auto src = loadTrialData(a.db, a.map);
  if (!src) return src.error();
  if (src->data.spaces.empty()) return core::Error{a.db + ": no experiments stored"};
  const std::filesystem::path out(a.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return core::Error{"cannot create " + out.string() + ": " + ec.message()};

  auto context = render::createContext(glContextOptions(a.gl));
  if (!context) return context.error();
  auto renderer = render::Renderer::create(**context);
  if (!renderer) return renderer.error();
  ui::OverlayOptions fontOptions;
  fontOptions.fontSizePx = std::max(13.0f, std::round(static_cast<float>(a.height) / 40.0f));
  auto overlay = ui::Overlay::create(**renderer, fontOptions);
  if (!overlay) return overlay.error();
  int files = 0;
  auto chart = [&](const std::string& name, const std::string& csv,
                   const std::function<void(ui::Overlay&, const plot::Rect&)>& draw) -> core::Status {
    auto image = plot::renderChart(**renderer, **overlay, a.width, a.height, draw);
    if (!image) return image.error();
    if (auto st = render::writePng(*image, out / (name + ".png")); !st) return st;
    if (auto st = writeText(out / (name + ".csv"), csv); !st) return st;
    files += 2;
    return {};
  };

  const std::string db = std::filesystem::path(a.db).filename().string();
  for (const auto& space : src->data.spaces) {
    const plot::SpaceRuns runs = spaceRuns(*src, space);
    if (runs.runs.empty()) continue;
    const auto status = plot::statusRows(runs);
    if (auto st = chart("status_" + space, plot::statusCsv(status),
                        [&](ui::Overlay& o, const plot::Rect& r) {
                          plot::drawStatusChart(o, r, status,
                                                "Status of results in " + space + " (" + db + ")");
                        });
        !st) {
      return st;
    }
    plot::BoxChart length{"Normalized path length in " + space,
                          "path length [% of the ground-truth length]",
                          plot::boxSeries(runs, plot::Metric::kNormalizedLength),
                          100.0,
                          "ground truth = 100 (exact solutions only)",
                          std::nullopt};
    if (auto st = chart("length_" + space, plot::boxCsv(length.series),
                        [&](ui::Overlay& o, const plot::Rect& r) { plot::drawBoxChart(o, r, length); });
        !st) {
      return st;
    }
    const std::vector<double> gaps = spaceGaps(*src, space);
    const double medianGap =
        gaps.empty() ? std::numeric_limits<double>::quiet_NaN() : plot::boxStats(gaps).median;
    std::string gapText = "best known = 100 (exact solutions only); no bounds in this database";
    if (std::isfinite(medianGap)) {
      char text[128];
      std::snprintf(text, sizeof text,
                    "best known = 100 (exact solutions only); median gap to the lower bound %.1f%%",
                    100.0 * medianGap);
      gapText = text;
    }
    plot::BoxChart best{"Path length against the best known path in " + space,
                        "path length [% of the best known valid path]",
                        plot::boxSeries(runs, plot::Metric::kNormalizedToBest),
                        100.0,
                        gapText,
                        std::nullopt};
    if (auto st = chart("length_best_" + space, plot::boxCsv(best.series),
                        [&](ui::Overlay& o, const plot::Rect& r) { plot::drawBoxChart(o, r, best); });
        !st) {
      return st;
    }
    if (auto st = writeText(out / ("problems_" + space + ".csv"), problemsCsv(*src, space)); !st) return st;
    ++files;
    plot::BoxChart smooth{"Path smoothness in " + space + " (lower is smoother; exact solutions)",
                          "smoothness [OMPL PathGeometric::smoothness, dimensionless]",
                          plot::boxSeries(runs, plot::Metric::kSmoothness),
                          std::nullopt,
                          "",
                          0.0};
    if (auto st = chart("smoothness_" + space, plot::boxCsv(smooth.series),
                        [&](ui::Overlay& o, const plot::Rect& r) { plot::drawBoxChart(o, r, smooth); });
        !st) {
      return st;
    }
    plot::BoxChart first{"Time to first solution in " + space + " (solved runs)",
                         "time to first solution [s]",
                         plot::boxSeries(runs, plot::Metric::kTimeToFirstSolution),
                         runs.timeLimit,
                         "planner timeout",
                         0.0};
    if (auto st = chart("first_solution_" + space, plot::boxCsv(first.series),
                        [&](ui::Overlay& o, const plot::Rect& r) { plot::drawBoxChart(o, r, first); });
        !st) {
      return st;
    }
    plot::ProgressChart progress;
    progress.title = "Best cost over time in " + space + " (median and quartiles of the runs solved so far)";
    progress.valueLabel = "best cost [% of ground truth]";
    progress.curves = plot::progressCurves(runs, 101);
    progress.timeLimit = runs.timeLimit;
    progress.referenceLine = 100.0;
    if (auto st =
            chart("progress_" + space, plot::progressCsv(progress.curves),
                  [&](ui::Overlay& o, const plot::Rect& r) { plot::drawProgressChart(o, r, progress); });
        !st) {
      return st;
    }
  }

  // Sample result renders (after the charts: the explorer's overlay replaces the font texture).
  if (!a.noRenders) {
    auto map = env::loadMap(src->mapPath);
    if (!map) return map.error();
    ui::TrialData data = src->data;
    data.title = "";
    auto explorer = ui::Explorer::create(**renderer, map->tree(), std::move(data));
    if (!explorer) return explorer.error();
    ui::Explorer& e = **explorer;
    std::string csv = "space,problem,planner,run,status,length_m\n";
    for (const auto& space : src->data.spaces) {
      const int problem = bestProblem(*src, space);
      if (problem < 0) continue;
      ui::WidgetRegistry& w = e.widgets();
      for (const auto& [path, value] : std::vector<std::pair<std::string, ui::WidgetValue>>{
               {"Trial/Space", space},
               {"Trial/Problem", static_cast<long long>(problem)},
               {"Trial/Run", -1LL},
               {"View/Camera/Mode", std::string("fit")},
               {"View/Camera/Yaw", -60.0},
               {"View/Camera/Pitch", 55.0}}) {
        if (auto st = w.set(path, value); !st) return st;
      }
      auto shown = e.selectedRuns();
      if (!shown) return shown.error();
      if (auto st = w.set("View/CutZ", e.suggestedCutZ()); !st) return st;
      for (const ui::TrialRun* r : *shown) {
        char row[256];
        std::snprintf(row, sizeof row, "%s,%d,%s,%d,%d,%.6g\n", space.c_str(), problem, r->planner.c_str(),
                      r->run, r->status, r->length);
        csv += row;
      }
      auto image = e.render(a.width, a.height);
      if (!image) return image.error();
      if (auto st = render::writePng(*image, out / ("render_" + space + ".png")); !st) return st;
      ++files;
    }
    if (auto st = writeText(out / "render.csv", csv); !st) return st;
    ++files;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %d files to %s in %.1f s\n", files, out.c_str(), secs);
  return {};
}

}  // namespace

// The runs of `space` as plot samples, planners in database order (those with runs only).
plot::SpaceRuns spaceRuns(const TrialSource& src, const std::string& space) {
  plot::SpaceRuns d;
  d.space = space;
  auto tl = src.timeLimits.find(space);
  d.timeLimit = tl != src.timeLimits.end() && tl->second > 0 ? tl->second : 1.0;
  for (const auto& p : src.data.planners) {
    const bool has = std::any_of(src.runs.begin(), src.runs.end(), [&](const bench::RunRecord& r) {
      return r.space == space && r.planner == p;
    });
    if (has) d.planners.push_back(p);
  }
  for (const auto& r : src.runs) {
    if (r.space != space) continue;
    plot::RunSample s;
    s.planner = r.planner;
    s.problem = r.problemIndex;
    s.run = r.runIndex;
    s.status = static_cast<int>(r.status);
    s.normalizedLength = r.normalizedLength;
    s.smoothness = r.smoothness;
    s.timeToFirstSolution = r.timeToFirstSolution;
    s.normalizedToBest = std::numeric_limits<double>::quiet_NaN();
    if (auto ref = src.references.find({space, r.problemIndex}); ref != src.references.end()) {
      const double best = ref->second.bounds.upper;
      if (r.exact && best > 0) s.normalizedToBest = 100.0 * r.metricLength / best;
    }
    auto gt = src.groundTruthCost.find({space, r.problemIndex});
    s.costReference = gt != src.groundTruthCost.end() ? gt->second : 0.0;
    for (const auto& p : r.progress) s.progress.emplace_back(p.time, p.bestCost);
    std::sort(s.progress.begin(), s.progress.end());
    d.runs.push_back(std::move(s));
  }
  return d;
}

void addFiguresCommand(CLI::App& app, int& exitCode) {
  auto a = std::make_shared<FiguresArgs>();
  auto* cmd = app.add_subcommand("figures", "Write the paper's figures (PNG + CSV) from a results database");
  addGlOption(cmd, a->gl);
  cmd->add_option("db", a->db, "results database")->required();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--width", a->width, "image width")->capture_default_str();
  cmd->add_option("--height", a->height, "image height")->capture_default_str();
  cmd->add_option("--map", a->map, "map file (default: the database's vb_meta map)");
  cmd->add_flag("--no-renders", a->noRenders, "charts only: skip the sample result renders");
  cmd->callback([a, &exitCode] {
    if (auto st = runFigures(*a); !st) {
      printError("figures: " + st.error().describe());
      exitCode = kExitFailure;
      return;
    }
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app
