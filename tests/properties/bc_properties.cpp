// The BC upper bound (Ross & Bagnell's reduction; Rajaraman et al. 2020, the
// S·H²/N rate quoted before Theorem bclb).
#include <algorithm>
#include <vector>

#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/theory.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

// Σ_t (H − t) E_{s ~ d^E_t}[TV(π^E_t(·|s), π_t(·|s))] (performance difference:
// Q^π_t ∈ [0, H − t] for rewards in [0, 1]) and the looser H Σ_t E[TV].
struct ReductionBound {
  double cascading = 0.0, ross_bagnell = 0.0;
};

ReductionBound reduction_bound(const TabularMDP& mdp, const Occupancy& expert, const Policy& pi) {
  ReductionBound b;
  const int H = mdp.horizon();
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < mdp.states(); ++s) {
      const double weighted = expert.state_marginal(t)(s) * expert_tv(mdp, pi, t, s);
      b.cascading += (H - t) * weighted;
      b.ross_bagnell += H * weighted;
    }
  return b;
}

// H Σ_t Σ_s d^E_t(s) 1{s unseen at t in D}: the missing mass times H.
double missing_mass_bound(const TabularMDP& mdp, const Occupancy& expert, const Dataset& data) {
  Eigen::MatrixXd seen = Eigen::MatrixXd::Zero(mdp.states(), mdp.horizon());
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t) seen(data.state(i, t), t) = 1.0;
  double total = 0.0;
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s)
      total += expert.state_marginal(t)(s) * (1.0 - seen(s, t));
  return mdp.horizon() * total;
}

rc::Gen<InstanceSpec> random_or_bc_lower_bound() {
  return rc::gen::oneOf(tabular_spec(), rc::gen::map(bc_lower_bound_instance(),
                                                     [](PaperInstance p) { return p.spec; }));
}

}  // namespace

// Ross & Bagnell's reduction, exactly per dataset: for every reward in [0, 1],
// |J_r(π^E) − J_r(π^BC)| ≤ Σ_t (H − t) E_{d^E_t}[TV_t] ≤ H Σ_t E_{d^E_t}[TV(π^E_t, π^BC_t)]
// ≤ H · (missing mass of D summed over t) (tabular BC copies the expert at seen
// (t, s), so TV_t(s) ≤ 1{s unseen at t}). The reduction holds for any policy,
// so a random stochastic policy is checked too.
TEST_CASE(
    "BC upper bound: gap(BC) <= H sum_t E_{d^E_t}[TV(pi^E_t, pi^BC_t)] per dataset (Ross-Bagnell)",
    "[property][bc]") {
  rc::prop("instance reward, random rewards, random policies", [] {
    const TabularMDP mdp = build_mdp(*random_or_bc_lower_bound());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const ExpertData d = *expert_data(mdp, 1, 40);
    const BcFallback fallback{*rc::gen::inRange(-1, A)};
    const Policy bc = behavioural_cloning(mdp, d.data, fallback);
    const Occupancy expert = occupancy(mdp, expert_policy(mdp));
    const Occupancy learner = occupancy(mdp, bc);
    const ReductionBound bound = reduction_bound(mdp, expert, bc);
    ILGAP_RC_LE(std::abs(expected_reward(mdp, expert) - expected_reward(mdp, learner)),
                bound.cascading, 1e-12);
    ILGAP_RC_LE(bound.cascading, bound.ross_bagnell, 1e-12);
    ILGAP_RC_LE(bound.ross_bagnell, missing_mass_bound(mdp, expert, d.data), 1e-12);
    const StepFunction r = *step_function(H, S, A);
    ILGAP_RC_LE(std::abs(r.integrate(expert) - r.integrate(learner)), bound.cascading, 1e-12);
    const Policy other = *stochastic_policy(H, S, A);
    const Occupancy other_d = occupancy(mdp, other);
    ILGAP_RC_LE(std::abs(r.integrate(expert) - r.integrate(other_d)),
                reduction_bound(mdp, expert, other).cascading, 1e-12);
  });
}

