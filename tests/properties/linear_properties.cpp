// The linear-expert setting's lemmas on the implementation (docs/linear.md):
// memdef's lemma through margin_membership on random LinearMDPs, the
// weak-margin lemma under A:bd, Lemma Etheta's angle-disagreement relation on
// sphere instances, Corollary linearcov by an explicit cover, and the
// structured forward pass against the tabular core.
#include <cmath>
#include <numbers>

#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/linear_estimators.hpp"
#include "ilgap/linear_instances.hpp"
#include "ilgap/linear_theory.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

Eigen::VectorXd pick_unit_vector(int d) {
  Eigen::VectorXd v = pick_ball_vector(d);
  while (!(v.norm() > 1e-3)) v = pick_ball_vector(d);
  return v / v.norm();
}

// A random linear MDP: features anywhere in the unit ball, any A, either
// dynamics, per-step θ*, survival reward.
LinearMDP pick_linear_mdp() {
  LinearSpec spec;
  spec.name = "random-linear";
  spec.horizon = *rc::gen::inRange(1, 4);
  spec.states = *rc::gen::inRange(1, 7);
  spec.actions = *rc::gen::inRange(2, 5);
  spec.dimension = *rc::gen::inRange(1, 5);
  spec.dynamics = *rc::gen::arbitrary<bool>() ? LinearDynamics::absorbing : LinearDynamics::redraw;
  const auto rho = pick_distribution(spec.states, false);
  spec.initial = Eigen::Map<const Eigen::VectorXd>(rho.data(), spec.states);
  for (int t = 0; t < spec.horizon; ++t) {
    Eigen::MatrixXd& phi = spec.features.emplace_back(spec.states * spec.actions, spec.dimension);
    for (int row = 0; row < phi.rows(); ++row)
      phi.row(row) = pick_ball_vector(spec.dimension).transpose();
    spec.expert_parameters.push_back(pick_unit_vector(spec.dimension));
  }
  Eigen::VectorXd omega = Eigen::VectorXd::Zero(spec.dimension + 1);
  omega(spec.dimension) = 1.0;
  spec.reward_weights.push_back(omega);
  return build_linear_mdp(std::move(spec));
}

LinearMDP sphere_instance(int states, int dimension, std::uint64_t seed) {
  LinearInstanceParameters p;
  p.states = states;
  p.dimension = dimension;
  p.horizon = 1;
  p.seed = seed;
  return build_linear_mdp(linear_instance(p));
}

}  // namespace

TEST_CASE(
    "memdef lemma on linear MDPs: M(s,t) = 1 implies pi^BC_t(s) = pi^E_t(s) when "
    "||theta^ - theta*|| <= eps",
    "[property][linear]") {
  rc::prop("margin_membership with threshold 2 L eps", [] {
    const LinearMDP mdp = pick_linear_mdp();
    const double epsilon = *unit_interval() / 2.0;
    std::vector<Eigen::VectorXd> estimates;
    for (int t = 0; t < mdp.horizon(); ++t)  // any θ̂ with ‖θ̂ − θ*‖ ≤ ε (not normalised)
      estimates.push_back(mdp.expert_parameter(t) + epsilon * pick_ball_vector(mdp.dimension()));
    // Just above 2Lε, so that θ* cannot tie at an M = 1 state (the lemma's
    // boundary case, where θ* merely weakly prefers BC's action).
    const double threshold = 2.0 * mdp.lipschitz() * epsilon + 1e-12;
    const Membership m = margin_membership(mdp, estimates, {threshold});
    const Policy bc = classifier_policy(mdp, estimates);
    for (int t = 0; t < mdp.horizon(); ++t)
      for (int s = 0; s < mdp.states(); ++s) {
        if (m.at(t, s) == 0.0) continue;
        RC_LOG() << "t " << t << ", s " << s << ", margin "
                 << linear_margin(mdp, t, s, estimates[static_cast<std::size_t>(t)]) << "\n";
        RC_ASSERT(bc(t, s, mdp.expert_action(t, s)) == 1.0);
      }
  });
}

