// Cross-estimator figures: Figure samp on the mixture (BC, MM and RE gaps
// against N, Remark bothbad) and the estimation error Σ_t TV(d^E_t, target_t)
// of MM's empirical target and RE's replay target.
#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "figures.hpp"
#include "style.hpp"

namespace ilgap::plots {
namespace {

// One series per estimator of a metric at one H, against N.
Series estimator_series(const Results& results, const Family& family, Algorithm estimator,
                        const std::string& metric, int horizon, int index, bool& clipped) {
  Series s{style::estimator_label(estimator),
           style::estimator_colour(estimator),
           Series::Style::points_with_ci,
           style::point_type(index),
           {}};
  for (const auto& [key, m] : results.cell_means(family, estimator, metric))
    if (key.first == horizon && m.mean > 0)
      s.points.push_back({static_cast<double>(key.second), m.mean,
                          log_safe_lower(m.mean, m.ci.lower, clipped), m.ci.upper});
  return s;
}

std::set<int> horizons_of(const Results& results, const Family& family) {
  std::set<int> out;
  for (const auto& r : results.rows)
    if (r.instance == family.instance && r.states == family.states) out.insert(r.horizon);
  return out;
}

bool has(const std::vector<Algorithm>& list, Algorithm a) {
  return std::find(list.begin(), list.end(), a) != list.end();
}

}  // namespace

void add_comparison_figures(const Results& results, FigureSet& set) {
  bool any_mixture = false;
  for (const auto& family : results.families) {
    const auto estimators = results.estimators(family);
    // Figure samp (the mixture of Remark bothbad).
    if (family.instance == "mixture")
      for (const int horizon : horizons_of(results, family)) {
        any_mixture = true;
        Figure figure;
        figure.name = fmt::format("samp-{}-H{}", family_stem(family), horizon);
        Panel panel;
        panel.x_label = "N (expert trajectories)";
        panel.y_label = style::metric_axis_label("gap");
        panel.log_x = panel.log_y = true;
        bool clipped = false;
        int index = 0;
        for (const Algorithm e : estimators) {
          auto s = estimator_series(results, family, e, "gap", horizon, index++, clipped);
          if (!s.points.empty()) panel.series.push_back(std::move(s));
        }
        if (panel.series.empty()) {
          set.skipped.emplace_back(figure.name, "every gap is 0");
          continue;
        }
        figure.title =
            fmt::format("Figure samp: BC, MM and RE on {}, H = {}", family_text(family), horizon);
        figure.subtitle =
            fmt::format("mean gap ± 95% CI over {} trials per cell · sweep {}, seed {}",
                        results.trials_per_cell, results.config_name, results.seed);
        figure.caption = fmt::format(
            "The paper's Figure samp on the mixture of Remark bothbad (a fair coin between "
            "mm-lower-bound and bc-lower-bound): mean imitation gap of BC, MM and RE against N on "
            "log-log axes with 95% CIs. The paper expects RE to follow MM's small-N behaviour and "
            "to "
            "beat both BC and MM once N is large (summary.json's mixture_comparison has the "
            "verdict "
            "at each N).{}",
            clipped ? " Error bars whose CI reaches 0 are cut at mean/10 (log axis)." : "");
        figure.provenance = results.provenance();
        figure.panels.push_back(std::move(panel));
        set.figures.push_back(std::move(figure));
      }

    // Estimation error of the matched targets.
    if (!has(estimators, Algorithm::mm) && !has(estimators, Algorithm::re)) continue;
    Figure figure;
    figure.name = fmt::format("estimation-error-{}", family_stem(family));
    bool clipped = false;
    for (const int horizon : horizons_of(results, family)) {
      Panel panel;
      panel.title = fmt::format("H = {}", horizon);
      panel.x_label = "N (expert trajectories)";
      panel.y_label = "Σ_t TV(d^E_t, target_t)";
      panel.log_x = panel.log_y = true;
      int index = 1;
      for (const Algorithm e : {Algorithm::mm, Algorithm::re}) {
        if (!has(estimators, e)) continue;
        auto s =
            estimator_series(results, family, e, "estimation_error", horizon, index++, clipped);
        s.label = e == Algorithm::mm ? "MM: empirical target d^D" : "RE: replay target";
        if (!s.points.empty()) panel.series.push_back(std::move(s));
      }
      if (!panel.series.empty()) figure.panels.push_back(std::move(panel));
    }
    if (figure.panels.empty()) {
      set.skipped.emplace_back(figure.name, "every estimation error is 0");
      continue;
    }
    const auto [rows, columns] = panel_layout(static_cast<int>(figure.panels.size()));
    figure.rows = rows;
    figure.columns = columns;
    figure.title = fmt::format("Estimation error of the matched target on {}", family_text(family));
    figure.subtitle = fmt::format("mean ± 95% CI over {} trials per cell · sweep {}, seed {}",
                                  results.trials_per_cell, results.config_name, results.seed);
    if (figure.panels.size() == 1) {
      figure.subtitle = figure.panels[0].title + " · " + figure.subtitle;
      figure.panels[0].title.clear();
    }
    figure.caption = fmt::format(
        "Σ_t TV(d^E_t, target_t) against N, one panel per H: the error of the expert visitation "
        "estimate each learner matches — MM's empirical distribution of the data and RE's replay "
        "estimate (BC rollouts on the D1 support plus the D2 residual, Algorithm 1). Theory: the "
        "empirical error decays like H√(S/N), the replay error like S H^{{3/2}}/N (proof of "
        "Theorem main).{}",
        clipped ? " Error bars whose CI reaches 0 are cut at mean/10 (log axis)." : "");
    figure.provenance = results.provenance();
    set.figures.push_back(std::move(figure));
  }
  if (!any_mixture) set.skipped.emplace_back("samp", "the results have no mixture grid");
}

}  // namespace ilgap::plots