// The expected BC gap is at most min(H, C·S·H²/N) with C = 1/e:
//   E|gap| ≤ E[H Σ_t missing mass_t] = H Σ_t Σ_s p_s (1 − p_s)^N   (p = d^E_t, exact)
//         ≤ H · H · S · max_p p e^{−pN} = S H² / (e N),
// and |gap| ≤ H. The exact middle term is checked against S H²/(eN), then the
// mean gap over R = 200 seeded datasets against min(H, S H²/(eN)) plus a
// one-sided Bernstein radius: with B = the exact middle term, Var(gap) ≤
// E[gap²] ≤ H·B and gap − E gap ≤ 2H, so
//   P(mean − E gap ≥ ε) ≤ exp(−R ε² / (2 H B + (4/3) H ε)) = δ = 1e-9.
TEST_CASE("BC upper bound: mean gap over seeded datasets <= min(H, S H^2 / (e N))",
          "[property][bc]") {
  rc::prop("exact missing-mass expectation and the seeded mean", [] {
    const TabularMDP mdp = build_mdp(*random_or_bc_lower_bound());
    const int H = mdp.horizon(), S = mdp.states();
    const int n = *rc::gen::inRange(1, 101);
    const auto base_seed = *rc::gen::arbitrary<std::uint64_t>();
    const BcFallback fallback{*rc::gen::inRange(-1, mdp.actions())};
    RC_LOG() << "N = " << n << ", base seed = " << base_seed << "\n";
    const ExpertReference expert = expert_reference(mdp);

    double expected_missing = 0.0;
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s) {
        const double p = expert.occupancy.state_marginal(t)(s);
        expected_missing += p * std::pow(1.0 - p, n);
      }
    const double exact = H * expected_missing;
    const double rate = S * static_cast<double>(H) * H / (std::exp(1.0) * n);
    ILGAP_RC_LE(exact, rate, 1e-12);
    // The bounds module's missing mass agrees (ilgap/theory.hpp).
    ILGAP_RC_NEAR(H * expected_missing_mass(mdp, n), exact, 1e-12);
    ILGAP_RC_NEAR(H * H * missing_mass_bound(S, n), rate, 1e-12);

    constexpr int kDatasets = 200;
    constexpr double kLogOneOverDelta = 20.723265836946411;  // ln(1e9)
    double mean = 0.0;
    for (int r = 0; r < kDatasets; ++r) {
      const std::uint64_t words[] = {static_cast<std::uint64_t>(r)};
      const Dataset data = sample_expert_data(mdp, n, mix_seed(base_seed, words));
      const Policy bc = behavioural_cloning(mdp, data, fallback);
      mean += (expert.value - value(mdp, bc)) / kDatasets;
    }
    const double linear = (4.0 / 3.0) * H * kLogOneOverDelta;
    const double radius =
        (linear + std::sqrt(linear * linear + 8.0 * kDatasets * kLogOneOverDelta * H * exact)) /
        (2.0 * kDatasets);
    ILGAP_RC_LE(mean, std::min(static_cast<double>(H), rate), radius);
    ILGAP_RC_LE(mean, exact, radius);
  });
}

// Tabular BC (eq. bc with the 0-1 loss; docs/conventions.md, "BC"): at every (t, s) seen in
// D, π^BC_t(·|s) is one-hot on a minimiser of the empirical 0-1 loss (the most
// frequent action, ties to the smallest; for expert data, the expert's action);
// at unseen (t, s) it is the fallback: uniform over the A actions by default
// (BcFallback{} and EstimatorOptions{}), else the fixed action. Every bound
// above holds for any fallback, so this pins the documented default down.
TEST_CASE("BC (eq. bc): the expert's action where D visits (t, s), the uniform fallback elsewhere",
          "[property][bc]") {
  rc::prop("seen rows one-hot on the majority action, unseen rows the fallback", [] {
    const TabularMDP mdp = build_mdp(*random_or_bc_lower_bound());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const ExpertData d = *expert_data(mdp, 1, 20);
    const int fixed = *rc::gen::inRange(-1, A);
    RC_ASSERT(BcFallback{}.fixed_action == -1);
    RC_ASSERT(EstimatorOptions{}.fallback.fixed_action == -1);
    const Policy by_default = behavioural_cloning(mdp, d.data, BcFallback{});
    const Policy with_fixed = behavioural_cloning(mdp, d.data, BcFallback{fixed});
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s) {
        std::vector<int> counts(static_cast<std::size_t>(A), 0);
        for (int i = 0; i < d.data.size(); ++i)
          if (d.data.state(i, t) == s) ++counts[static_cast<std::size_t>(d.data.action(i, t))];
        const auto best = std::max_element(counts.begin(), counts.end());
        RC_LOG() << "t = " << t << ", s = " << s << ", counts ["
                 << fmt::format("{}", fmt::join(counts, ",")) << "]\n";
        for (int a = 0; a < A; ++a) {
          double expected = 0.0;
          if (*best > 0) {
            expected = a == static_cast<int>(best - counts.begin()) ? 1.0 : 0.0;
            RC_ASSERT(with_fixed(t, s, a) == expected);
            if (expected == 1.0) RC_ASSERT(a == mdp.expert_action(t, s));
          } else {
            expected = 1.0 / A;
            RC_ASSERT(with_fixed(t, s, a) == (fixed < 0 ? 1.0 / A : (a == fixed ? 1.0 : 0.0)));
          }
          RC_ASSERT(by_default(t, s, a) == expected);
        }
      }
  });
}
