#pragma once
// The tabular estimators: behavioural cloning (BC), empirical TV moment
// matching (MM), replay estimation (RE, Algorithm 1 with the tabular
// membership oracle of eq. tabular, or with a learned oracle of Section 5)
// and the better of BC and MM chosen on held-out data (Remark bothbad).

#include <functional>
#include <optional>
#include <string>

#include "ilgap/dataset.hpp"
#include "ilgap/learned_oracles.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/membership.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {

// re: the exact oracle of eq. tabular; re_exp … re_max: RE with the learned
// oracle of that name (ilgap/learned_oracles.hpp); select: BC or MM, whichever
// matches the held-out half of the data better, refit on all of it.
enum class Algorithm { bc, mm, re, re_exp, re_rnd, re_var, re_max, select };
std::string to_string(Algorithm algorithm);          // "bc", "mm", "re", "re-exp", …, "select"
Algorithm parse_algorithm(const std::string& name);  // throws InputError
// RE with any oracle.
bool is_replay(Algorithm algorithm);
// The learned oracle of re_exp … re_max; nullopt otherwise.
std::optional<LearnedOracle> learned_oracle_of(Algorithm algorithm);

// What BC plays at (s, t) unseen in its data.
struct BcFallback {
  int fixed_action = -1;  // -1: uniform over actions
};

// eq. tabular: M(t, s) = 1 iff s is visited at time t in `d1`.
Membership tabular_membership(const TabularMDP& mdp, const Dataset& d1);

// Inclusive prefix weight P_t = Π_{t' ≤ t} M(t', s_{t'}) of one trajectory.
std::vector<double> prefix_weights(const Membership& m, const Dataset& data, int trajectory);

// BC: the observed action at (s, t) seen in `data`, the fallback elsewhere.
Policy behavioural_cloning(const TabularMDP& mdp, const Dataset& data, BcFallback fallback);

// The replay target's first term, E_{π^BC}[1{(s_t,a_t)=(s,a)} P_t], with
// N_rep = ∞: an exact forward pass in which the mass weighted by M survives
// and the rest is dropped.
Occupancy replay_term_exact(const TabularMDP& mdp, const Policy& bc, const Membership& m);
// The same term from `rollouts` BC rollouts (finite N_rep).
Occupancy replay_term_sampled(const TabularMDP& mdp, const Policy& bc, const Membership& m,
                              int rollouts, Rng& rng);
// (1/|data|) Σ_data 1{(s_t,a_t)=(s,a)} (1 − P_t).
Occupancy empirical_residual_term(const TabularMDP& mdp, const Membership& m, const Dataset& data);
// The same for any model with `states` x `actions` tables (e.g. a LinearMDP).
Occupancy empirical_residual_term(int states, int actions, const Membership& m,
                                  const Dataset& data);
// (1/|data|) Σ_i Σ_t w_i(t) 1{(s_t^i, a_t^i) = (s, a)} with w_i = weights(i),
// one weight per step of trajectory i.
Occupancy weighted_visits(int states, int actions, const Dataset& data,
                          const std::function<std::vector<double>(int)>& weights);

enum class SecondTerm { d2, all };

struct EstimatorOptions {
  BcFallback fallback;
  double split = 0.5;             // |D1| = ⌊split·N⌋ clamped to [1, N−1]
  int replay_rollouts = 0;        // 0: N_rep = ∞ (exact)
  std::uint64_t replay_seed = 0;  // stream of the finite-N_rep rollouts
  SecondTerm second_term = SecondTerm::d2;
  ReplayTarget target = ReplayTarget::paper;  // code: the released code's (replay_rules.hpp)
  LearnedOracleOptions oracle;                // re_exp … re_max (seed: the trial's stream)
};

// |D1| for a dataset of n trajectories.
int split_size(int n, double split);

// Algorithm 1, lines 1-6: D split into D1 and D2 (docs/conventions.md), the
// oracle M (tabular_membership(D1), or `learned` calibrated by
// calibrate_tabular_oracle), π^BC trained on D1, and the replay estimate Ê of
// the expert's (t, s, a) moments: the replay term (exact for N_rep = ∞, else
// `replay_rollouts` seeded BC rollouts) plus the residual term on D2 (or all
// of D). With options.target = code, the released code's target instead.
struct ReplayEstimate {
  int d1_size = 0;
  Membership membership;  // M(t, s) per step (a learned oracle's σ((μ − d)/β))
  Policy bc;              // π^BC on D1
  Occupancy target;       // Ê, the target RE matches
};
ReplayEstimate replay_estimate(const TabularMDP& mdp, const Dataset& data,
                               const EstimatorOptions& options,
                               std::optional<LearnedOracle> learned = std::nullopt);

// The expert's exact occupancy and value, computed once per instance.
struct ExpertReference {
  Occupancy occupancy;
  double value = 0.0;
};
ExpertReference expert_reference(const TabularMDP& mdp);

struct Estimate {
  Algorithm algorithm = Algorithm::bc;
  Policy policy;
  Occupancy occupancy;                     // exact occupancy of `policy`
  std::optional<Occupancy> target;         // MM: d^D; RE: the replay estimate
  double gap = 0.0;                        // J(π^E) − J(π̂)
  double worst_case_gap = 0.0;             // Σ_t TV(d^E_t, d^π̂_t)
  std::optional<double> estimation_error;  // Σ_t TV(d^E_t, τ_t)
  std::optional<double> objective;         // Σ_t TV(d^π̂_t, τ_t), certified
  std::optional<double> lp_seconds;
  std::optional<double> certificate_residual;
};

// A certified solve of min_π Σ_t TV(d^π_t, τ_t) on the estimator's instance:
// (target, fallback) → solution (TvMatchingLp::solve, or the staircase IPM).
using TvMatchingSolver =
    std::function<TvMatchingSolution(const Occupancy& target, const Policy& fallback)>;

// Runs one estimator; MM and RE solve their TV matching with `solve` (unused
// by BC).
Estimate estimate(Algorithm algorithm, const TabularMDP& mdp, const ExpertReference& expert,
                  const Dataset& data, const EstimatorOptions& options,
                  const TvMatchingSolver& solve);
// The same with the instance's kept LP model `lp` (reused across calls).
Estimate estimate(Algorithm algorithm, const TabularMDP& mdp, const ExpertReference& expert,
                  const Dataset& data, const EstimatorOptions& options, TvMatchingLp& lp);

}  // namespace ilgap
