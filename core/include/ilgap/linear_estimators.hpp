#pragma once
// BC, MM and RE in the linear-expert setting (paper Section 4 and Appendix
// "Bounds on RE in the linear expert setting"):
//  - BC is a proper linear classifier per step (Assumption A:classorc's
//    oracle): the maximum-margin consistent classifier, an LP, or as an
//    option a multiclass logistic regression fitted by NLopt;
//  - the membership oracle is the margin oracle of eq. memdef;
//  - the moment class is F_t = {⟨ω, ψ_t⟩ : ‖ω‖∞ ≤ 1} over the reward features
//    ψ = (φ, 1), whose IPM Σ_t ‖Ψ_tᵀ(d_t − τ_t)‖₁ keeps moment matching an LP.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/linear_mdp.hpp"
#include "ilgap/lp.hpp"

namespace ilgap {

// One linear classifier found by max_margin_classifier.
struct LinearClassifier {
  Eigen::VectorXd theta;  // θ̂ / ‖θ̂‖₂ (the paper takes ‖θ‖₂ = 1 w.l.o.g.)
  double margin = 0.0;    // the LP optimum γ (in the ‖θ‖∞ ≤ 1 normalisation)
  int examples = 0;       // labelled states used
};

// The maximum-margin consistent classifier of labelled states (t_i, s_i, a_i):
//   max γ  s.t.  ⟨θ, φ_t(s_i, a_i) − φ_t(s_i, a')⟩ ≥ γ  ∀ i, a' ≠ a_i,  ‖θ‖∞ ≤ 1.
// The ℓ∞ ball keeps this an LP (box bounds on the columns, no extra row); it
// lies between the ℓ2 ball and √d times it, so the LP margin is within a
// factor √d of the SVM's, and any γ > 0 certifies a consistent classifier. The
// solution is certified by re-evaluating every constraint (SolverError if a
// constraint is violated by more than 1e-9 or the status is not optimal).
// Throws InputError without examples.
struct LabelledState {
  int t = 0, state = 0, action = 0;
};
LinearClassifier max_margin_classifier(const LinearMDP& mdp,
                                       const std::vector<LabelledState>& examples);

// Multiclass logistic regression of labelled states, Section 4's optional BC
// learner: scores ⟨θ, φ_t(s_i, a)⟩ over the actions, the softmax likelihood of
// the demonstrated action and a ridge term,
//   f(θ) = (1/n) [Σ_i (log Σ_a e^{⟨θ, φ_t(s_i, a)⟩} − ⟨θ, φ_t(s_i, a_i)⟩) + (λ/2)‖θ‖²].
// The ridge is needed because the demonstrations of a linear expert are
// separable: without it f has no minimiser (it falls along every consistent
// direction as ‖θ‖ → ∞). As λ → 0 the minimiser's direction tends to the ℓ2
// maximum-margin separator's (Rosset, Zhu and Hastie 2004), which is
// consistent; λ = 1e-6 is small enough for that on the sphere family (with
// λ = 1 about 1% of the training states are misclassified, with 1e-6 none in
// the tests' samples) and keeps the minimiser finite. The loss and its
// analytic gradient are exposed for the finite-difference test.
class LogisticLoss {
 public:
  LogisticLoss(const LinearMDP& mdp, const std::vector<LabelledState>& examples, double ridge);
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) const;

 private:
  Eigen::MatrixXd features_;  // row i·A + a: φ_{t_i}(s_i, a)
  std::vector<int> labels_;
  int actions_;
  double ridge_;
};
constexpr double kLogisticRidge = 1e-6;

// Minimises f by NLopt's LD_LBFGS from θ = 0 with the analytic gradient; θ̂ is
// normalised to the unit ℓ2 sphere like the max-margin classifier's, so that
// ‖θ̂ − θ*‖₂ and the angle compare. `margin` is the smallest training margin of
// θ̂ scaled to ‖θ̂‖∞ = 1 (the LP's γ is its maximum over θ). InputError without
// examples, SolverError if NLopt fails.
LinearClassifier logistic_classifier(const LinearMDP& mdp,
                                     const std::vector<LabelledState>& examples,
                                     double ridge = kLogisticRidge);

// Which classifier BC fits, and its name in the CLI and sweep configurations
// ("max-margin", "logistic"; nullopt for any other text).
enum class BcLearner { max_margin, logistic };
std::optional<BcLearner> bc_learner_named(const std::string& name);

// BC on a dataset: one classifier per step, or one for all steps pooled when
// the instance shares θ* across steps; π^BC = π^θ̂ (Definition pilc).
struct LinearBc {
  std::vector<LinearClassifier> classifiers;  // 1 or H
  Policy policy;
  std::vector<Eigen::VectorXd> thetas() const;
  const LinearClassifier& at(int t) const {
    return classifiers.size() == 1 ? classifiers[0] : classifiers[static_cast<std::size_t>(t)];
  }
};
LinearBc linear_behavioural_cloning(const LinearMDP& mdp, const Dataset& data,
                                    BcLearner learner = BcLearner::max_margin);

// ‖θ̂ − θ*‖₂ and the angle between them (both unit vectors).
struct ParameterError {
  double distance = 0.0, angle = 0.0;
};
ParameterError parameter_error(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth);

// Pr_{s~ρ}(π^θ_t(s) ≠ π^E_t(s)): the disagreement mass of Lemma Etheta (the
// expert's state distribution at every step is ρ).
double disagreement_mass(const LinearMDP& mdp, int t, const Eigen::VectorXd& theta);

