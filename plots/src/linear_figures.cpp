// Theory figures of the linear-expert setting (docs/linear.md), computed here
// from the bounds module and seeded sphere instances (no results directory):
// the weak-margin lemma's μ against the sphere's Pr(margin < η)/η, and Lemma
// Etheta's disagreement mass against the angle.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "figures.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"
#include "ilgap/linear_theory.hpp"

namespace ilgap::plots {
namespace {

inline constexpr std::uint64_t kLinearSeed = 20221128;
inline constexpr int kStates = 100000;
inline constexpr const char* kColours[] = {"#0072B2", "#E69F00", "#009E73"};

LinearMDP sphere(int dimension) {
  LinearInstanceParameters p;
  p.states = kStates;
  p.dimension = dimension;
  p.horizon = 1;
  p.seed = kLinearSeed;
  return build_linear_mdp(linear_instance(p));
}

Figure weak_margin_figure() {
  Panel panel;
  panel.x_label = "η (margin)";
  panel.y_label = "Pr(margin < η) / η";
  panel.log_x = true;
  std::vector<Series> series;
  const int dimensions[] = {2, 4, 8};
  for (int k = 0; k < 3; ++k) {
    const int d = dimensions[k];
    const LinearMDP mdp = sphere(d);
    const Eigen::VectorXd& theta = mdp.expert_parameter(0);
    std::vector<double> margins;
    for (int s = 0; s < mdp.good_states(); ++s) margins.push_back(linear_margin(mdp, 0, s, theta));
    std::sort(margins.begin(), margins.end());
    const double lemma = weak_margin_lemma_mu(d, 1.0);
    Series population{
        fmt::format("d = {}: sphere population", d), kColours[k], Series::Style::line, 0, {}};
    Series instance{fmt::format("d = {}: {} states", d, kStates),
                    kColours[k],
                    Series::Style::markers_with_ci,
                    7,
                    {}};
    Series bound{fmt::format("d = {}: lemma 2√d = {:.2f}", d, lemma),
                 kColours[k],
                 Series::Style::reference_line,
                 0,
                 {}};
    for (int i = 0; i <= 60; ++i) {
      const double eta = 1e-3 * std::pow(1.0 / (1e-3 * lemma), i / 60.0);  // up to 1/μ
      const double f = sphere_margin_cdf(d, eta) / eta;
      population.points.push_back({eta, f, f, f});
      bound.points.push_back({eta, lemma, lemma, lemma});
      if (i % 5 == 0) {
        const auto below = std::lower_bound(margins.begin(), margins.end(), eta) - margins.begin();
        const double p = static_cast<double>(below) / kStates;
        const double se = std::sqrt(p * (1 - p) / kStates) / eta;
        instance.points.push_back(
            {eta, p / eta, std::max(p / eta - 2 * se, 0.0), p / eta + 2 * se});
      }
    }
    series.push_back(std::move(population));
    series.push_back(std::move(instance));
    series.push_back(std::move(bound));
  }
  panel.series = std::move(series);
  Figure figure;
  figure.name = "weak-margin";
  figure.title = "Weak-margin lemma under A:bd on the sphere family";
  // Enhanced text: c_{max}, not c_max (which would subscript only the m).
  figure.subtitle = fmt::format(
      "Pr(|⟨θ, U⟩| < η)/η: population I_{{η²}}(½, (d−1)/2), {} states "
      "(seed {}); dotted: the lemma's 2·c_{{max}}·√d, c_{{max}} = 1",
      kStates, kLinearSeed);
  figure.caption =
      "A:wm with α = 1 asks Pr(margin < η) ≤ μη for η ≤ 1/μ; the curves are Pr(margin < η)/η for "
      "the sphere family's margin |⟨θ, u_s⟩| (lines: the population, from Boost.Math's incomplete "
      "beta; markers: a seeded instance, ±2 binomial s.e.), drawn up to η = 1/μ_lemma. Every curve "
      "stays below its dotted line, the lemma's 2√d: the lemma holds with room, the population's "
      "smallest valid μ being about √(2d/π) ≈ 0.8√d for small η (2/π, 1.27, 2.04 for d = 2, 4, 8).";
  figure.provenance = fmt::format(
      "computed by ilgap plot (bounds module, linear-sphere instances), fixed seed {}; no results "
      "directory",
      kLinearSeed);
  figure.panels.push_back(std::move(panel));
  return figure;
}

Figure etheta_figure() {
  constexpr int kDimension = 4;
  const LinearMDP mdp = sphere(kDimension);
  const Eigen::VectorXd& truth = mdp.expert_parameter(0);
  // A unit direction orthogonal to θ*, to rotate θ̂ away from it by a chosen angle.
  Eigen::VectorXd orthogonal = Eigen::VectorXd::Unit(kDimension, 0);
  orthogonal -= orthogonal.dot(truth) * truth;
  orthogonal.normalize();
  Panel panel;
  panel.x_label = "angle between θ̂ and θ* (radians)";
  panel.y_label = "disagreement mass Pr_ρ(π^θ̂ ≠ π^E)";
  panel.log_x = panel.log_y = true;
  Series arc{
      "angle/π (Lemma Etheta, c_{min} = c_{max} = 1)", kColours[0], Series::Style::line, 0, {}};
  Series chord{
      "‖θ̂ − θ*‖₂/π (the lemma's lower bound)", kColours[1], Series::Style::reference_line, 0, {}};
  Series measured{fmt::format("{} states, d = {}", kStates, kDimension),
                  kColours[2],
                  Series::Style::markers_with_ci,
                  7,
                  {}};
  for (int i = 0; i <= 40; ++i) {
    const double angle = 1e-3 * std::pow(2000.0, i / 40.0);  // 1e-3 .. 2 radians
    const Eigen::VectorXd estimate = std::cos(angle) * truth + std::sin(angle) * orthogonal;
    const double p = angle / std::numbers::pi;
    arc.points.push_back({angle, p, p, p});
    const double c = (estimate - truth).norm() / std::numbers::pi;
    chord.points.push_back({angle, c, c, c});
    if (i % 4 == 0) {
      const double m = disagreement_mass(mdp, 0, estimate);
      const double se = std::sqrt(p * (1 - p) / kStates);
      if (m > 0) measured.points.push_back({angle, m, std::max(m - 2 * se, m / 10), m + 2 * se});
    }
  }
  panel.series = {std::move(arc), std::move(chord), std::move(measured)};
  Figure figure;
  figure.name = "lemma-etheta";
  figure.title = "Lemma Etheta on the sphere family: disagreement mass against the angle";
  figure.subtitle = fmt::format("θ̂ rotated from θ* by the angle; {} states, d = {}, seed {}",
                                kStates, kDimension, kLinearSeed);
  figure.caption =
      "Lemma Etheta's proof: under A:bd the disagreement mass of θ̂ is at least c_min·angle/π (the "
      "set difference of two hemispheres), and the angle is at least the chord ‖θ̂ − θ*‖₂. On the "
      "sphere family (c_min = c_max = 1) the mass equals angle/π; markers are the exact mass under "
      "ρ of a seeded instance (±2 binomial s.e.), the solid line angle/π, the dotted line the "
      "chord/π. So ‖θ̂ − θ*‖₂ ≤ π·(0-1 error) turns a classifier's generalisation error into the "
      "parameter error that the margin oracle needs.";
  figure.provenance = fmt::format(
      "computed by ilgap plot (linear-sphere instance), fixed seed {}; no results directory",
      kLinearSeed);
  figure.panels.push_back(std::move(panel));
  return figure;
}

}  // namespace

void add_linear_theory_figures(FigureSet& set) {
  set.figures.push_back(weak_margin_figure());
  set.figures.push_back(etheta_figure());
}

}  // namespace ilgap::plots
