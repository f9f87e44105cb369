// Expected missing mass of n i.i.d. samples (the coverage term of Theorem
// RE-tabular's proof, Lemma A.3 of Rajaraman et al. 2020) and its bound S/(e n).
#include <cmath>
#include <numbers>

#include "ilgap/theory.hpp"
#include "validation.hpp"

namespace ilgap {
namespace {

// (1 − p)^n via log1p, accurate for small p and large n.
double survival_power(double p, int n) {
  if (n == 0) return 1.0;
  if (p >= 1.0) return 0.0;
  return std::exp(static_cast<double>(n) * std::log1p(-p));
}

// Σ_s ρ(s)(1 − ρ(s))^n without validating ρ (expert marginals are exact).
double missing_mass_sum(const Eigen::VectorXd& distribution, int n) {
  double total = 0.0;
  for (Eigen::Index s = 0; s < distribution.size(); ++s)
    if (distribution(s) > 0.0) total += distribution(s) * survival_power(distribution(s), n);
  return total;
}

}  // namespace

// E[Σ_s ρ(s) 1{s unseen in n samples}] = Σ_s ρ(s)(1 − ρ(s))^n.
double expected_missing_mass(const Eigen::VectorXd& distribution, int n) {
  detail::require_count("missing mass", "n", n, 0);
  detail::require_distribution("missing mass", distribution);
  return missing_mass_sum(distribution, n);
}

// One term per t = 0 .. H−1, for ρ = d^E_t (the expert's exact state marginal).
std::vector<double> expected_missing_mass_per_step(const TabularMDP& mdp, int n) {
  detail::require_count("missing mass", "n", n, 0);
  const Occupancy expert = occupancy(mdp, expert_policy(mdp));
  std::vector<double> per_step;
  per_step.reserve(static_cast<std::size_t>(mdp.horizon()));
  for (int t = 0; t < mdp.horizon(); ++t)
    per_step.push_back(missing_mass_sum(expert.state_marginal(t), n));
  return per_step;
}

double expected_missing_mass(const TabularMDP& mdp, int n) {
  double total = 0.0;
  for (const double term : expected_missing_mass_per_step(mdp, n)) total += term;
  return total;
}

MissingMassReport missing_mass_report(const TabularMDP& mdp, int n) {
  MissingMassReport report;
  report.expected = expected_missing_mass_per_step(mdp, n);
  const Occupancy expert = occupancy(mdp, expert_policy(mdp));
  for (int t = 0; t < mdp.horizon(); ++t) {
    const long support = (expert.state_marginal(t).array() > 0.0).count();
    report.support.push_back(support);
    report.bound.push_back(missing_mass_bound(static_cast<double>(support), n));
    report.total += report.expected[static_cast<std::size_t>(t)];
  }
  report.bound_total = mdp.horizon() * missing_mass_bound(mdp.states(), n);
  return report;
}

// ρ(1 − ρ)^n ≤ ρ e^{−nρ} ≤ 1/(e n) for each of the S atoms.
double missing_mass_bound(double support_size, double n) {
  if (!(support_size >= 0.0 && n >= 0.0))
    throw InputError("missing mass bound: support size and n must be non-negative");
  if (n == 0.0) return HUGE_VAL;
  return support_size / (std::numbers::e * n);
}

}  // namespace ilgap