// eq. memdef: M(s, t) = 1 iff the margin of θ_t at s is at least
// thresholds[t] (= 2Lε_t) and positive (a tie has no margin), else 0.
Membership margin_membership(const LinearMDP& mdp, const std::vector<Eigen::VectorXd>& thetas,
                             const std::vector<double>& thresholds);

// Where ε_t of eq. memdef comes from. Only `exact` reads θ*; the default is
// what a learner can compute.
enum class EpsilonRule {
  bound,     // Lemma Etheta: (π/c_min)(d + log(H/δ)) log(n)/n, n examples per classifier
  held_out,  // the largest margin of θ̂_t at a held-out demonstration it gets wrong, / 2L
  exact,     // ‖θ̂_t − θ*_t‖₂: Assumption A:classorc with E its realised value (a baseline)
  fixed,     // a supplied value
};
// "bound", "held-out", "exact" (nullopt for any other text; `fixed` is a number).
std::optional<EpsilonRule> epsilon_rule_named(const std::string& name);
struct MarginOracleOptions {
  EpsilonRule rule = EpsilonRule::bound;
  double value = 0.0;  // fixed
  double delta = 0.1;  // bound
  double c_min = 1.0;  // bound
};
// ε_t per step. `held_out` are demonstrations BC did not see (RE's D2): a
// wrong action at margin m forces ‖θ̂_t − θ*_t‖₂ ≥ m/2L (the expert's action
// scores at least θ̂'s under θ*, and ‖φ(s, a) − φ(s, a')‖₂ ≤ 2L), so that rule
// is the smallest ε the held-out data allow, raised by a relative 1e-12 so that
// the state itself is masked; 0 when θ̂_t gets every held-out state right.
std::vector<double> oracle_epsilons(const LinearMDP& mdp, const LinearBc& bc,
                                    const MarginOracleOptions& options, const Dataset& held_out);

// Moment matching over F (header comment) on the occupancy polytope:
//   min_d Σ_t ‖Ψ_tᵀ d_t − m̂_t‖₁,
// columns d_t(s,a) ≥ 0 at good states, the alive mass g_t (absorbing), and
// e± ≥ 0 per moment; rows Σ_a d_t(s,a) = ρ(s) g_t (g ≡ 1 for redraw),
// g_{t+1} = Σ_s d_t(s, π^E_t(s)), and Ψᵀd_t − e⁺ + e⁻ = m̂_t. The model is kept
// and only right-hand sides change between solves. The policy is read off the
// occupancy (π ∝ d, `fallback` where d_t(s) = 0) and certified: its exact
// moments must reproduce the LP optimum to kCertificateTolerance.
struct LinearMatchingSolution {
  Policy policy;
  Occupancy occupancy;
  double lp_objective = 0, objective = 0, certificate_residual = 0, lp_seconds = 0;
};
class LinearMatchingLp {
 public:
  explicit LinearMatchingLp(const LinearMDP& mdp);
  LinearMatchingSolution solve(const Eigen::MatrixXd& target_moments, const Policy& fallback);

 private:
  LinearMatchingSolution certify(const LpSolution& lp, const Eigen::MatrixXd& target,
                                 const Policy& fallback) const;
  const LinearMDP* mdp_;
  LinearProgram lp_;
  int first_moment_row_ = 0;
};

struct LinearEstimatorOptions {
  double split = 0.5;                    // |D1| as in the tabular RE (split_size)
  BcLearner bc = BcLearner::max_margin;  // BC on D and RE's BC on D1
  MarginOracleOptions oracle;
  bool solve_lp = true;  // false: targets and estimation errors only, no MM/RE policy
  SecondTerm second_term = SecondTerm::d2;
};

// One run of BC (on all of D), MM and RE (BC on D1, M from memdef, target by
// the exact replay forward pass plus the D2 residual) on a dataset.
struct LinearOutcome {
  double expert_value = 0;
  // BC on D.
  double bc_gap = 0, bc_parameter_error = 0, bc_angle = 0, bc_disagreement = 0;  // step means
  // Worst-case gaps over the class, sup_{‖ω‖∞ ≤ 1} of the value difference:
  // Σ_t ‖Ψᵀ(d^E_t − d^π_t)‖₁ (what Theorem main bounds for every reward in F).
  double bc_worst_case_gap = 0;
  std::optional<double> re_worst_case_gap, mm_worst_case_gap;
  // RE.
  double re_estimation_error = 0;  // Σ_t ‖Ψᵀ(d^E_t − τ_t)‖₁ (the class ‖ω‖∞ ≤ 1)
  double re_estimation_error_l2 = 0;  // Σ_t ‖Ψᵀ(d^E_t − τ_t)‖₂ (Definition linreward's ‖ω‖₂ ≤ 1)
  double re_unmasked = 0;              // Σ_t E_{π^E}[1 − M(s_t, t)] / H
  double re_epsilon = 0;               // mean ε_t
  double re_parameter_error = 0;       // mean ‖θ̂_t − θ*_t‖₂ of BC on D1
  double re_agreement_violations = 0;  // mass with M = 1 and π^BC ≠ π^E (0 under memdef's lemma)
  std::optional<double> re_gap, re_objective;
  // MM (target d^D).
  double mm_estimation_error = 0, mm_estimation_error_l2 = 0;
  std::optional<double> mm_gap, mm_objective;
  LinearBc bc_d1;  // RE's BC, for the weak-margin measurement
};
LinearOutcome run_linear_estimators(const LinearMDP& mdp, const Occupancy& expert_occupancy,
                                    const Dataset& data, const LinearEstimatorOptions& options,
                                    LinearMatchingLp* lp);

}  // namespace ilgap
