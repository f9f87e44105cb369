#pragma once
// The figure builders: each turns read results (or the bounds module) into
// Figures, without drawing. docs/figures.md lists what each one makes.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ilgap/figure.hpp"
#include "results.hpp"

namespace ilgap::plots {

struct FigureSet {
  std::vector<Figure> figures;
  std::vector<std::pair<std::string, std::string>> skipped;  // (figure name, why)
};

// rate-FAMILY-EST-METRIC-vs-n and -vs-h: log-log means with CIs, the summary's
// fit and the theory slope.
void add_rate_figures(const Results& results, FigureSet& set);
// rate-vs-s-INSTANCE-A-EST-METRIC: a state fit's cell means against S, one line
// per (H, N), with the claim's finite-S and S → ∞ slopes (state_figures.cpp).
void add_state_figures(const Results& results, FigureSet& set);
// constant-FAMILY-EST-METRIC: metric / theory rate per cell, one panel per H.
void add_constant_figures(const Results& results, FigureSet& set);
// samp-FAMILY-H: BC, MM, RE gaps on the mixture (Figure samp, Remark bothbad);
// estimation-error-FAMILY: MM's empirical and RE's replay target errors.
void add_comparison_figures(const Results& results, FigureSet& set);
// lemma7 and missing-mass: exact curves with Monte Carlo points (fixed seeds).
void add_theory_figures(FigureSet& set);
// weak-margin and lemma-etheta: the linear-expert lemmas on sphere instances
// (linear_figures.cpp, fixed seed).
void add_linear_theory_figures(FigureSet& set);

// A walker experiment's results directory (summary.json of kind
// walker-experiment, written by `ilgap walker experiment`).
bool is_walker_experiment(const std::filesystem::path& dir);
// walker-returns-ENV: the final return against N per estimator, one panel per
// variant, with the expert's return as a line (the paper's Figures res and
// moreres) and, beside it, the paired differences of summary.json; cells
// without trials are skipped. walker-curves-ENV-VARIANT-nN: the games'
// learning curves against environment steps, per cell and N with trials
// (walker_figures.cpp).
void add_walker_figures(const std::filesystem::path& dir, FigureSet& set);

// The games' learning curves at N from curves.csv: a compass experiment's
// file, or with `cell` one (env, variant) of a walker experiment's.
struct CurveCell {
  std::string env, variant;
};
Figure learning_curves_figure(const std::filesystem::path& curves_csv, int n,
                              const std::optional<CurveCell>& cell, const std::string& name,
                              const std::string& title);

// Helpers shared by the builders.
std::string format_number(double value);  // 0.512, 1.2e-05
// Lower end of an error bar on a log axis: the CI's, or mean/10 if the CI
// reaches 0 (`clipped` is set then).
double log_safe_lower(double mean, double lower, bool& clipped);
// Rows × columns for k panels.
std::pair<int, int> panel_layout(int panels);

}  // namespace ilgap::plots
