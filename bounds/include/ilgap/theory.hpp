#pragma once
// The paper's theory computed exactly for a given instance, with no Monte Carlo
// unless a name says so: the terms of Theorem main / main-general, Theorem
// RE-tabular's bound, the expected missing mass, the expected L1 error of an
// empirical distribution, and Lemma 7's probability. docs/bounds.md maps each
// function to its statement. Time is 0-based (the paper's t = 1 is our t = 0);
// all sums over t run over t = 0 .. H−1.

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {

// ---------------------------------------------------------------------------
// Theorem main (N_rep = ∞) and Theorem main-general (finite N_rep).

// log(F_max·H/δ) = log F_max + log H − log δ, the union-bound factor.
double union_log_factor(double log_fmax, int horizon, double delta);

// Lemma B1's right-hand side, H Σ_t E_{π^E}[M(s_t,t) TV(π^E_t(·|s_t), π^BC_t(·|s_t))],
// under the expert's exact occupancy. It equals Theorem main's L1.
double lemma_b1_bound(const TabularMDP& mdp, const Membership& membership, const Policy& bc);

// Σ_t E_{π^E}[1 − M(s_t, t)] under the expert's exact occupancy (the coverage
// sum inside L2).
double expected_non_membership(const TabularMDP& mdp, const Membership& membership);

struct TheoremMainParameters {
  int n = 0;                // N, the number of expert trajectories
  int replay_rollouts = 0;  // N_rep; 0: N_rep = ∞ (Theorem main), as in EstimatorOptions
  double log_fmax = 0.0;    // log F_max, F_max = max_t |F_t|
  double delta = 0.05;      // the theorem holds with probability ≥ 1 − 3δ
};

struct TheoremMainTerms {
  double l1 = 0.0;              // H² E_E[Σ_t M TV / H] = lemma_b1_bound
  double l2 = 0.0;              // H^{3/2} √(log(F_max H/δ)/N · Σ_t E_E[1 − M]/H)
  double l3 = 0.0;              // H √(log(F_max H/δ)/N_rep) + H log(F_max H/δ)/N_rep
  double tail = 0.0;            // log(F_max H/δ)/N, Theorem main's last term
  double log_factor = 0.0;      // log(F_max H/δ)
  double non_membership = 0.0;  // Σ_t E_E[1 − M(s_t, t)]
  // L1 + L2 + L3 + log(F_max H/δ)/N: the bound up to its absolute constant.
  double total() const { return l1 + l2 + l3 + tail; }
};

// Theorem main-general's terms for this MDP, oracle and BC policy, computed
// exactly from the expert's occupancy. Throws InputError if the oracle or the
// policy does not have the MDP's shape, or if N, N_rep or δ is out of range.
TheoremMainTerms theorem_main_terms(const TabularMDP& mdp, const Membership& membership,
                                    const Policy& bc, const TheoremMainParameters& parameters);

// Theorem RE-tabular: min(S H^{3/2}/N, H √(S/N)) · log(S H/δ).
double re_tabular_bound(double states, double horizon, double n, double delta);

// Theorem main for one dataset (`ilgap bounds theorem-main`, ilgap.bounds.theorem_main):
// D1 = RE's first ⌊split·N⌋ trajectories, the tabular oracle and BC on D1, the
// terms with F_max = e^S unless `log_fmax` is given, beside Theorem RE-tabular's
// bound and the expected missing mass of |D1| expert samples.
struct TheoremMainReport {
  int d1_size = 0;
  TheoremMainParameters parameters;  // as used (n = N, log F_max resolved)
  TheoremMainTerms terms;
  double re_tabular_bound = 0.0;
  double expected_missing_mass_d1 = 0.0;
};
TheoremMainReport theorem_main_report(const TabularMDP& mdp, const Dataset& data, double split,
                                      int replay_rollouts, std::optional<double> log_fmax,
                                      double delta);

// ---------------------------------------------------------------------------
// Missing mass (the proof of Theorem RE-tabular; Lemma A.3 of Rajaraman et al.).
// With M the tabular oracle on n expert trajectories, E_{D1} E_E[1 − M(s_t,t)]
// is the expected missing mass of the expert's state marginal at t.

// E[missing mass of n i.i.d. samples from ρ] = Σ_s ρ(s)(1 − ρ(s))^n.
// Throws InputError unless ρ is a distribution (entries in [0,1], sum 1 ± 1e-9).
double expected_missing_mass(const Eigen::VectorXd& distribution, int n);
// The same for the expert's state marginal d^E_t, for t = 0 .. H−1.
std::vector<double> expected_missing_mass_per_step(const TabularMDP& mdp, int n);
// Σ_t of the above.
double expected_missing_mass(const TabularMDP& mdp, int n);
// The per-step terms beside their bound support_t/(e n), support_t = #{s : d^E_t(s) > 0},
// and the totals (the bound's total is H·S/(e n)).
struct MissingMassReport {
  std::vector<double> expected, bound;
  std::vector<long> support;
  double total = 0.0, bound_total = 0.0;
};
MissingMassReport missing_mass_report(const TabularMDP& mdp, int n);
// S/(e n) ≥ Σ_s ρ(s)(1 − ρ(s))^n for any ρ on S atoms (max_x x e^{−nx} = 1/(e n));
// +∞ for n = 0.
double missing_mass_bound(double support_size, double n);

// ---------------------------------------------------------------------------
// Expected L1 error of the empirical distribution p̂_n of n samples from p.

// E|X − np| for X ~ Binomial(n, p), by de Moivre's closed form
// 2 k C(n,k) p^k (1−p)^{n−k+1} = 2 (1−p) k Pr(X = k), k = ⌊np⌋ + 1.
double binomial_mean_absolute_deviation(int n, double p);
// E‖p̂_n − p‖₁ = Σ_s E|X_s − n p_s| / n (the expected TV is half of it).
double expected_l1_error(const Eigen::VectorXd& distribution, int n);
// The same for the uniform distribution on `states` atoms, in O(1).
double expected_l1_error_uniform(int states, int n);
// Han et al.'s bound E‖p̂_n − p‖₁ ≤ √((S − 1)/n), for every p on S atoms.
double han_l1_bound(int states, int n);
// The uniform distribution's asymptote √(2(S − 1)/(π n)) as n → ∞.
double uniform_l1_asymptote(int states, int n);

// ---------------------------------------------------------------------------
// Lemma 7 (Appendix, lower bound for MM on mm-lower-bound), 0-based.
//
// In a dataset of N expert trajectories on mm-lower-bound, let
//   X = #{i : s_0^i = 1} ~ Bin(N, 1/√N)   (ρ = (1 − 1/√N, 1/√N)),
//   Y = #{i : s_1^i = 0} ~ Bin(N, 1/2),   independent of X (π^E plays action 0,
//                                          which re-draws Unif{0,1} from both states).
// The events, read exactly:
//   E1: both states are visited at every t. The states are absorbing from t = 1,
//       so E1 = {1 ≤ X ≤ N−1} ∩ {1 ≤ Y ≤ N−1}.
//   E2: X ≤ √N, i.e. X² ≤ N (integer test, no rounding).
//   E3: d^D_1 = (½ − δ, ½ + δ) with δ ≥ c/√N (the paper's c = 2): state 1 is
//       over-represented at t = 1, the direction in which the learner's deviation
//       at s_0 = 1 helps (Lemma 9). In counts, Y/N ≤ ½ − c/√N, i.e.
//       N − 2Y ≥ 0 and (N − 2Y)² ≥ 4c²N (exact for c with 4c² a small dyadic
//       rational, e.g. c = 2, ½, ¼).
// Then Pr(E1 ∩ E2 ∩ E3) = Pr(1 ≤ X ≤ min(x*, N−1)) · Pr(1 ≤ Y ≤ min(y*, N−1))
// with x* = ⌊√N⌋ and y* the largest count satisfying E3. y* exists iff N ≥ 4c²
// (Y = 0 then qualifies); with c = 2, y* ≥ 1, needed by E1, iff N ≥ 20, so the
// joint probability is 0 for N < 20.
//
// What the proof of Theorem tvlb needs: a lower bound C > 0 on this probability
// that does not depend on N. With c = 2, E3 asks Y to sit 4 standard deviations
// below N/2, so Pr(E3) → Φ(−4) ≈ 3.2e−5: a constant, as the lemma claims, but a
// tiny one (the paper's proof does not evaluate it). Pr(E1 ∩ E2 ∩ E3) is
// ≈ 2.29e−5 at N = 100 and ≈ 1.76e−5 at N = 6400. The proof's Pr(E2) ≥ ½
// (a median of Bin(N, 1/√N) is √N) holds when √N is an integer; otherwise the
// median may be ⌈√N⌉ and Pr(E2) dips below ½ (≈ 0.458 at N = 99), which still
// leaves a constant.
struct Lemma7Probabilities {
  int n = 0;
  double delta_multiplier = 2.0;  // c in δ ≥ c/√N
  int e2_max_count = 0;           // x*: the largest X with X ≤ √N
  int e3_max_count = -1;          // y*: the largest Y with Y/N ≤ ½ − c/√N; −1 if none
  double e1 = 0, e2 = 0, e3 = 0;
  double e2_e3 = 0;     // Pr(E2 ∩ E3) = Pr(E2) Pr(E3)
  double e1_e2_e3 = 0;  // Pr(E1 ∩ E2 ∩ E3)
};
// Exact, from Boost.Math's binomial distribution. Throws InputError for N < 1
// or c < 0.
Lemma7Probabilities lemma7_probabilities(int n, double delta_multiplier = 2.0);

// Which of E1–E3 hold on one dataset of mm-lower-bound (E1 checked at every t,
// not only t = 0, 1). Throws InputError for a state other than 0 or 1 or H < 2.
struct Lemma7Events {
  bool e1 = false, e2 = false, e3 = false;
};
Lemma7Events lemma7_events(const Dataset& data, double delta_multiplier = 2.0);

struct EventFrequency {
  double probability = 0;     // fraction of datasets in which the event holds
  double standard_error = 0;  // √(p̂(1 − p̂)/K)
};
struct Lemma7Estimate {
  int datasets = 0;
  EventFrequency e1, e2, e3, e2_e3, e1_e2_e3;
};
// Monte Carlo of the same probabilities: K datasets of N trajectories drawn by
// sample_dataset from `mdp` (the caller builds mm-lower-bound for this N, so that
// ρ(1) = 1/√N), the events checked by lemma7_events. Throws InputError unless
// the MDP has 2 states and H ≥ 2, and N, K ≥ 1.
Lemma7Estimate lemma7_monte_carlo(const TabularMDP& mdp, int n, int datasets, Rng& rng,
                                  double delta_multiplier = 2.0);

}  // namespace ilgap
