// Constant plots: summary.json's per-cell constants, metric mean / theory rate,
// against N with one small panel per H. Flat means the rate holds; the level is
// the constant the theorem hides.
#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "figures.hpp"
#include "style.hpp"

namespace ilgap::plots {

void add_constant_figures(const Results& results, FigureSet& set) {
  for (const auto& entry : results.summary["constants"]) {
    const Family family{entry["instance"].get<std::string>(), entry["states"].get<int>(), 0};
    const Algorithm estimator = parse_algorithm(entry["estimator"].get<std::string>());
    const std::string metric = entry["metric"].get<std::string>();
    const Rate rate = rate_for(estimator, metric);
    int actions = 0;
    for (const auto& f : results.families)
      if (f.instance == family.instance && f.states == family.states) actions = f.actions;
    const Family shown{family.instance, family.states, actions};
    const std::string name =
        fmt::format("constant-{}-{}-{}", family_stem(shown), to_string(estimator),
                    metric == "worst_case_gap"     ? "worst-case-gap"
                    : metric == "estimation_error" ? "estimation-error"
                                                   : "gap");

    std::map<int, Panel> panels;  // by H
    double level = 0;
    int level_cells = 0;
    bool any_positive = false;
    for (const auto& cell : entry["cells"]) {
      const int horizon = cell["horizon"].get<int>();
      const double r = cell["rate"].get<double>();
      const double constant = cell["constant"].get<double>();
      const double lower = cell["ci"][0].get<double>() / r, upper = cell["ci"][1].get<double>() / r;
      const bool saturated = cell["saturated"].get<bool>();
      auto [it, inserted] = panels.try_emplace(horizon);
      Panel& panel = it->second;
      if (inserted) {
        panel.title = fmt::format("H = {}", horizon);
        panel.x_label = "N (expert trajectories)";
        panel.y_label = fmt::format("{} / rate", style::metric_short(metric));
        panel.log_x = true;
        panel.y_min = 0.0;
        panel.series.push_back({"mean / rate ± 95% CI",
                                style::estimator_colour(estimator),
                                Series::Style::points_with_ci,
                                style::point_type(0),
                                {}});
        panel.series.push_back(
            {"saturated cell", style::kSaturatedColour, Series::Style::open_points, 6, {}});
      }
      const double n = cell["n"].get<double>();
      panel.series[0].points.push_back({n, constant, lower, upper});
      if (saturated)
        panel.series[1].points.push_back({n, constant, constant, constant});
      else {
        level += constant;
        ++level_cells;
      }
      any_positive = any_positive || constant > 0;
    }
    if (!any_positive) {
      set.skipped.emplace_back(name, "the metric is 0 in every cell (constant 0)");
      continue;
    }
    Figure figure;
    figure.name = name;
    figure.title = fmt::format("{} {} / {} on {}", style::estimator_label(estimator),
                               style::metric_short(metric), style::rate_text_with_states(rate),
                               family_text(shown));
    bool any_saturated = false;
    for (const auto& [h, panel] : panels)
      any_saturated = any_saturated || !panel.series[1].points.empty();
    figure.subtitle = fmt::format(
        "mean/rate ± 95% CI{}{} · sweep {}, seed {}",
        level_cells ? fmt::format(" · dashed: mean {} of unsaturated cells",
                                  format_number(level / level_cells))
                    : "",
        any_saturated ? " · grey ring: saturated" : "", results.config_name, results.seed);
    double top = 0;
    for (const auto& [h, panel] : panels)
      for (const auto& p : panel.series[0].points) top = std::max(top, p.upper);
    figure.key = false;
    for (auto& [horizon, panel] : panels) {
      if (level_cells) {
        std::vector<double> ns;
        for (const auto& p : panel.series[0].points) ns.push_back(p.x);
        const auto [lo, hi] = std::minmax_element(ns.begin(), ns.end());
        const double l = level / level_cells;
        panel.series.push_back(
            {"", style::kFitColour, Series::Style::fit_line, 0, {{*lo, l, l, l}, {*hi, l, l, l}}});
      }
      if (panels.size() == 1) panel.title.clear();
      panel.y_max = top * 1.08;
      figure.panels.push_back(std::move(panel));
    }
    const auto [rows, columns] = panel_layout(static_cast<int>(figure.panels.size()));
    figure.rows = rows;
    figure.columns = columns;
    if (figure.panels.size() == 1)
      figure.subtitle = fmt::format("H = {} · {}", panels.begin()->first, figure.subtitle);
    figure.caption = fmt::format(
        "summary.json's constants for {} {} on {}: the cell mean divided by the theory rate {} "
        "(with S), against N, one panel per H, with the 95% CI of the mean divided by the same "
        "rate. "
        "If the rate is right the points are flat across N and H; their level is the constant the "
        "theorem hides. Saturated cells (the rate's cap attains the minimum) are circled in grey "
        "and "
        "left out of the dashed average.",
        style::estimator_label(estimator), style::metric_short(metric), family_text(shown),
        style::rate_text_with_states(rate));
    figure.provenance = results.provenance();
    set.figures.push_back(std::move(figure));
  }
}

}  // namespace ilgap::plots
