#pragma once
// Soft membership oracles of Section 5 (eqs. memexp, memrnd, memvar, memmax)
// and prefix weights (Algorithm 1's product and the paper's running-average
// variant). Every oracle is M(s) = sigmoid((mu - distance(s)) / beta).

#include <Eigen/Core>
#include <span>
#include <string_view>

#include "ilgap/replay_rules.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/mujoco_env.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

enum class OracleKind { exp, rnd, var, max };
std::string_view oracle_name(OracleKind kind);
OracleKind parse_oracle(std::string_view name);  // "exp", "rnd", "var", "max"
inline constexpr OracleKind kAllOracles[] = {OracleKind::exp, OracleKind::rnd, OracleKind::var,
                                             OracleKind::max};

// The soft membership and prefix rules are core's (ilgap/replay_rules.hpp).
using ilgap::membership;
using ilgap::OracleParams;
using ilgap::parse_prefix_rule;
using ilgap::prefix_rule_name;
using ilgap::PrefixRule;
using ilgap::sigmoid;
using ilgap::soft_prefix_weights;

// Table betamuparams of the paper (walker row used for Walker2d).
OracleParams paper_oracle_params(Task task, OracleKind kind);

// What the oracles read: the BC ensemble (member 0 is pi^BC), the RND
// regressor (trained to imitate pi^BC on D1's states with another feature map)
// and the expert (only M_EXP queries it).
struct OracleModels {
  const BcEnsemble* ensemble = nullptr;
  const Regressor* rnd = nullptr;
  const ContinuousPolicy* expert = nullptr;
};

// RND regressor (config.learner's kind): BC's outputs on D1's states as
// targets, features or network seeded with `seed`.
Regressor train_rnd(const BcEnsemble& ensemble, std::span<const Trajectory> d1,
                    const BcConfig& config, std::uint64_t seed);

// The distance inside each oracle's sigmoid at one observation:
//   exp: |pi^BC(s) - pi^E(s)|_2            rnd: |pi^BC(s) - pihat^BC(s)|_2
//   var: (1/k) sum_i |pi_i(s) - mean_j pi_j(s)|^2  (trace of the ensemble covariance)
//   max: max_{i,j} |pi_i(s) - pi_j(s)|_2
double oracle_distance(OracleKind kind, const OracleModels& models, const Eigen::VectorXd& obs);
// Distances at each column of observations.
Eigen::VectorXd oracle_distances(OracleKind kind, const OracleModels& models,
                                 const Eigen::MatrixXd& observations);

// Calibration against M_EXP (uses expert queries, so a tuning aid rather than
// a deployable rule): matches the median and interquartile range of the
// oracle's distances to those of M_EXP's on the same states, so that
// sigmoid((mu - d) / beta) equals M_EXP's membership at the matched quantiles.
OracleParams calibrate_to_exp(const Eigen::VectorXd& oracle_distances,
                              const Eigen::VectorXd& exp_distances, OracleParams exp_params);

// Calibration on the ensemble's own distance scale, with no expert queries:
// mu = the `quantile` of the oracle's distances on held-out demonstration
// states (expert states the ensemble was not trained on), beta =
// beta_fraction times their interquartile range (or times |mu| if that is 0).
// So a fraction `quantile` of held-out expert states gets M >= 1/2.
struct OracleCalibration {
  double quantile = 0.9, beta_fraction = 0.5;
};
OracleParams calibrate_on_demonstrations(const Eigen::VectorXd& heldout_distances,
                                         const OracleCalibration& rule);

}  // namespace ilgap::walkers
