// Lemmas B2 and B3's concentration steps: Bernstein's inequality for the
// [0, 1] variables X = f_t(s_t, a_t)(1 − P_t) under the expert (B2, the
// empirical term on D2) and X = f_t(s_t, a_t) P_t under π^BC (B3, N_rep
// replay rollouts). The precise two-sided form (docs/bounds.md, "Bounds at
// confidence δ"): for n i.i.d. copies of X ∈ [0, 1] with mean μ and variance σ²,
//   Pr(|X̄ − μ| > √(2 σ² L/n) + 2L/(3n)) ≤ δ,  L = log(2/δ),
// and the lemmas' relaxation σ² ≤ μ only widens the radius.
//
// With the tabular oracle and f an indicator, X is Bernoulli(μ) and the
// probability is an exact binomial tail (Boost.Math). With a soft oracle and
// f ∈ [0, 1] it is estimated from seeded replicates; the test asks that
// Clopper–Pearson's 99.99% interval of the exceedance frequency reach δ, i.e.
// the data do not show the probability above δ (a false alarm has
// probability ≤ 5e-5 per case where it equals δ, far less where it is below).
#include <cmath>

#include <boost/math/distributions/binomial.hpp>
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/mean.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

double bernstein_radius(double variance, double n, double delta) {
  const double L = std::log(2.0 / delta);
  return std::sqrt(2.0 * variance * L / n) + 2.0 * L / (3.0 * n);
}

// Pr(|K/n − μ| > ε) for K ~ Bin(n, μ), exactly.
double binomial_exceedance(int n, double mu, double epsilon) {
  if (mu <= 0.0 || mu >= 1.0) return 0.0;  // K/n = μ surely
  const boost::math::binomial_distribution<> law(n, mu);
  // K > n(μ + ε) and K < n(μ − ε), strictly, over the integers.
  const double high = std::floor(n * (mu + epsilon));
  const double low = std::ceil(n * (mu - epsilon));
  double p = 0.0;
  if (high < n) p += boost::math::cdf(boost::math::complement(law, std::max(high, -1.0)));
  if (low > 0) p += boost::math::cdf(law, low - 1.0);
  return p;
}

double pick_delta() { return *rc::gen::element(0.01, 0.05, 0.1, 0.2, 0.5); }

// One (t, s) that the expert reaches, with its action: the indicator f's support.
std::pair<int, int> pick_reached_pair(const Occupancy& expert) {
  const int t = *rc::gen::inRange(0, expert.horizon());
  std::vector<int> reached;
  for (int s = 0; s < expert.states(); ++s)
    if (expert.at(t).row(s).sum() > 0.0) reached.push_back(s);
  RC_PRE(!reached.empty());
  return {t, *rc::gen::elementOf(reached)};
}

// Σ_{s,a} f_t(s, a) q_t(s, a) at one step.
double at_step(const StepFunction& f, const StepMatrices& q, int t) {
  return f.at(t).cwiseProduct(q.at(t)).sum();
}

// Clopper–Pearson at 99.99%: do `exceed` of `trials` leave the probability ≤ δ possible?
bool consistent_with(int exceed, int trials, double delta) {
  return clopper_pearson(exceed, trials, 0.9999).lower <= delta;
}

}  // namespace

