// Replay estimation: eq. MD, Lemma B1, the tabular oracle (eq. tabular), the
// finite-N_rep replay term, eq. simpl and exact recovery under full coverage.
//
// Conventions (docs/conventions.md): J_f(π) = Σ_t E_π[f_t(s_t, a_t)] without the paper's
// 1/H, Ê(f) = Σ_t Σ_{s,a} f_t(s,a) τ_t(s,a) for the replay target τ, prefix
// weights inclusive, P_t = Π_{t' ≤ t} M(s_{t'}, t').
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/errors.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kLp = 1e-8;

// Random RE options: split, second term, N_rep (0 = ∞) and its seed, BC fallback.
EstimatorOptions pick_options(int actions) {
  EstimatorOptions options;
  options.split = *rc::gen::element(0.25, 0.5, 0.75);
  options.second_term = *rc::gen::element(SecondTerm::d2, SecondTerm::all);
  options.replay_rollouts =
      *rc::gen::weightedOneOf<int>({{3, rc::gen::just(0)}, {1, rc::gen::inRange(1, 60)}});
  options.replay_seed = *rc::gen::arbitrary<std::uint64_t>();
  options.fallback.fixed_action = *rc::gen::inRange(-1, actions);
  RC_LOG() << "options: split " << options.split << ", second term "
           << (options.second_term == SecondTerm::d2 ? "D2" : "all") << ", N_rep "
           << options.replay_rollouts << " (0 = inf), replay seed " << options.replay_seed
           << ", fallback " << options.fallback.fixed_action << "\n";
  return options;
}

// Inner product Σ_t <f_t, q_t>.
double pair(const StepFunction& f, const StepMatrices& q) { return f.integrate(q); }

// A valid expert trajectory through state `s` at step `t` (t, s reachable under
// π^E): predecessors chosen backwards among reachable states, successors forwards.
std::vector<int> trajectory_through(const TabularMDP& mdp, const Occupancy& expert, int t, int s) {
  const int H = mdp.horizon();
  std::vector<int> states(static_cast<std::size_t>(H));
  states[static_cast<std::size_t>(t)] = s;
  for (int u = t - 1; u >= 0; --u) {
    const int next = states[static_cast<std::size_t>(u + 1)];
    int chosen = -1;
    for (int q = 0; q < mdp.states() && chosen < 0; ++q) {
      if (expert.at(u).row(q).sum() <= 0.0) continue;
      for (const auto& succ : mdp.transitions(u).successors(q, mdp.expert_action(u, q)))
        if (succ.state == next) chosen = q;
    }
    states[static_cast<std::size_t>(u)] = chosen;
  }
  for (int u = t + 1; u < H; ++u) {
    const int previous = states[static_cast<std::size_t>(u - 1)];
    states[static_cast<std::size_t>(u)] =
        mdp.transitions(u - 1).successors(previous, mdp.expert_action(u - 1, previous))[0].state;
  }
  return states;
}

}  // namespace

