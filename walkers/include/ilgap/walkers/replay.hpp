#pragma once
// The replay estimate of the expert's state-action visitation (Algorithm 1,
// lines 4-6): N_rep rollouts of pi^BC weighted by their prefix weights, plus
// D2's expert trajectories weighted by one minus theirs,
//   E^(f) = E_Drep[(1/H) sum_t f(s_t,a_t) P_t] + E_D2[(1/H) sum_t f(s_t,a_t) (1 - P_t)],
// returned as a weighted sample of (s, a, t) for moment matching (the
// paper's target), or the target of the paper's released code (see
// ReplayTarget::code).

#include <Eigen/Core>
#include <span>
#include <string_view>
#include <vector>

#include "ilgap/walkers/oracles.hpp"

namespace ilgap::walkers {

struct WeightedSample {
  Eigen::MatrixXd observations;  // obs_dim x n
  Eigen::MatrixXd actions;       // act_dim x n
  Eigen::VectorXi steps;         // t (0-based)
  Eigen::VectorXi source;        // 0 = replay rollout, 1 = D2
  Eigen::VectorXd weights;       // P_t / (N_rep H) or (1 - P_t) / (|D2| H)
  Eigen::VectorXd rewards;       // r_t recorded with (s_t, a_t)
  double total_weight() const { return weights.sum(); }
};

// Which target (core's ilgap/replay_rules.hpp): paper, P_t / (N_rep H) on the
// replay states and (1 - P_t) / (|D2| H) on D2's; code, alpha(s) / (n_rep Z)
// on the n_rep replay states and (1 - alpha(s)) / (n_2 Z) on D2's n_2 states.
using ilgap::parse_replay_target;
using ilgap::replay_target_name;
using ilgap::ReplayTarget;

struct ReplayConfig {
  OracleKind oracle = OracleKind::max;
  OracleParams params;
  PrefixRule rule = PrefixRule::running_average;  // paper target only
  int horizon = 1000;                             // H in the 1/H normalisation (paper target)
  ReplayTarget target = ReplayTarget::paper;
};

// replay: BC rollouts (member 0 of the ensemble); d2: expert trajectories.
WeightedSample replay_estimate(std::span<const Trajectory> replay, std::span<const Trajectory> d2,
                               const OracleModels& models, const ReplayConfig& config);

// Unweighted empirical estimate (1/|D| H) sum over D: the plain moment target.
WeightedSample empirical_sample(std::span<const Trajectory> trajectories, int horizon);

// The estimate of the expert's return, H sum_i w_i r_i (E^ applied to f = r).
double estimated_return(const WeightedSample& sample, int horizon);

// Moments sum_i w_i phi(s_i, a_i) with phi(s, a) = (s, a).
Eigen::VectorXd state_action_moments(const WeightedSample& sample);

}  // namespace ilgap::walkers
