// The moment-matching games' learning curves (plots.hpp: plot_learning_curves)
// from the walker experiment's curves.csv.
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "figures.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/figure.hpp"
#include "ilgap/io.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/walker_experiment.hpp"
#include "ilgap/walker_grid.hpp"
#include "style.hpp"

namespace ilgap {

namespace {

// One seed's game: per round, in order, the player's environment steps so
// far, the IPM and the true return.
struct SeedCurve {
  std::vector<double> env_steps, ipm, true_return;
};
// estimator -> seed -> its curve.
using CurveData = std::map<std::string, std::map<int, SeedCurve>>;

// The rows at N (and, for a grid's file, of one (env, variant) cell).
CurveData read_curves_csv(const std::filesystem::path& path, int n,
                          const std::optional<plots::CurveCell>& cell) {
  const std::string header = cell ? walker_grid_curves_header() : kWalkerCurvesHeader;
  const CsvTable csv = parse_csv(read_text_file(path), path.string(), header);
  const std::size_t first = cell ? 2 : 0;
  CurveData data;
  for (const CsvRecord& record : csv.records) {
    const auto& cells = record.fields;
    const std::size_t number = record.line;
    if (cell && (cells[0] != cell->env || cells[1] != cell->variant)) continue;
    try {
      if (std::stoi(cells[first]) != n) continue;
      SeedCurve& c = data[cells[first + 2]][std::stoi(cells[first + 1])];
      c.env_steps.push_back(std::stod(cells[first + 4]));
      c.ipm.push_back(std::stod(cells[first + 5]));
      c.true_return.push_back(std::stod(cells[first + 6]));
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: line {}: not a number", path.string(), number));
    }
  }
  if (data.empty()) throw InputError(fmt::format("{}: no rows with n = {}", path.string(), n));
  return data;
}

// MM in MM's colour; RE with each oracle in shades of RE's.
std::string curve_colour(const std::string& estimator, int re_index, int re_count) {
  if (estimator == "mm") return style::estimator_colour(Algorithm::mm);
  return style::shade(style::estimator_colour(Algorithm::re), re_index, re_count);
}

// re_max -> "RE, M_{MAX}"; re_max_code -> "RE, M_{MAX} (code)".
std::string curve_label(const std::string& estimator) {
  if (estimator == "mm") return "MM";
  std::string oracle = estimator.substr(estimator.find('_') + 1);
  const bool code = oracle.ends_with("_code");
  if (code) oracle.resize(oracle.size() - 5);
  for (char& c : oracle) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "RE, M_{" + oracle + "}" + (code ? " (code)" : "");
}

// Per estimator, the mean over seeds against the player's environment steps,
// with a band from the smallest to the largest seed's value (readable at 2
// seeds, where a t interval is ±12.7 standard errors). Seeds take different
// steps per round (episodes end early), so the curves are put on one axis:
// at every step count any seed reached, each seed has the value of its latest
// round at or before it, up to the smallest of the seeds' final counts (where
// every seed still has a value). With one seed this is its own curve.
Panel curve_panel(const CurveData& data, std::vector<double> SeedCurve::*values,
                  const std::string& title, const std::string& y_label) {
  Panel p;
  p.title = title;
  p.x_label = "environment steps of the policy player";
  p.y_label = y_label;
  const int re_count = static_cast<int>(data.size()) - (data.count("mm") ? 1 : 0);
  int re_index = 0;
  for (const auto& [estimator, seeds] : data) {
    const std::string colour = curve_colour(estimator, re_index, std::max(re_count, 1));
    if (estimator != "mm") ++re_index;
    double last = std::numeric_limits<double>::infinity();
    std::vector<double> steps;
    for (const auto& [seed, curve] : seeds) {
      last = std::min(last, curve.env_steps.back());
      steps.insert(steps.end(), curve.env_steps.begin(), curve.env_steps.end());
    }
    std::sort(steps.begin(), steps.end());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    Series band{"", colour, Series::Style::band, 0, {}};
    Series mean{curve_label(estimator), colour, Series::Style::line, 0, {}};
    for (const double x : steps) {
      if (x > last) break;
      std::vector<double> at;
      for (const auto& [seed, curve] : seeds) {
        // The latest round at or before x (the start, round 0, is at 0 steps).
        const auto after = std::upper_bound(curve.env_steps.begin(), curve.env_steps.end(), x);
        const auto round = std::max<std::ptrdiff_t>(after - curve.env_steps.begin() - 1, 0);
        at.push_back((curve.*values)[static_cast<std::size_t>(round)]);
      }
      const double m = sample_mean(at);
      const auto [lowest, highest] = std::minmax_element(at.begin(), at.end());
      band.points.push_back({x, m, *lowest, *highest});
      mean.points.push_back({x, m, m, m});
    }
    p.series.push_back(std::move(band));
    p.series.push_back(std::move(mean));
  }
  return p;
}

}  // namespace

namespace plots {

Figure learning_curves_figure(const std::filesystem::path& curves_csv, int n,
                              const std::optional<CurveCell>& cell, const std::string& name,
                              const std::string& title) {
  const CurveData data = read_curves_csv(curves_csv, n, cell);
  Figure f;
  f.name = name;
  f.title = title;
  f.subtitle = fmt::format(
      "N = {}; line: mean over seeds, band: the seeds' range; round 0 is the start", n);
  f.columns = 2;
  f.key = false;  // the figure's key under the panels would run into their labels
  f.panels = {curve_panel(data, &SeedCurve::ipm, "IPM ‖μ_π − μ̂‖_2 to the game's target",
                          "IPM (measurement rollouts)"),
              curve_panel(data, &SeedCurve::true_return, "true return of the current policy",
                          "return J(π) (measurement rollouts)")};
  f.panels[0].key_position = "bottom left";
  f.caption =
      "Learning curves of the moment-matching games: at each round the current policy's "
      "measurement rollouts give the IPM to the game's target (MM: the demonstrations; RE: the "
      "replay estimate with the named oracle) and the true task return, against the policy "
      "player's environment steps so far (measurement rollouts not counted). Round 0 is the "
      "start of every game: BC on D, or the zero policy from scratch. Seeds take different "
      "steps per round, so at each step count a seed's value is that of its latest round at or "
      "before it, drawn up to the smallest of the seeds' final step counts. The line is the mean "
      "over seeds, the band spans the lowest to the highest seed's value (none with one seed).";
  f.provenance = curves_csv.string();
  return f;
}

}  // namespace plots

void plot_learning_curves(const std::filesystem::path& curves_csv, int n,
                          const std::filesystem::path& out, ImageFormat format,
                          const std::string& title, const std::string& command) {
  const Figure f =
      plots::learning_curves_figure(curves_csv, n, std::nullopt, "learning-curves", title);
  std::filesystem::create_directories(out);
  render_figure(f, out, format, find_gnuplot(), command);
}

}  // namespace ilgap
