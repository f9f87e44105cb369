#pragma once
// Tabular analogues of Section 5's learned membership oracles (eqs. memexp,
// memrnd, memvar, memmax): an ensemble of tabular BC policies, the distance
// each oracle puts inside its sigmoid at every (t, s), and the replay
// target's two parts built from them exactly (N_rep = ∞) or from rollouts.
// Actions are one-hot vectors, so BC's uniform fallback is (1/A, …, 1/A).

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ilgap/dataset.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/membership.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/replay_rules.hpp"

namespace ilgap {

enum class LearnedOracle { exp, rnd, var, max };
std::string_view learned_oracle_name(LearnedOracle oracle);  // "exp", "rnd", "var", "max"

// What an ensemble member plays where its resample of D1 is silent.
enum class EnsembleFallback {
  uniform,  // BC's own fallback: the members agree wherever none has data
  random,   // an action drawn per (t, s) from the member's stream: the tabular
            // analogue of a randomly initialised network
};
std::string_view ensemble_fallback_name(EnsembleFallback fallback);  // "uniform", "random"
EnsembleFallback parse_ensemble_fallback(std::string_view name);     // InputError otherwise

struct LearnedOracleOptions {
  int ensemble = 5;  // k: the paper's 5 BC networks
  EnsembleFallback fallback = EnsembleFallback::random;
  PrefixRule rule = PrefixRule::product;
  double beta_fraction = 0.1;  // β = beta_fraction · μ (calibrate_tabular_oracle)
  std::uint64_t seed = 0;      // the ensemble's stream: resamples and random fallbacks
};

// k policies: member 0 is `bc` (π^BC on D1); member i ≥ 1 is BC on a bootstrap
// resample of D1 (|D1| trajectories drawn with replacement) playing
// options.fallback where the resample is silent.
std::vector<Policy> bc_ensemble(const TabularMDP& mdp, const Dataset& d1, const Policy& bc,
                                const LearnedOracleOptions& options);

// The H x S distances inside each oracle's sigmoid, time first:
//   exp: |π^BC(t,s) − e_{π^E(t,s)}|₂   rnd: |π^BC(t,s) − π̂(t,s)|₂, π̂ = π^BC on
//   D1's (t, s) and a fallback of its own elsewhere (the RND imitator trained
//   on D1's states)   var: (1/k) Σ_i |π_i − mean_j π_j|²   max: max_{i,j} |π_i − π_j|₂
Eigen::MatrixXd learned_oracle_distances(LearnedOracle oracle, const TabularMDP& mdp,
                                         const Dataset& d1, const Policy& bc,
                                         const LearnedOracleOptions& options);

// The rule that scales a tabular oracle to its own distances: μ is half the
// smallest positive distance in the table and β = beta_fraction · μ, so that
// distance 0 gets σ(1/beta_fraction) and every positive distance at most
// σ(−1/beta_fraction). A table of zeros (every member agrees everywhere)
// gets μ = 1/2.
OracleParams calibrate_tabular_oracle(const Eigen::MatrixXd& distances, double beta_fraction);

// A soft oracle on a tabular model: its distances, scale and prefix rule.
struct SoftOracle {
  Eigen::MatrixXd distances;  // H x S
  OracleParams params;
  PrefixRule rule = PrefixRule::product;
  // σ((μ − d(t, s))/β) at every (t, s), as a Membership table.
  Membership per_step() const;
};

// Prefix weights P_t of one trajectory of `data` under the oracle's rule.
Eigen::VectorXd soft_prefix_weights(const SoftOracle& oracle, const Dataset& data, int trajectory);
// E_{π^BC}[1{(s_t,a_t)=(s,a)} P_t] exactly. With the product rule the prefix is
// Markov; with the running average the pass carries, per state, the law of
// the prefix's distance sum (as many values as distinct sums, which the few
// distances of a tabular ensemble keep small).
Occupancy soft_replay_term_exact(const TabularMDP& mdp, const Policy& bc, const SoftOracle& oracle);
// (1/|data|) Σ_data 1{(s_t,a_t)=(s,a)} w_t with w_t = P_t (replayed rollouts)
// or 1 − P_t (`complement`, the residual on D2).
Occupancy soft_weighted_visits(const TabularMDP& mdp, const SoftOracle& oracle, const Dataset& data,
                               bool complement);

}  // namespace ilgap
