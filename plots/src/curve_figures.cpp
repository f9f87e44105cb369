// The moment-matching games' learning curves (plots.hpp: plot_learning_curves)
// from the walker experiment's curves.csv.
#include <fmt/format.h>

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

// estimator -> round -> the seeds' values.
using Curves = std::map<std::string, std::map<int, std::vector<double>>>;

struct CurveData {
  Curves ipm, true_return;
};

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
      const int round = std::stoi(cells[first + 3]);
      data.ipm[cells[first + 2]][round].push_back(std::stod(cells[first + 5]));
      data.true_return[cells[first + 2]][round].push_back(std::stod(cells[first + 6]));
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: line {}: not a number", path.string(), number));
    }
  }
  if (data.ipm.empty()) throw InputError(fmt::format("{}: no rows with n = {}", path.string(), n));
  return data;
}

// MM in MM's colour; RE with each oracle in shades of RE's.
std::string curve_colour(const std::string& estimator, int re_index, int re_count) {
  if (estimator == "mm") return style::estimator_colour(Algorithm::mm);
  return style::shade(style::estimator_colour(Algorithm::re), re_index, re_count);
}

std::string curve_label(const std::string& estimator) {
  if (estimator == "mm") return "MM";
  std::string oracle = estimator.substr(estimator.find('_') + 1);
  for (char& c : oracle) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "RE, M_{" + oracle + "}";
}

Panel curve_panel(const Curves& curves, const std::string& title, const std::string& y_label) {
  Panel p;
  p.title = title;
  p.x_label = "round";
  p.y_label = y_label;
  const int re_count = static_cast<int>(curves.size()) - (curves.count("mm") ? 1 : 0);
  int re_index = 0, index = 0;
  for (const auto& [estimator, rounds] : curves) {
    Series s{curve_label(estimator),
             curve_colour(estimator, re_index, std::max(re_count, 1)),
             Series::Style::points_with_ci,
             style::point_type(index++),
             {}};
    if (estimator != "mm") ++re_index;
    for (const auto& [round, values] : rounds) {
      const MeanEstimate m = mean_with_ci(values);
      s.points.push_back({static_cast<double>(round), m.mean, m.ci.lower, m.ci.upper});
    }
    p.series.push_back(s);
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
  f.subtitle = fmt::format("N = {}; mean over seeds with 95% CI; round 0 is BC", n);
  f.columns = 2;
  f.panels = {
      curve_panel(data.ipm, "IPM ‖μ_π − μ̂‖_2 to the game's target", "IPM (measurement rollouts)"),
      curve_panel(data.true_return, "true return of the current policy",
                  "return J(π) (measurement rollouts)")};
  f.caption =
      "Learning curves of the moment-matching games: at each round the current policy's "
      "measurement rollouts give the IPM to the game's target (MM: the demonstrations; RE: the "
      "replay estimate with the named oracle) and the true task return. Round 0 is BC on D, "
      "the start of every game.";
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