// eq. MD: J(π^E) − J(π^RE) ≤ 2 sup_{f ∈ F} |J_f(π^E) − Ê(f)| with
// F = {||f_t||_inf ≤ 1}. In closed form the sup is Σ_t ||d^E_t − τ_t||_1 =
// 2 Σ_t TV(d^E_t, τ_t) = 2 · estimation_error, attained by f_t = sign(d^E_t − τ_t),
// so eq. MD reads gap ≤ 4 · estimation_error. The proof's own steps give the
// sharper gap ≤ worst-case gap = Σ_t TV(d^E_t, d^RE_t) ≤ 2 · estimation_error
// (triangle inequality, π^E feasible for eq. pire); both are checked, for
// N_rep = ∞ and finite, either second term, any split and fallback.
TEST_CASE("eq. MD: J(pi^E) - J(pi^RE) <= 2 sup_f |J_f(pi^E) - E^(f)| = 4 sum_t TV(d^E_t, tau_t)",
          "[property][re][md]") {
  rc::prop("closed-form sup, sharp and paper constants", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const ExpertData d = *expert_data(mdp, 2, 40);
    const EstimatorOptions options = pick_options(A);
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate re = estimate(Algorithm::re, mdp, expert, d.data, options, lp);
    RC_ASSERT(re.target.has_value());
    const Occupancy& tau = *re.target;
    const double error = summed_total_variation(expert.occupancy, tau);
    ILGAP_RC_NEAR(*re.estimation_error, error, 1e-15);

    // sup over ||f||_inf ≤ 1: the maximiser sign(d^E − τ) attains 2 · error.
    StepFunction sign;
    for (int t = 0; t < H; ++t)
      sign.steps.push_back((expert.occupancy.at(t) - tau.at(t)).unaryExpr([](double x) {
        return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
      }));
    const double sup = pair(sign, expert.occupancy) - pair(sign, tau);
    ILGAP_RC_NEAR(sup, 2.0 * error, 1e-12);
    const StepFunction f = *step_function(H, S, A, true);
    ILGAP_RC_LE(std::abs(pair(f, expert.occupancy) - pair(f, tau)), sup, 1e-12);

    ILGAP_RC_LE(re.gap, re.worst_case_gap, 1e-12);
    ILGAP_RC_LE(re.worst_case_gap, 2.0 * error, kLp);  // sharp
    ILGAP_RC_LE(re.gap, 2.0 * sup, kLp);               // eq. MD as printed
    const StepFunction r = *step_function(H, S, A);
    ILGAP_RC_LE(pair(r, expert.occupancy) - pair(r, re.occupancy), re.worst_case_gap, 1e-12);
  });
}

// Lemma B1 (eq. 17): for f_t ∈ [0, 1], any soft oracle M and any (stochastic)
// π^BC, |J_f^(1)(π^E) − E[Ê^(1)(f) | D1]| ≤ H Σ_h E_E[M(s_h, h) TV(π^E_h, π^BC_h)(s_h)],
// where E[Ê^(1)(f) | D1] = Σ_t <f_t, replay_term_exact(π^BC, M)_t> and J_f^(1)(π^E)
// is the same with π^E. The sup over f ∈ [0,1] is in closed form,
// max(Σ_t Σ (Δ_t)^+, Σ_t Σ (Δ_t)^−) with Δ = BC term − expert term. Also the
// proof's sharper intermediate bound
//   Σ_h (H − h) E_E[P_{h−1} M(s_h, h) TV_h(s_h)]   (0-based h, P_{−1} = 1),
// and, for f ∈ [−1, 1] (the symmetric class of Theorem main), twice that bound:
// the proof's step (i) needs ρ^M ∈ [0, 1], so signed f cost a factor 2.
TEST_CASE(
    "Lemma B1: |J_f^(1)(pi^E) - E[E^(1)(f)|D1]| <= H sum_h E_E[M(s_h,h) TV(pi^E_h, pi^BC_h)] for f "
    "in [0,1]",
    "[property][re][lemmaB1]") {
  rc::prop("sup over f in [0,1] <= cascading bound <= paper's bound; signed f within twice", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Membership m = *soft_membership(H, S);
    const Policy bc = *stochastic_policy(H, S, A);
    const Policy expert = expert_policy(mdp);
    const Occupancy d_expert = occupancy(mdp, expert);
    const Occupancy with_expert = replay_term_exact(mdp, expert, m);
    const Occupancy with_bc = replay_term_exact(mdp, bc, m);

    double positive = 0.0, negative = 0.0, l1 = 0.0;
    for (int t = 0; t < H; ++t) {
      const Eigen::MatrixXd delta = with_bc.at(t) - with_expert.at(t);
      positive += delta.cwiseMax(0.0).sum();
      negative += (-delta).cwiseMax(0.0).sum();
      l1 += delta.cwiseAbs().sum();
    }
    const double sup_unit = std::max(positive, negative);

    double paper = 0.0, cascading = 0.0;
    Eigen::VectorXd carried = mdp.initial();  // E_E[1{s_h = s} P_{h−1}]
    for (int h = 0; h < H; ++h) {
      for (int s = 0; s < S; ++s) {
        const double tv = expert_tv(mdp, bc, h, s);
        paper += H * d_expert.state_marginal(h)(s) * m.at(h, s) * tv;
        cascading += (H - h) * carried(s) * m.at(h, s) * tv;
      }
      if (h + 1 < H) carried = propagate(mdp.transitions(h), with_expert.at(h));
    }
    const StepFunction f = *step_function(H, S, A);
    const double difference = pair(f, with_expert) - pair(f, with_bc);
    ILGAP_RC_LE(std::abs(difference), sup_unit, 1e-12);
    ILGAP_RC_LE(sup_unit, cascading, 1e-12);
    ILGAP_RC_LE(cascading, paper, 1e-12);
    ILGAP_RC_LE(l1, 2.0 * cascading, 1e-12);
  });
}