TEST_CASE("weak-margin lemma under A:bd: Pr(margin < eta) <= 2 c_max sqrt(d) eta on the sphere",
          "[property][linear]") {
  rc::prop("sphere population (c_max = 1)", [] {
    const int d = *rc::gen::inRange(1, 200);
    const double eta = (1 + *rc::gen::inRange(0, 1000)) / 1000.0;
    ILGAP_RC_LE(sphere_margin_cdf(d, eta), weak_margin_lemma_mu(d, 1.0) * eta, 1e-15);
  });
  rc::prop("sphere instances with S = 4000 states, any unit theta", [] {
    const int d = *rc::gen::inRange(1, 9);
    const LinearMDP mdp = sphere_instance(4000, d, *rc::gen::inRange(0, 1 << 20));
    const Eigen::VectorXd theta = pick_unit_vector(d);
    const double mu = weak_margin_lemma_mu(d, 1.0);
    for (double eta = 0.05; eta <= 1.0 / mu; eta += 0.05) {
      double below = 0.0;
      for (int s = 0; s < mdp.good_states(); ++s)
        if (linear_margin(mdp, 0, s, theta) < eta) below += mdp.initial()(s);
      // ρ is the empirical measure of S draws: allow 4 binomial standard
      // deviations of the population value F(η) ≤ μη around it.
      const double population = sphere_margin_cdf(d, eta);
      ILGAP_RC_LE(below, mu * eta, 4.0 * std::sqrt(population / 4000.0) + 1.0 / 4000.0);
    }
  });
}

TEST_CASE(
    "Lemma Etheta on sphere instances: disagreement mass = angle/pi >= ||theta^ - theta*||/pi",
    "[property][linear]") {
  rc::prop("theta^ any unit vector", [] {
    const int d = *rc::gen::inRange(2, 9);
    constexpr int kStates = 4000;
    const LinearMDP mdp = sphere_instance(kStates, d, *rc::gen::inRange(0, 1 << 20));
    const Eigen::VectorXd estimate = pick_unit_vector(d);
    const ParameterError e = parameter_error(estimate, mdp.expert_parameter(0));
    const double expected = e.angle / std::numbers::pi;  // population value (c_min = c_max = 1)
    const double measured = disagreement_mass(mdp, 0, estimate);
    // Binomial: 4 standard deviations of S draws with success probability expected.
    ILGAP_RC_NEAR(measured, expected,
                  4.0 * std::sqrt(expected * (1.0 - expected) / kStates) + 1.0 / kStates);
    ILGAP_RC_LE(e.distance / std::numbers::pi, expected, 1e-12);  // chord ≤ arc
  });
}

TEST_CASE(
    "Corollary linearcov: an explicit xi-cover of the unit-ball linear class has at most "
    "(2 sqrt(d)/xi + 1)^d elements",
    "[property][linear]") {
  rc::prop("d <= 3", [] {
    const int d = *rc::gen::inRange(1, 4);
    const double xi = *rc::gen::inRange(15, 101) / 100.0;
    const auto net = linear_cover(d, xi);
    ILGAP_RC_LE(static_cast<double>(net.size()), linear_cover_bound(d, xi), 0.0);
    const Eigen::VectorXd theta = pick_ball_vector(d), x = pick_ball_vector(d);
    double nearest = kInfinity;
    const Eigen::VectorXd* centre = nullptr;
    for (const auto& c : net)
      if (const double distance = (c - theta).norm(); distance < nearest) {
        nearest = distance;
        centre = &c;
      }
    ILGAP_RC_LE(nearest, xi, 1e-12);
    // sup-norm closeness of the functions ⟨·, θ⟩ and ⟨·, c⟩ at x ∈ B_2^d.
    ILGAP_RC_LE(std::abs(x.dot(theta) - x.dot(*centre)), xi, 1e-12);
  });
}

TEST_CASE("linear forward passes equal occupancy() and replay_term_exact() on the tabular export",
          "[property][linear]") {
  rc::prop("random linear MDPs and policies", [] {
    const LinearMDP mdp = pick_linear_mdp();
    const TabularMDP tabular = build_mdp(linear_to_tabular(mdp));
    const Policy policy = pick_policy(mdp.horizon(), mdp.states(), mdp.actions());
    ILGAP_RC_LE(max_difference(linear_occupancy(mdp, policy), occupancy(tabular, policy)), 0.0,
                1e-14);
    Membership m(mdp.horizon(), mdp.states());
    for (int t = 0; t < mdp.horizon(); ++t)
      for (int s = 0; s < mdp.states(); ++s) m.at(t, s) = *unit_interval();
    ILGAP_RC_LE(
        max_difference(linear_replay_term(mdp, policy, m), replay_term_exact(tabular, policy, m)),
        0.0, 1e-14);
  });
}
