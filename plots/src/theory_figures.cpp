// Theory figures, computed here from the bounds module (no results directory):
// Lemma 7's exact probabilities with Monte Carlo points, and the expected
// missing mass of the tabular oracle with Monte Carlo points. Seeds are fixed
// (kTheorySeed), so the figures are reproducible bit for bit.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "figures.hpp"
#include "ilgap/dataset.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/theory.hpp"
#include "style.hpp"

namespace ilgap::plots {
namespace {

inline constexpr std::uint64_t kTheorySeed = 20221128;
inline constexpr const char* kCurveColours[] = {"#CC79A7", "#56B4E9", "#E69F00"};

std::vector<int> log_spaced(int lo, int hi, int count) {
  std::set<int> out;
  for (int i = 0; i < count; ++i)
    out.insert(static_cast<int>(std::lround(
        lo * std::pow(static_cast<double>(hi) / lo, static_cast<double>(i) / (count - 1)))));
  return {out.begin(), out.end()};
}

PlotPoint frequency_point(double n, const EventFrequency& f) {
  return {n, f.probability, std::max(f.probability - 2 * f.standard_error, 1e-12),
          f.probability + 2 * f.standard_error};
}

Figure lemma7_figure() {
  constexpr int kHorizon = 4, kDatasets = 4000;
  constexpr double kPaperC = 2.0, kSmallC = 0.5;
  Panel panel;
  panel.x_label = "N (expert trajectories)";
  panel.y_label = "probability";
  panel.log_x = panel.log_y = true;
  Series e2{"Pr(E2), exact", kCurveColours[1], Series::Style::line, 0, {}};
  Series small{"Pr(E1∩E2∩E3), c = 1/2", kCurveColours[0], Series::Style::line, 0, {}};
  Series paper{"Pr(E1∩E2∩E3), c = 2 (paper)", kCurveColours[2], Series::Style::line, 0, {}};
  // The exact curve at the Monte Carlo N too (perfect squares are local peaks).
  std::vector<int> grid = log_spaced(20, 6400, 160);
  grid.insert(grid.end(), {25, 100, 400, 1600});
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  for (const int n : grid) {
    const auto p2 = lemma7_probabilities(n, kPaperC), p05 = lemma7_probabilities(n, kSmallC);
    const double x = n;
    e2.points.push_back({x, p2.e2, p2.e2, p2.e2});
    if (p05.e1_e2_e3 > 0) small.points.push_back({x, p05.e1_e2_e3, p05.e1_e2_e3, p05.e1_e2_e3});
    if (p2.e1_e2_e3 > 0) paper.points.push_back({x, p2.e1_e2_e3, p2.e1_e2_e3, p2.e1_e2_e3});
  }
  Series e2_mc{"Monte Carlo ± 2 s.e.", kCurveColours[1], Series::Style::markers_with_ci, 5, {}};
  Series small_mc{"", kCurveColours[0], Series::Style::markers_with_ci, 7, {}};
  for (const int n : {25, 100, 400, 1600}) {
    InstanceParameters parameters;
    parameters.n = n;
    parameters.horizon = kHorizon;
    const TabularMDP mdp = build_mdp(mm_lower_bound(parameters));
    Rng rng(trial_seed(kTheorySeed, mdp.name(), n, kHorizon, 0));
    const Lemma7Estimate estimate = lemma7_monte_carlo(mdp, n, kDatasets, rng, kSmallC);
    e2_mc.points.push_back(frequency_point(n, estimate.e2));
    if (estimate.e1_e2_e3.probability > 0)
      small_mc.points.push_back(frequency_point(n, estimate.e1_e2_e3));
  }
  panel.series = {std::move(e2), std::move(small), std::move(paper), std::move(e2_mc),
                  std::move(small_mc)};
  Figure figure;
  figure.name = "lemma7";
  figure.title = "Lemma 7 on mm-lower-bound: Pr(E1 ∩ E2 ∩ E3) against N";
  figure.subtitle = fmt::format(
      "exact (Boost.Math binomials) with Monte Carlo on {} datasets per N, "
      "H = {}, seed {}; E3: δ ≥ c/√N",
      kDatasets, kHorizon, kTheorySeed);
  figure.caption = fmt::format(
      "Exact probabilities of Lemma 7's events from bounds/ lemma7_probabilities, against N, with "
      "Monte Carlo frequencies (± 2 standard errors) from lemma7_monte_carlo on {} datasets of "
      "mm-lower-bound (H = {}) per N. Theorem tvlb needs Pr(E1 ∩ E2 ∩ E3) ≥ C > 0 independent of "
      "N: "
      "the curves are flat in N, but with the paper's c = 2 the constant is about 2·10^-5 "
      "(E3 asks for 4 standard deviations), too rare to sample, so Monte Carlo points are shown "
      "for c = 1/2 and for Pr(E2), which does not depend on c. Computed by `ilgap plot` itself "
      "from "
      "the bounds module with the fixed seed {} (stream trial_seed(seed, mm-lower-bound, N, H, "
      "0)), "
      "not read from any results directory.",
      kDatasets, kHorizon, kTheorySeed);
  figure.provenance = fmt::format(
      "computed by ilgap plot (bounds module), fixed seed {}; no results directory", kTheorySeed);
  figure.panels.push_back(std::move(panel));
  return figure;
}

Figure missing_mass_figure() {
  constexpr int kDatasets = 300;
  InstanceParameters parameters;
  parameters.n = 100;
  parameters.horizon = 20;
  parameters.states = 6;
  parameters.actions = 2;
  parameters.seed = kTheorySeed;
  const TabularMDP mdp = build_mdp(bc_lower_bound(parameters));
  const int states = mdp.states(), horizon = mdp.horizon();
  Panel panel;
  panel.x_label = "n (trajectories in D1)";
  panel.y_label = "Σ_t E[missing mass of d^E_t]";
  panel.log_x = panel.log_y = true;
  Series exact{"exact", kCurveColours[0], Series::Style::line, 0, {}};
  Series bound{"bound S H/(e n)", style::kReferenceColour, Series::Style::reference_line, 0, {}};
  for (const int n : log_spaced(1, 2000, 120)) {
    const double m = expected_missing_mass(mdp, n), b = missing_mass_bound(states, n) * horizon;
    if (m >= 1e-4) exact.points.push_back({static_cast<double>(n), m, m, m});
    bound.points.push_back({static_cast<double>(n), b, b, b});
  }
  Series sampled{"Monte Carlo ± 2 s.e.", kCurveColours[0], Series::Style::markers_with_ci, 7, {}};
  for (const int n : {2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000}) {
    Rng rng(trial_seed(kTheorySeed, mdp.name(), n, horizon, 0));
    double sum = 0, sum_squares = 0;
    for (int k = 0; k < kDatasets; ++k) {
      const Dataset data = sample_dataset(mdp, n, rng);
      const double v = expected_non_membership(mdp, tabular_membership(mdp, data));
      sum += v;
      sum_squares += v * v;
    }
    const double mean = sum / kDatasets;
    const double se =
        std::sqrt(std::max(0.0, sum_squares / kDatasets - mean * mean) / (kDatasets - 1));
    if (mean > 0)
      sampled.points.push_back(
          {static_cast<double>(n), mean, std::max(mean - 2 * se, mean / 10), mean + 2 * se});
  }
  panel.series = {std::move(exact), std::move(bound), std::move(sampled)};
  Figure figure;
  figure.name = "missing-mass";
  figure.title =
      fmt::format("Missing mass of the tabular oracle on bc-lower-bound (S = {}, A = {}, H = {})",
                  states, mdp.actions(), horizon);
  figure.subtitle = fmt::format(
      "exact Σ_t Σ_s d^E_t(s)(1 − d^E_t(s))^n; Monte Carlo: {} datasets per n, "
      "seed {}; instance tuned to N = {}",
      kDatasets, kTheorySeed, parameters.n);
  figure.caption = fmt::format(
      "Σ_t E_{{D1}} E_E[1 − M(s_t, t)] for the tabular membership oracle built from n expert "
      "trajectories: the exact expected missing mass of the expert's state marginals (bounds/ "
      "expected_missing_mass), the bound S H/(e n) used in the proof of Theorem RE-tabular, and "
      "Monte Carlo means (± 2 standard errors) over {} sampled datasets per n (curve cut at 1e-4). "
      "The bound decays like 1/n, which gives RE its S H^{{3/2}}/N term; on this instance the rare "
      "states have mass 1/(N+1), so the exact value meets the bound near n = N and falls off "
      "exponentially beyond. Computed by `ilgap plot` itself "
      "from the bounds module with the fixed seed {} (stream trial_seed(seed, instance, n, H, 0)), "
      "not read from any results directory.",
      kDatasets, kTheorySeed);
  figure.provenance = fmt::format(
      "computed by ilgap plot (bounds module), fixed seed {}; no results directory", kTheorySeed);
  figure.panels.push_back(std::move(panel));
  return figure;
}

}  // namespace

void add_theory_figures(FigureSet& set) {
  set.figures.push_back(lemma7_figure());
  set.figures.push_back(missing_mass_figure());
  add_linear_theory_figures(set);
}

}  // namespace ilgap::plots