// eq. tabular: M(s, t) = 1 iff s is visited at t in D1; tabular BC then plays
// the expert's action wherever M = 1 ("M(s,t) = 1 ⟺ π^BC_t(·|s) = π^E_t(·|s)"),
// so with N_rep = ∞ the replay term under π^BC equals the one under π^E
// entrywise (the term (I) of eq. final is 0, and so is Lemma B1's bound).
TEST_CASE(
    "eq. tabular: M(s,t) = 1 implies pi^BC_t(s) = pi^E_t(s), so the N_rep = inf replay term equals "
    "J_f^(1)(pi^E)",
    "[property][re][tabular]") {
  rc::prop("replay_term_exact(BC, M) == replay_term_exact(expert, M)", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const ExpertData d1 = *expert_data(mdp, 1, 20);
    const BcFallback fallback{*rc::gen::inRange(-1, mdp.actions())};
    const Membership m = tabular_membership(mdp, d1.data);
    const Policy bc = behavioural_cloning(mdp, d1.data, fallback);
    const Policy expert = expert_policy(mdp);
    for (int t = 0; t < mdp.horizon(); ++t)
      for (int s = 0; s < mdp.states(); ++s) {
        RC_ASSERT(m.at(t, s) == 0.0 || m.at(t, s) == 1.0);
        if (m.at(t, s) == 1.0) RC_ASSERT(bc.at(t).row(s) == expert.at(t).row(s));
      }
    // Bitwise: the forward passes do the same arithmetic.
    RC_ASSERT(replay_term_exact(mdp, bc, m) == replay_term_exact(mdp, expert, m));
  });
}

// Lemma B3's premise, E[Ê^(1) | D1] for finite N_rep: replay_term_sampled is
// unbiased for replay_term_exact. The mean over R = 20 replicates of K = 500
// rollouts is a mean of n = 10^4 i.i.d. variables 1{(s_t,a_t)=(s,a)} P_t ∈ [0, 1]
// per entry; Hoeffding and a union bound over the H·S·A ≤ 120 entries give
//   P(max entry error ≥ ε) ≤ 2·HSA·exp(−2 n ε²) = δ  for  ε = sqrt(ln(2·HSA/δ) / (2n)),
// with δ = 1e-9 per generated case (ε ≈ 0.036 at HSA = 120).
TEST_CASE("finite N_rep: the sampled replay term is unbiased for the N_rep = inf term",
          "[property][re][replay]") {
  rc::prop("mean of seeded replicates within the Hoeffding radius", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
    const Membership m = *soft_membership(H, S);
    const Policy bc = *stochastic_policy(H, S, A);
    const auto base_seed = *rc::gen::arbitrary<std::uint64_t>();
    constexpr int kReplicates = 20, kRollouts = 500;
    constexpr double kDelta = 1e-9;
    const double n = static_cast<double>(kReplicates) * kRollouts;
    const double radius = std::sqrt(std::log(2.0 * H * S * A / kDelta) / (2.0 * n));
    Occupancy mean(H, S, A);
    for (int r = 0; r < kReplicates; ++r) {
      const std::uint64_t words[] = {static_cast<std::uint64_t>(r)};
      Rng rng(mix_seed(base_seed, words));
      const Occupancy sampled = replay_term_sampled(mdp, bc, m, kRollouts, rng);
      for (int t = 0; t < H; ++t) mean.at(t) += sampled.at(t) / kReplicates;
    }
    ILGAP_RC_LE(max_difference(mean, replay_term_exact(mdp, bc, m)), radius, 0.0);
  });
}

