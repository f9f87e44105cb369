#pragma once
// The choices Algorithm 1 leaves open, as Section 5 and the paper's released
// code make them, shared by the tabular and the walker replay estimates: soft
// memberships M = σ((μ − d)/β) of a distance d, how they make prefix weights,
// and which of the two targets is built.

#include <string_view>

#include <Eigen/Core>

namespace ilgap {

struct OracleParams {
  double mu = 0, beta = 1;
};

double sigmoid(double x);
// sigmoid((mu - distance) / beta)
double membership(double distance, OracleParams params);

enum class PrefixRule {
  product,          // P_t = prod_{t' <= t} sigmoid((mu - d_t') / beta)  (Algorithm 1)
  running_average,  // P_t = sigmoid((mu - (1/t) sum_{t' <= t} d_t') / beta)  (Section 5)
};
std::string_view prefix_rule_name(PrefixRule rule);   // "product", "average"
PrefixRule parse_prefix_rule(std::string_view name);  // InputError otherwise
// Prefix weights of one trajectory from its per-step distances d_0..d_{T-1}.
Eigen::VectorXd soft_prefix_weights(const Eigen::VectorXd& distances, OracleParams params,
                                    PrefixRule rule);

enum class ReplayTarget {
  // Algorithm 1: D split into D1 and D2, prefix weights P_t on the replayed
  // BC mass and 1 − P_t on D2's; the total mass is not normalised.
  paper,
  // The released code: D1 = the first 2 trajectories, D2 = all of them, a
  // per-state weight α = M with no prefix, and the two parts divided by
  // Z = mean_rep α + mean_D2 (1 − α), so that the target's mass is 1.
  code,
};
std::string_view replay_target_name(ReplayTarget target);  // "paper", "code"
ReplayTarget parse_replay_target(std::string_view name);   // InputError otherwise

}  // namespace ilgap
