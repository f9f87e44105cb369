// Rate plots: for each (instance, estimator, metric) the cell means against N,
// one line per H (and against H, one line per N), on log-log axes with 95% CIs,
// the least-squares fit from summary.json and the theory slope as a reference.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "figures.hpp"
#include "style.hpp"

namespace ilgap::plots {
namespace {

struct Axis {
  bool against_n;
  const char* stem() const { return against_n ? "vs-n" : "vs-h"; }
  const char* label() const { return against_n ? "N (expert trajectories)" : "H (horizon)"; }
  const char* symbol() const { return against_n ? "N" : "H"; }
  int x(const CellKey& k) const { return against_n ? k.second : k.first; }
  int line(const CellKey& k) const { return against_n ? k.first : k.second; }
  const char* line_symbol() const { return against_n ? "H" : "N"; }
};

std::string ci_text(const nlohmann::json& ci) {
  return fmt::format("[{}, {}]", format_number(ci[0].get<double>()),
                     format_number(ci[1].get<double>()));
}

// summary.json's exact expectations of (family, estimator), if it has them.
const nlohmann::json* exact_entry(const Results& results, const Family& family,
                                  Algorithm estimator) {
  if (!results.summary.contains("exact_expectations")) return nullptr;
  for (const auto& e : results.summary["exact_expectations"])
    if (e["instance"] == family.instance && e["states"] == family.states &&
        e["actions"] == family.actions && e["estimator"] == to_string(estimator))
      return &e;
  return nullptr;
}

// The exact E[gap] of one line as a solid black curve through its cells; for a range
// both ends, except an end that is 0 (a log axis cannot show it).
std::vector<Series> exact_curves(const nlohmann::json& entry, Axis axis, int line, bool labelled) {
  const bool unique = entry["unique"].get<bool>();
  std::vector<Series> curves;
  for (const char* end : {"exact_upper", "exact_lower"}) {
    if (unique && std::string(end) == "exact_lower") break;
    // Black, so that it stands apart from the data's own connecting lines.
    Series curve{"", style::kReferenceColour, Series::Style::line, 0, {}};
    for (const auto& cell : entry["cells"]) {
      const CellKey key{cell["horizon"].get<int>(), cell["n"].get<int>()};
      const double y = cell[end].get<double>();
      if (axis.line(key) == line && y > 0.0)
        curve.points.push_back({static_cast<double>(axis.x(key)), y, y, y});
    }
    if (curve.points.size() < 2) continue;
    if (!labelled && curves.empty())
      curve.label = !unique                            ? "exact E[max gap] over the optimal set"
                    : entry.value("bayes_risk", false) ? "exact E[gap] = Bayes risk"
                                                       : "exact E[gap]";
    curves.push_back(std::move(curve));
  }
  return curves;
}

std::optional<Figure> rate_figure(const Results& results, const Family& family, Algorithm estimator,
                                  const std::string& metric, Axis axis,
                                  std::vector<std::pair<std::string, std::string>>& skipped) {
  const std::string name =
      fmt::format("rate-{}-{}-{}-{}", family_stem(family), to_string(estimator),
                  metric == "worst_case_gap"     ? "worst-case-gap"
                  : metric == "estimation_error" ? "estimation-error"
                                                 : "gap",
                  axis.stem());
  const auto means = results.cell_means(family, estimator, metric);
  if (means.empty()) return std::nullopt;  // BC has no estimation error
  std::set<int> lines, xs;
  for (const auto& [key, m] : means) {
    lines.insert(axis.line(key));
    xs.insert(axis.x(key));
  }
  if (!axis.against_n && xs.size() < 2) return std::nullopt;  // one H: nothing to plot against H
  std::set<int> positive_xs;
  for (const auto& [key, m] : means)
    if (m.mean > 0) positive_xs.insert(axis.x(key));
  if (positive_xs.size() < 2) {
    skipped.emplace_back(name, positive_xs.empty()
                                   ? "the metric is 0 in every cell (nothing to draw on log axes)"
                                   : "fewer than two cells with a positive mean");
    return std::nullopt;
  }

  const nlohmann::json* entry = results.fit_entry(family, estimator, metric);
  const bool has_fit = entry && !(*entry)["fit"].is_null();
  std::set<CellKey> saturated;
  if (entry && entry->contains("saturated_cells_excluded"))
    for (const auto& c : (*entry)["saturated_cells_excluded"])
      saturated.insert({c["horizon"].get<int>(), c["n"].get<int>()});
  const Rate rate = rate_for(estimator, metric);
  const std::string colour = style::estimator_colour(estimator);

  Panel panel;
  panel.x_label = axis.label();
  panel.y_label = style::metric_axis_label(metric);
  panel.log_x = panel.log_y = true;
  bool clipped = false, fit_labelled = false;
  Series saturated_series{
      "saturated (not fitted)", style::kSaturatedColour, Series::Style::open_points, 6, {}};
  // Anchor of the theory line: the geometric centre of one line, halved.
  double anchor_log_x = 0, anchor_log_y = 0;
  int anchor_count = 0;
  int index = 0;
  const int line_count = static_cast<int>(lines.size());
  std::vector<Series> fits;
  const nlohmann::json* exact = metric == "gap" ? exact_entry(results, family, estimator) : nullptr;
  std::vector<Series> exact_lines;
  for (const int line : lines) {
    const std::string shade = style::shade(colour, index, line_count);
    Series data{fmt::format("{} = {}", axis.line_symbol(), line),
                shade,
                Series::Style::points_with_ci,
                style::point_type(index),
                {}};
    std::vector<double> fitted_xs;
    for (const auto& [key, m] : means) {
      if (axis.line(key) != line || m.mean <= 0) continue;
      const double x = axis.x(key);
      data.points.push_back({x, m.mean, log_safe_lower(m.mean, m.ci.lower, clipped), m.ci.upper});
      if (saturated.contains(key))
        saturated_series.points.push_back({x, m.mean, m.mean, m.mean});
      else
        fitted_xs.push_back(x);
    }
    if (data.points.empty()) {
      ++index;
      continue;
    }
    // The last non-empty line (largest H or N) anchors the theory slope.
    anchor_log_x = anchor_log_y = 0;
    anchor_count = 0;
    for (const auto& p : data.points) {
      anchor_log_x += std::log(p.x);
      anchor_log_y += std::log(p.y);
      ++anchor_count;
    }
    if (has_fit && fitted_xs.size() >= 2) {
      const auto& fit = (*entry)["fit"];
      const double alpha = fit["alpha"].get<double>(), c = fit["constant"].get<double>();
      const double beta = fit["beta"].is_null() ? 0.0 : fit["beta"].get<double>();
      Series fitted{"", shade, Series::Style::fit_line, 0, {}};
      const auto [lo, hi] = std::minmax_element(fitted_xs.begin(), fitted_xs.end());
      for (const double x : {*lo, *hi}) {
        const double n = axis.against_n ? x : line, h = axis.against_n ? line : x;
        const double y = c * std::pow(n, alpha) * std::pow(h, beta);
        fitted.points.push_back({x, y, y, y});
      }
      if (!fit_labelled) {
        fitted.label =
            fit["beta"].is_null()
                ? fmt::format("fit: α = {}", format_number(alpha))
                : fmt::format("fit: α = {}, β = {}", format_number(alpha), format_number(beta));
        fit_labelled = true;
      }
      fits.push_back(std::move(fitted));
    }
    if (exact)
      for (auto& curve : exact_curves(*exact, axis, line, !exact_lines.empty()))
        exact_lines.push_back(std::move(curve));
    panel.series.push_back(std::move(data));
    ++index;
  }
  for (auto& f : fits) panel.series.push_back(std::move(f));
  for (auto& e : exact_lines) panel.series.push_back(std::move(e));
  if (!saturated_series.points.empty()) panel.series.push_back(std::move(saturated_series));
  const double slope = axis.against_n ? rate_alpha(rate) : rate_beta(rate);
  {
    const double cx = anchor_log_x / anchor_count, cy = anchor_log_y / anchor_count + std::log(0.5);
    Series reference{fmt::format("theory slope {} ({}^{{{}}})", style::rate_text(rate),
                                 axis.symbol(), format_number(slope)),
                     style::kReferenceColour,
                     Series::Style::reference_line,
                     0,
                     {}};
    for (const double x : {static_cast<double>(*xs.begin()), static_cast<double>(*xs.rbegin())}) {
      const double y = std::exp(cy + slope * (std::log(x) - cx));
      reference.points.push_back({x, y, y, y});
    }
    panel.series.push_back(std::move(reference));
  }

  Figure figure;
  figure.name = name;
  figure.title = fmt::format("{} {} on {} against {}", style::estimator_label(estimator),
                             style::metric_short(metric), family_text(family), axis.symbol());
  std::string claim = "no claim of the paper for this instance";
  if (entry && entry->contains("theory_alpha"))
    claim = fmt::format("paper: Θ({}) here", style::rate_text(rate));
  else if (entry && entry->contains("ratio_fit"))
    claim = fmt::format("paper: O({}) (upper bound)", style::rate_text(rate));
  figure.subtitle = fmt::format("mean ± 95% CI over {} trials per cell · {} · sweep {}, seed {}",
                                results.trials_per_cell, claim, results.config_name, results.seed);
  std::string caption = fmt::format(
      "Mean {} of {} per cell against {} on log-log axes, one line per {} (shades of the {} "
      "colour, "
      "darker = larger {}), with 95% normal-approximation confidence intervals over the trials.",
      style::metric_short(metric), style::estimator_label(estimator), axis.symbol(),
      axis.line_symbol(), style::estimator_label(estimator), axis.line_symbol());
  if (has_fit) {
    const auto& fit = (*entry)["fit"];
    caption += fmt::format(
        " Dashed: the least-squares fit log E[metric] = c + α log N + β log H from summary.json "
        "over "
        "the unsaturated cells: α = {} {}{} (95% bootstrap CIs).",
        format_number(fit["alpha"].get<double>()), ci_text(fit["alpha_ci"]),
        fit["beta"].is_null() ? std::string(" (one H: no β)")
                              : fmt::format(", β = {} {}", format_number(fit["beta"].get<double>()),
                                            ci_text(fit["beta_ci"])));
  } else {
    caption += " summary.json has no fit for this row.";
  }
  caption +=
      fmt::format(" Dotted: a line with the theory slope of {} ({}^{}), placed under the data.",
                  style::rate_text(rate), axis.symbol(), format_number(slope));
  if (exact) {
    int flagged = 0;
    for (const auto& cell : (*exact)["cells"]) flagged += cell["flagged"].get<bool>();
    caption += fmt::format(
        " Solid black: the exact {} over the data distribution at the grid's cells "
        "(docs/bounds.md); "
        "summary.json flags {} of {} cells whose mean is more than 4 standard errors from it.",
        (*exact)["unique"].get<bool>() ? "E[gap]"
                                       : "E[max gap] over the LP's optimal set (E[min gap] = 0)",
        flagged, (*exact)["cells"].size());
  }
  if (entry && entry->contains("verdict"))
    caption += " Verdict in summary.json: " + (*entry)["verdict"].get<std::string>() + ".";
  if (clipped) caption += " Error bars whose CI reaches 0 are cut at mean/10 (log axis).";
  figure.caption = caption;
  figure.provenance = results.provenance();
  figure.panels.push_back(std::move(panel));
  return figure;
}

}  // namespace

void add_rate_figures(const Results& results, FigureSet& set) {
  for (const auto& family : results.families)
    for (const Algorithm estimator : results.estimators(family))
      for (const char* metric : kMetrics)
        for (const bool against_n : {true, false})
          if (auto f =
                  rate_figure(results, family, estimator, metric, Axis{against_n}, set.skipped))
            set.figures.push_back(std::move(*f));
}

}  // namespace ilgap::plots
