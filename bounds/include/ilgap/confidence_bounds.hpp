#pragma once
// The theorems' upper bounds on the imitation gap of one dataset at a stated
// confidence δ, each as a number (docs/bounds.md, "Bounds at confidence δ"):
// where the paper hides a constant (≲) the literal statement with constant 1,
// and beside it a precise statement that its proof gives with every constant
// explicit. Each holds with probability ≥ 1 − δ over the data.

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/mdp.hpp"

namespace ilgap {

struct ConfidenceBounds {
  double delta = 0.1;
  // BC (Ross & Bagnell's reduction with the tabular union bound): every state
  // of mass ≥ log(SH/δ)/N at its step is seen with probability ≥ 1 − δ, so
  // J(π^E) − J(π^BC) ≤ min(H, S H² log(SH/δ)/N).
  double behaviour_cloning = 0;
  // Theorem folklore with its concentration term: gap ≤ 2 Σ_t TV(d^E_t, d^D_t)
  // (eq. final-decomp), E TV_t ≤ ½√((S − 1)/N) (Han et al.) and McDiarmid over
  // the N trajectories (Σ_t TV moves by ≤ H/N per trajectory):
  // H √((S − 1)/N) + H √(2 log(1/δ)/N).
  double folklore = 0;
  // Theorem main literally, constant 1, at δ/3 (it holds w.p. ≥ 1 − 3δ):
  // L1 + L2 + L3 + log(F_max H/(δ/3))/N with log F_max = S (Appendix RE-tabular).
  double theorem_main = 0;
  // Theorem RE-tabular literally, constant 1, at δ/3:
  // min(S H^{3/2}/N, H √(S/N)) log(S H/(δ/3)).
  double re_tabular = 0;
  // The proof of Theorem RE-tabular with Bernstein's constants (N_rep = ∞,
  // second term on D2, tabular oracle): gap ≤ 2 L1 + Σ_t ‖E_D2 − E_E‖₁ of
  // 1{s_t = s}(1 − P_t), and two-sided Bernstein (variance ≤ mean, range 1)
  // at each of the S·H pairs with L = log(2SH/δ), Cauchy–Schwarz over s:
  // 2 L1 + Σ_t [√(2 S L c_t / n₂) + 2 S L/(3 n₂)], c_t = E_E[1 − P_t] given D1.
  // Absent (NaN) where its assumptions fail (finite N_rep, second term on all of D).
  double re_bernstein = 0;
};

// The bounds for `data` run through `options` as the estimators run it
// (D1 = the first split_size(N, split) trajectories). InputError for δ ∉ (0, 1).
ConfidenceBounds confidence_bounds(const TabularMDP& mdp, const Dataset& data,
                                   const EstimatorOptions& options, double delta);

}  // namespace ilgap