// eq. simpl: 1 − Π_i x_i ≤ Σ_i (1 − x_i) for x_i ∈ [0, 1] (n = 0 included), and
// its use in Lemma B2: E_E[1 − P_t] ≤ Σ_{t' ≤ t} E_E[1 − M(s_{t'}, t')], with
// E_E[P_t] from the forward pass.
TEST_CASE("eq. simpl: 1 - prod x_i <= sum (1 - x_i) on [0,1]", "[property][re][simpl]") {
  rc::prop("on numbers", [] {
    const auto x = *rc::gen::container<std::vector<double>>(unit_interval());
    double product = 1.0, sum = 0.0;
    for (const double v : x) {
      product *= v;
      sum += 1.0 - v;
    }
    ILGAP_RC_LE(1.0 - product, sum, 1e-12);
  });
  rc::prop("on prefix weights along the expert's trajectories", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Membership m = *soft_membership(mdp.horizon(), mdp.states());
    const Occupancy weighted = replay_term_exact(mdp, expert_policy(mdp), m);
    const Occupancy d = occupancy(mdp, expert_policy(mdp));
    double missing = 0.0;  // Σ_{t' ≤ t} E_E[1 − M(s_{t'}, t')]
    for (int t = 0; t < mdp.horizon(); ++t) {
      for (int s = 0; s < mdp.states(); ++s) missing += d.state_marginal(t)(s) * (1.0 - m.at(t, s));
      ILGAP_RC_LE(1.0 - weighted.at(t).sum(), missing, 1e-12);
    }
  });
}

// Theorem RE-tabular's mechanism at its extreme: if D1 visits every state the
// expert reaches at every step, then M = 1 on the expert's support, BC = π^E
// there, P_t = 1 on every expert trajectory, and RE with N_rep = ∞ has
// estimation error 0 (τ = d^E exactly) and gap 0 (worst-case gap 0 up to the
// LP's certificate). D1 is built to cover: one expert trajectory through each
// reachable (t, s), followed by sampled trajectories as D2.
TEST_CASE("RE with N_rep = inf and the tabular oracle is exact when D1 covers the expert's support",
          "[property][re][tabular]") {
  rc::prop("estimation error 0, gap 0", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const int H = mdp.horizon();
    const ExpertReference expert = expert_reference(mdp);
    std::vector<int> states, actions;
    int covering = 0;
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < mdp.states(); ++s) {
        if (expert.occupancy.state_marginal(t)(s) <= 0.0) continue;
        const auto path = trajectory_through(mdp, expert.occupancy, t, s);
        for (int u = 0; u < H; ++u) {
          states.push_back(path[static_cast<std::size_t>(u)]);
          actions.push_back(mdp.expert_action(u, path[static_cast<std::size_t>(u)]));
        }
        ++covering;
      }
    const ExpertData d2 = *expert_data(mdp, 1, 20);
    for (int i = 0; i < d2.data.size(); ++i)
      for (int u = 0; u < H; ++u) {
        states.push_back(d2.data.state(i, u));
        actions.push_back(d2.data.action(i, u));
      }
    const Dataset data(H, std::move(states), std::move(actions));
    check_dataset_fits(mdp, data);  // throws InputError if the construction is wrong
    EstimatorOptions options;
    options.split = (covering + 0.5) / data.size();
    options.second_term = *rc::gen::element(SecondTerm::d2, SecondTerm::all);
    options.fallback.fixed_action = *rc::gen::inRange(-1, mdp.actions());
    RC_ASSERT(split_size(data.size(), options.split) == covering);
    TvMatchingLp lp(mdp);
    const Estimate re = estimate(Algorithm::re, mdp, expert, data, options, lp);
    RC_ASSERT(*re.estimation_error == 0.0);
    ILGAP_RC_NEAR(re.gap, 0.0, 1e-9);
    ILGAP_RC_LE(re.worst_case_gap, 0.0, 1e-9);
  });
}
