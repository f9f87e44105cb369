// Rate-vs-S plots: for each state fit of summary.json with a claim, the cell
// means against S on log-log axes, one line per (H, N), with the slope of the
// claim's finite-S law and of its S → ∞ exponent as references.
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "figures.hpp"
#include "style.hpp"

namespace ilgap::plots {
namespace {

// A dotted reference through the geometric centre of `anchor`, halved, with slope γ.
Series reference_line(const Series& anchor, double gamma, const std::string& label) {
  double cx = 0, cy = 0;
  for (const auto& p : anchor.points) {
    cx += std::log(p.x) / static_cast<double>(anchor.points.size());
    cy += std::log(p.y) / static_cast<double>(anchor.points.size());
  }
  cy += std::log(0.5);
  Series line{label, style::kReferenceColour, Series::Style::reference_line, 0, {}};
  for (const auto& p : {anchor.points.front(), anchor.points.back()}) {
    const double y = std::exp(cy + gamma * (std::log(p.x) - cx));
    line.points.push_back({p.x, y, y, y});
  }
  return line;
}

std::optional<Figure> state_figure(const Results& results, const nlohmann::json& entry) {
  if (!entry.contains("theory_gamma") || entry["fit"].is_null()) return std::nullopt;
  const std::string metric = entry["metric"].get<std::string>();
  const Algorithm estimator = parse_algorithm(entry["estimator"].get<std::string>());
  std::map<std::pair<int, int>, Series> lines;  // (H, N) → means against S
  bool clipped = false;
  for (const auto& cell : entry["cells"]) {
    const double mean = cell["mean"].get<double>();
    if (!(mean > 0.0)) continue;
    auto& line = lines[{cell["horizon"].get<int>(), cell["n"].get<int>()}];
    line.points.push_back({cell["states"].get<double>(), mean,
                           log_safe_lower(mean, cell["ci"][0].get<double>(), clipped),
                           cell["ci"][1].get<double>()});
  }
  Panel panel;
  panel.x_label = "S (states)";
  panel.y_label = style::metric_axis_label(metric);
  panel.log_x = panel.log_y = true;
  int index = 0;
  const std::string colour = style::estimator_colour(estimator);
  for (auto& [key, line] : lines) {
    if (line.points.size() < 2) continue;
    line.label = fmt::format("H = {}, N = {}", key.first, key.second);
    line.colour = style::shade(colour, index, static_cast<int>(lines.size()));
    line.style = Series::Style::points_with_ci;
    line.point_type = style::point_type(index++);
    panel.series.push_back(line);
  }
  if (panel.series.empty()) return std::nullopt;
  const Series& anchor = panel.series.back();  // the last (largest H, N) line
  const auto& fit = entry["fit"];
  const double gamma = fit["gamma"].get<double>(), grid = entry["theory_gamma_grid"][0].get<double>(),
               theory = entry["theory_gamma"][0].get<double>();
  const Series grid_line = reference_line(
      anchor, grid, fmt::format("finite-S law, slope {} on this grid", format_number(grid)));
  const Series theory_line =
      reference_line(anchor, theory, fmt::format("theory S^{{{}}}", format_number(theory)));
  // Both are built before these pushes, which may reallocate under `anchor`.
  panel.series.push_back(grid_line);
  panel.series.push_back(theory_line);

  Figure figure;
  figure.name = fmt::format("rate-vs-s-{}-A{}-{}-{}", entry["instance"].get<std::string>(),
                            entry["actions"].get<int>(), to_string(estimator),
                            metric == "worst_case_gap"     ? "worst-case-gap"
                            : metric == "estimation_error" ? "estimation-error"
                                                           : "gap");
  figure.title = fmt::format("{} {} on {} against S", style::estimator_label(estimator),
                             style::metric_short(metric), entry["instance"].get<std::string>());
  figure.subtitle = fmt::format("mean ± 95% CI over {} trials per cell · fitted γ = {} {} · sweep "
                                "{}, seed {}",
                                results.trials_per_cell, format_number(gamma),
                                fmt::format("[{}, {}]", format_number(fit["gamma_ci"][0].get<double>()),
                                            format_number(fit["gamma_ci"][1].get<double>())),
                                results.config_name, results.seed);
  figure.caption = fmt::format(
      "Mean {} of {} per cell against the number of states S on log-log axes, one line per "
      "(H, N), with 95% normal-approximation confidence intervals. summary.json's fit of "
      "log E[metric] = c + α log N + β log H + γ log S over the unsaturated cells of every S: "
      "γ = {} [{}, {}] (95% bootstrap CI). Dotted: lines of slope {} (the slope of the claim's "
      "finite-S law (S − {})^γ over this grid) and {} (its exponent as S → ∞, {}), placed under "
      "the data. Verdict in summary.json: {}.",
      style::metric_short(metric), style::estimator_label(estimator), format_number(gamma),
      format_number(fit["gamma_ci"][0].get<double>()),
      format_number(fit["gamma_ci"][1].get<double>()), format_number(grid),
      format_number(entry["offset"].get<double>()), format_number(theory),
      entry["statement"].get<std::string>(), entry.value("verdict", std::string("-")));
  if (clipped) figure.caption += " Error bars whose CI reaches 0 are cut at mean/10 (log axis).";
  figure.provenance = results.provenance();
  figure.panels.push_back(std::move(panel));
  return figure;
}

}  // namespace

void add_state_figures(const Results& results, FigureSet& set) {
  if (!results.summary.contains("state_fits")) return;
  for (const auto& entry : results.summary["state_fits"])
    if (auto figure = state_figure(results, entry)) set.figures.push_back(std::move(*figure));
}

}  // namespace ilgap::plots
