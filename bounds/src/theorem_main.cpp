// Theorem main / main-general's terms L1, L2, L3 and Lemma B1's bound, computed
// exactly under the expert's occupancy; Theorem RE-tabular's bound.
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/theory.hpp"
#include "validation.hpp"

namespace ilgap {
namespace {

void require_shapes(const TabularMDP& mdp, const Membership& membership) {
  if (membership.horizon() != mdp.horizon() || membership.states() != mdp.states())
    throw InputError(
        fmt::format("membership oracle is {} steps x {} states, the MDP {} steps x {} states",
                    membership.horizon(), membership.states(), mdp.horizon(), mdp.states()));
}

void require_shapes(const TabularMDP& mdp, const Policy& policy) {
  if (policy.horizon() != mdp.horizon() || policy.states() != mdp.states() ||
      policy.actions() != mdp.actions())
    throw InputError(fmt::format(
        "BC policy is {} steps x {} states x {} actions, the MDP {} x {} x {}", policy.horizon(),
        policy.states(), policy.actions(), mdp.horizon(), mdp.states(), mdp.actions()));
}

// Σ_t Σ_s d^E_t(s) · weight(t, s) under the expert's exact state marginals.
template <class Weight>
double expert_expectation(const TabularMDP& mdp, Weight weight) {
  const Occupancy expert = occupancy(mdp, expert_policy(mdp));
  double total = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t) {
    const Eigen::VectorXd marginal = expert.state_marginal(t);
    for (int s = 0; s < mdp.states(); ++s)
      if (marginal(s) > 0.0) total += marginal(s) * weight(t, s);
  }
  return total;
}

}  // namespace

double union_log_factor(double log_fmax, int horizon, double delta) {
  if (!(delta > 0.0 && delta < 1.0))
    throw InputError(fmt::format("delta: {} is not in (0, 1)", delta));
  if (horizon < 1) throw InputError(fmt::format("horizon: {} must be at least 1", horizon));
  if (!std::isfinite(log_fmax) || log_fmax < 0.0)
    throw InputError(fmt::format("log F_max: {} must be finite and non-negative", log_fmax));
  return log_fmax + std::log(static_cast<double>(horizon)) - std::log(delta);
}

// Lemma B1, eq. (17): H Σ_h E_E[M(s_h,h) TV(π^E_h(·|s_h), π^BC_h(·|s_h))], TV = ½L1.
double lemma_b1_bound(const TabularMDP& mdp, const Membership& membership, const Policy& bc) {
  require_shapes(mdp, membership);
  require_shapes(mdp, bc);
  const double sum = expert_expectation(mdp, [&](int t, int s) {
    const int expert_action = mdp.expert_action(t, s);
    double l1 = 0.0;
    for (int a = 0; a < mdp.actions(); ++a)
      l1 += std::abs((a == expert_action ? 1.0 : 0.0) - bc(t, s, a));
    return membership.at(t, s) * 0.5 * l1;
  });
  return mdp.horizon() * sum;
}

// The coverage sum of L2: Σ_t E_E[1 − M(s_t, t)].
double expected_non_membership(const TabularMDP& mdp, const Membership& membership) {
  require_shapes(mdp, membership);
  return expert_expectation(mdp, [&](int t, int s) { return 1.0 - membership.at(t, s); });
}

// Theorem main (N_rep = ∞) and Theorem main-general (its L3 for finite N_rep).
TheoremMainTerms theorem_main_terms(const TabularMDP& mdp, const Membership& membership,
                                    const Policy& bc, const TheoremMainParameters& parameters) {
  detail::require_count("theorem main", "N", parameters.n, 1);
  detail::require_count("theorem main", "N_rep", parameters.replay_rollouts, 0);
  const double horizon = mdp.horizon();
  TheoremMainTerms terms;
  terms.log_factor = union_log_factor(parameters.log_fmax, mdp.horizon(), parameters.delta);
  terms.non_membership = expected_non_membership(mdp, membership);
  terms.l1 = lemma_b1_bound(mdp, membership, bc);
  terms.l2 = std::pow(horizon, 1.5) *
             std::sqrt(terms.log_factor / parameters.n * terms.non_membership / horizon);
  if (parameters.replay_rollouts > 0) {
    const double per_rollout = terms.log_factor / parameters.replay_rollouts;
    terms.l3 = horizon * std::sqrt(per_rollout) + horizon * per_rollout;
  }
  terms.tail = terms.log_factor / parameters.n;
  return terms;
}

// Theorem RE-tabular: min(S H^{3/2}/N, H √(S/N)) log(S H/δ).
double re_tabular_bound(double states, double horizon, double n, double delta) {
  if (!(states > 0.0 && horizon > 0.0 && n > 0.0))
    throw InputError(fmt::format(
        "RE-tabular bound: states, horizon and n must be positive, got S = {}, H = {}, N = {}",
        states, horizon, n));
  if (!(delta > 0.0 && delta < 1.0))
    throw InputError(fmt::format("delta: {} is not in (0, 1)", delta));
  const double rate =
      std::min(states * std::pow(horizon, 1.5) / n, horizon * std::sqrt(states / n));
  return rate * std::log(states * horizon / delta);
}

TheoremMainReport theorem_main_report(const TabularMDP& mdp, const Dataset& data, double split,
                                      int replay_rollouts, std::optional<double> log_fmax,
                                      double delta) {
  EstimatorOptions options;
  options.split = split;
  const ReplayEstimate re = replay_estimate(mdp, data, options);
  TheoremMainReport report;
  report.d1_size = re.d1_size;
  report.parameters.n = data.size();
  report.parameters.replay_rollouts = replay_rollouts;
  report.parameters.log_fmax = log_fmax.value_or(static_cast<double>(mdp.states()));
  report.parameters.delta = delta;
  report.terms = theorem_main_terms(mdp, re.membership, re.bc, report.parameters);
  report.re_tabular_bound = re_tabular_bound(mdp.states(), mdp.horizon(), data.size(), delta);
  report.expected_missing_mass_d1 = expected_missing_mass(mdp, re.d1_size);
  return report;
}

}  // namespace ilgap
