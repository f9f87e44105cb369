// One run of BC, MM and RE in the linear-expert setting (linear_estimators.hpp).
#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/linear_estimators.hpp"

namespace ilgap {
namespace {

Occupancy sum(Occupancy a, const Occupancy& b) {
  for (int t = 0; t < a.horizon(); ++t) a.at(t) += b.at(t);
  return a;
}

Occupancy empirical_visits(const LinearMDP& mdp, const Dataset& data) {
  Occupancy visits(mdp.horizon(), mdp.states(), mdp.actions());
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t)
      visits(t, data.state(i, t), data.action(i, t)) += 1.0 / data.size();
  return visits;
}

// Step means of BC's parameter error, angle and disagreement mass.
void describe_bc(const LinearMDP& mdp, const LinearBc& bc, double& distance, double& angle,
                 double* disagreement) {
  distance = angle = 0.0;
  if (disagreement) *disagreement = 0.0;
  const int H = mdp.horizon();
  for (int t = 0; t < H; ++t) {
    const ParameterError e = parameter_error(bc.at(t).theta, mdp.expert_parameter(t));
    distance += e.distance / H;
    angle += e.angle / H;
    if (disagreement) *disagreement += disagreement_mass(mdp, t, bc.at(t).theta) / H;
  }
}

}  // namespace

LinearOutcome run_linear_estimators(const LinearMDP& mdp, const Occupancy& expert_occupancy,
                                    const Dataset& data, const LinearEstimatorOptions& options,
                                    LinearMatchingLp* lp) {
  const int H = mdp.horizon();
  LinearOutcome out;
  out.expert_value = linear_expected_reward(mdp, expert_occupancy);
  const Eigen::MatrixXd expert_moments = reward_feature_moments(mdp, expert_occupancy);

  // BC on all of D.
  const LinearBc bc = linear_behavioural_cloning(mdp, data, options.bc);
  const Occupancy bc_occupancy = linear_occupancy(mdp, bc.policy);
  out.bc_gap = out.expert_value - linear_expected_reward(mdp, bc_occupancy);
  out.bc_worst_case_gap = linear_ipm(expert_moments, reward_feature_moments(mdp, bc_occupancy));
  describe_bc(mdp, bc, out.bc_parameter_error, out.bc_angle, &out.bc_disagreement);

  // RE: BC and M on D1, replay term by the exact forward pass, residual on D2.
  const int n1 = split_size(data.size(), options.split);
  const Dataset d1 = data.slice(0, n1);
  out.bc_d1 = linear_behavioural_cloning(mdp, d1, options.bc);
  double unused_angle = 0.0;
  describe_bc(mdp, out.bc_d1, out.re_parameter_error, unused_angle, nullptr);
  const std::vector<double> epsilons =
      oracle_epsilons(mdp, out.bc_d1, options.oracle, data.slice(n1, data.size()));
  std::vector<double> thresholds;
  for (const double e : epsilons) {
    thresholds.push_back(2.0 * mdp.lipschitz() * e);
    out.re_epsilon += e / H;
  }
  const Membership m = margin_membership(mdp, out.bc_d1.thetas(), thresholds);
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < mdp.good_states(); ++s) {
      const double expert_mass = expert_occupancy.at(t).row(s).sum();
      out.re_unmasked += expert_mass * (1.0 - m.at(t, s)) / H;
      if (m.at(t, s) > 0.0 && out.bc_d1.policy(t, s, mdp.expert_action(t, s)) < 1.0)
        out.re_agreement_violations += expert_mass;
    }
  const Dataset second =
      options.second_term == SecondTerm::all ? data : data.slice(n1, data.size());
  const Occupancy target = sum(linear_replay_term(mdp, out.bc_d1.policy, m),
                               empirical_residual_term(mdp.states(), mdp.actions(), m, second));
  const Eigen::MatrixXd re_moments = reward_feature_moments(mdp, target);
  out.re_estimation_error = linear_ipm(expert_moments, re_moments);
  out.re_estimation_error_l2 = linear_ipm_l2(expert_moments, re_moments);

  // MM: the empirical moments of D.
  const Eigen::MatrixXd mm_moments = reward_feature_moments(mdp, empirical_visits(mdp, data));
  out.mm_estimation_error = linear_ipm(expert_moments, mm_moments);
  out.mm_estimation_error_l2 = linear_ipm_l2(expert_moments, mm_moments);

  if (options.solve_lp) {
    if (!lp) throw InputError("linear estimators: solve_lp needs a LinearMatchingLp");
    const auto re = lp->solve(re_moments, out.bc_d1.policy);
    out.re_gap = out.expert_value - linear_expected_reward(mdp, re.occupancy);
    out.re_objective = re.objective;
    out.re_worst_case_gap = linear_ipm(expert_moments, reward_feature_moments(mdp, re.occupancy));
    const auto mm = lp->solve(mm_moments, bc.policy);
    out.mm_gap = out.expert_value - linear_expected_reward(mdp, mm.occupancy);
    out.mm_objective = mm.objective;
    out.mm_worst_case_gap = linear_ipm(expert_moments, reward_feature_moments(mdp, mm.occupancy));
  }
  return out;
}

}  // namespace ilgap