TEST_CASE("Lemma B2's Bernstein step: the D2 term's deviation exceeds its radius w.p. <= delta",
          "[property][re][bernstein]") {
  rc::prop("tabular oracle, indicator f: exact binomial tail", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Dataset d1 = (*expert_data(mdp, 1, 30)).data;
    const Membership m = tabular_membership(mdp, d1);
    const Occupancy expert = occupancy(mdp, expert_policy(mdp));
    const auto [t, s] = pick_reached_pair(expert);
    const int a = mdp.expert_action(t, s);
    // μ = E_E[1{s_t = s, a_t = a}(1 − P_t)] = d^E_t(s, a) − E_E[1{…} P_t].
    const double mu =
        std::max(0.0, expert.at(t)(s, a) - replay_term_exact(mdp, expert_policy(mdp), m).at(t)(s, a));
    const int n2 = *rc::gen::inRange(1, 400);
    const double delta = pick_delta();
    RC_LOG() << "t " << t << ", s " << s << ", mu " << mu << ", n2 " << n2 << ", delta " << delta;
    ILGAP_RC_LE(binomial_exceedance(n2, mu, bernstein_radius(mu * (1 - mu), n2, delta)), delta, 0);
    ILGAP_RC_LE(binomial_exceedance(n2, mu, bernstein_radius(mu, n2, delta)), delta, 0);
  });

  rc::prop("soft oracle, f in [0,1]: seeded replicates of D2", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon();
    const Membership m = *soft_membership(H, mdp.states());
    const StepFunction f = *step_function(H, mdp.states(), mdp.actions());
    const int t = *rc::gen::inRange(0, H), n2 = *rc::gen::inRange(1, 40);
    const double delta = pick_delta();
    const Occupancy expert = occupancy(mdp, expert_policy(mdp));
    const double mu =
        at_step(f, expert, t) - at_step(f, replay_term_exact(mdp, expert_policy(mdp), m), t);
    const double radius = bernstein_radius(std::max(mu, 0.0), n2, delta);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    constexpr int kReplicates = 400;
    int exceed = 0;
    for (int r = 0; r < kReplicates; ++r) {
      const std::uint64_t words[] = {static_cast<std::uint64_t>(r)};
      const Dataset d2 = sample_expert_data(mdp, n2, mix_seed(seed, words));
      exceed += std::abs(at_step(f, empirical_residual_term(mdp, m, d2), t) - mu) > radius;
    }
    RC_LOG() << "t " << t << ", mu " << mu << ", n2 " << n2 << ", delta " << delta << ", "
             << exceed << " of " << kReplicates << " beyond " << radius;
    RC_ASSERT(consistent_with(exceed, kReplicates, delta));
  });
}

TEST_CASE("Lemma B3's Bernstein step: the replay term's deviation exceeds its radius w.p. <= delta",
          "[property][re][bernstein]") {
  rc::prop("tabular oracle, BC on D1, indicator f: exact binomial tail", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Dataset d1 = (*expert_data(mdp, 1, 30)).data;
    const Membership m = tabular_membership(mdp, d1);
    const Policy bc = behavioural_cloning(mdp, d1, BcFallback{*rc::gen::inRange(-1, mdp.actions())});
    const Occupancy replay = replay_term_exact(mdp, bc, m);
    const int t = *rc::gen::inRange(0, mdp.horizon());
    const int s = *rc::gen::inRange(0, mdp.states()), a = *rc::gen::inRange(0, mdp.actions());
    // With M ∈ {0, 1}, X = 1{s_t = s, a_t = a} P_t under π^BC is Bernoulli(μ).
    const double mu = replay.at(t)(s, a);
    const int rollouts = *rc::gen::inRange(1, 400);
    const double delta = pick_delta();
    ILGAP_RC_LE(binomial_exceedance(rollouts, mu, bernstein_radius(mu * (1 - mu), rollouts, delta)),
                delta, 0);
    ILGAP_RC_LE(binomial_exceedance(rollouts, mu, bernstein_radius(mu, rollouts, delta)), delta, 0);
  });

  rc::prop("soft oracle, stochastic BC, f in [0,1]: seeded replicates of N_rep rollouts", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon();
    const Membership m = *soft_membership(H, mdp.states());
    const Policy bc = *stochastic_policy(H, mdp.states(), mdp.actions());
    const StepFunction f = *step_function(H, mdp.states(), mdp.actions());
    const int t = *rc::gen::inRange(0, H), rollouts = *rc::gen::inRange(1, 40);
    const double delta = pick_delta();
    const double mu = at_step(f, replay_term_exact(mdp, bc, m), t);
    const double radius = bernstein_radius(mu, rollouts, delta);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    constexpr int kReplicates = 400;
    int exceed = 0;
    for (int r = 0; r < kReplicates; ++r) {
      const std::uint64_t words[] = {static_cast<std::uint64_t>(r)};
      Rng rng(mix_seed(seed, words));
      exceed +=
          std::abs(at_step(f, replay_term_sampled(mdp, bc, m, rollouts, rng), t) - mu) > radius;
    }
    RC_LOG() << "t " << t << ", mu " << mu << ", N_rep " << rollouts << ", delta " << delta
             << ", " << exceed << " of " << kReplicates << " beyond " << radius;
    RC_ASSERT(consistent_with(exceed, kReplicates, delta));
  });
}
