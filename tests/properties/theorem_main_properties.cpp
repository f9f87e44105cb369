// Theorem main / main-general with N_rep = ∞: the deterministic skeleton of its
// proof (eq. MD, eq. final with (II) = 0, Lemma B1), with L1 and Lemma B1's
// bound taken from the bounds module (ilgap/theory.hpp).
//
// Theorem main's L2 and tail terms are high-probability bounds up to absolute
// constants ("≲"); they are not checked here (see docs/properties.md).
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/theory.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kLp = 1e-8;

}  // namespace

// eq. final with N_rep = ∞ for any soft oracle M and any π^BC: with
// A_t = E_E[1{(s_t,a_t)=·} P_t], B_t = replay_term_exact(π^BC, M)_t,
// C_t = d^E_t − A_t and D_t = empirical_residual_term(M, D2)_t, the RE target is
// τ = B + D and
//   J(π^E) − J(π^RE) ≤ Σ_t TV(d^E_t, d^RE_t) ≤ 2 Σ_t TV(d^E_t, τ_t)
//                    ≤ 2 [Σ_t TV(A_t, B_t) + Σ_t TV(C_t, D_t)]       (terms (I), (III))
//                    ≤ 2 [L1 + Σ_t TV(C_t, D_t)],
// where Σ_t TV(A_t, B_t) ≤ L1 = H Σ_h E_E[M TV(π^E_h, π^BC_h)] is Lemma B1 for
// f ∈ [−1, 1] at half the sup (the sup over ||f|| ≤ 1 is Σ_t ||A_t − B_t||_1).
// L1 is theorem_main_terms(...).l1, checked equal to lemma_b1_bound.
TEST_CASE("Theorem main (N_rep = inf): gap <= 2 [L1 + sum_t TV(C_t, D_t)] for soft oracles",
          "[property][re][theorem-main]") {
  rc::prop("eq. final's chain with the bounds module's L1", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Membership m = *soft_membership(H, S);
    const Policy bc = *stochastic_policy(H, S, A);
    const ExpertData d2 = *expert_data(mdp, 1, 30);
    const ExpertReference expert = expert_reference(mdp);

    const Occupancy a_term = replay_term_exact(mdp, expert_policy(mdp), m);
    const Occupancy b_term = replay_term_exact(mdp, bc, m);
    const Occupancy d_term = empirical_residual_term(mdp, m, d2.data);
    Occupancy c_term(H, S, A), tau(H, S, A);
    for (int t = 0; t < H; ++t) {
      c_term.at(t) = expert.occupancy.at(t) - a_term.at(t);
      tau.at(t) = b_term.at(t) + d_term.at(t);
    }
    TvMatchingLp lp(mdp);
    const TvMatchingSolution re = lp.solve(tau, bc);
    const double gap = expert.value - expected_reward(mdp, re.occupancy);
    const double worst = summed_total_variation(expert.occupancy, re.occupancy);
    const double error = summed_total_variation(expert.occupancy, tau);
    const double term_one = summed_total_variation(a_term, b_term);
    const double term_three = summed_total_variation(c_term, d_term);

    const TheoremMainTerms terms = theorem_main_terms(
        mdp, m, bc, {.n = d2.n, .replay_rollouts = 0, .log_fmax = 0.0, .delta = 0.05});
    ILGAP_RC_NEAR(terms.l1, lemma_b1_bound(mdp, m, bc), 1e-12);
    ILGAP_RC_NEAR(terms.l3, 0.0, 0.0);

    ILGAP_RC_LE(gap, worst, 1e-12);
    ILGAP_RC_LE(worst, 2.0 * error, kLp);
    ILGAP_RC_LE(error, term_one + term_three, 1e-12);
    ILGAP_RC_LE(term_one, terms.l1, 1e-12);
  });
}

// The tabular instantiation (Theorem RE-tabular's proof): with the oracle of
// eq. tabular and BC on D1, L1 = 0 (the bounds module agrees), term (I) is 0
// exactly, so the estimation error is exactly term (III) and
// J(π^E) − J(π^RE) ≤ 2 Σ_t TV(C_t, D_t). Also the coverage sum of L2,
// Σ_t E_E[1 − M(s_t, t)], matches the expert's exact occupancy.
TEST_CASE("Theorem main, tabular instantiation: L1 = 0 and gap <= 2 sum_t TV(C_t, D_t)",
          "[property][re][theorem-main][tabular]") {
  rc::prop("RE through ilgap::estimate", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const ExpertData d = *expert_data(mdp, 2, 40);
    EstimatorOptions options;
    options.split = *rc::gen::element(0.25, 0.5, 0.75);
    options.fallback.fixed_action = *rc::gen::inRange(-1, A);
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate re = estimate(Algorithm::re, mdp, expert, d.data, options, lp);

    const int n1 = split_size(d.data.size(), options.split);
    const Dataset d1 = d.data.slice(0, n1), d2 = d.data.slice(n1, d.data.size());
    const Membership m = tabular_membership(mdp, d1);
    const Policy bc = behavioural_cloning(mdp, d1, options.fallback);
    const TheoremMainTerms terms = theorem_main_terms(
        mdp, m, bc, {.n = d.n, .replay_rollouts = 0, .log_fmax = 0.0, .delta = 0.05});
    RC_ASSERT(terms.l1 == 0.0);

    const Occupancy a_term = replay_term_exact(mdp, expert_policy(mdp), m);
    const Occupancy d_term = empirical_residual_term(mdp, m, d2);
    Occupancy c_term(H, S, A);
    for (int t = 0; t < H; ++t) c_term.at(t) = expert.occupancy.at(t) - a_term.at(t);
    const double term_three = summed_total_variation(c_term, d_term);
    ILGAP_RC_NEAR(*re.estimation_error, term_three, 1e-12);
    ILGAP_RC_LE(re.gap, 2.0 * term_three, kLp);

    double non_membership = 0.0;
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s)
        non_membership += expert.occupancy.state_marginal(t)(s) * (1.0 - m.at(t, s));
    ILGAP_RC_NEAR(terms.non_membership, non_membership, 1e-12);
    ILGAP_RC_NEAR(expected_non_membership(mdp, m), non_membership, 1e-12);
  });
}
