// The variational form of total variation, by the LP layer and in closed form.
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"
#include "ilgap/lp.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

constexpr double kLpTolerance = 1e-9;

// Two measures on K ∈ [1, 20] points: P a distribution, Q a distribution or,
// when `sub_normalised`, a distribution scaled by a factor in [0, 1] (the
// replay targets of RE are sub-normalised in general).
struct MeasurePair {
  Eigen::VectorXd p, q;
};

rc::Gen<MeasurePair> measure_pair(bool sub_normalised) {
  return rc::gen::exec([sub_normalised] {
    const int k = *rc::gen::inRange(1, 21);
    const auto p = pick_distribution(k, true), q = pick_distribution(k, true);
    const double scale = sub_normalised ? *unit_interval() : 1.0;
    MeasurePair pair{Eigen::Map<const Eigen::VectorXd>(p.data(), k),
                     scale * Eigen::Map<const Eigen::VectorXd>(q.data(), k)};
    return pair;
  });
}

// max over f ∈ [lower, 1]^K of E_P f − E_Q f, by ilgap::LinearProgram
// (minimise the negated objective; one non-binding row keeps the model non-empty).
LpSolution maximise_difference(const Eigen::VectorXd& p, const Eigen::VectorXd& q, double lower) {
  LinearProgram lp;
  std::vector<int> columns;
  for (Eigen::Index k = 0; k < p.size(); ++k)
    columns.push_back(lp.add_column(lower, 1.0, -(p(k) - q(k))));
  const std::vector<double> ones(columns.size(), 1.0);
  lp.add_row(columns, ones, -kInfinity, kInfinity);
  return lp.solve();
}

}  // namespace

namespace {

std::ostream& operator<<(std::ostream& os, const MeasurePair& m) {
  return os << "{P=[" << m.p.transpose() << "] Q=[" << m.q.transpose() << "]}";
}

}  // namespace

// Remark 1 / eq. altobj, "the variational definition of the total variation
// distance": sup_{||f||_inf <= 1} E_P f − E_Q f = ||P − Q||_1 = 2 TV(P, Q), for
// distributions and for sub-normalised Q alike; attained by f = sign(P − Q).
TEST_CASE("TV: sup over ||f||_inf <= 1 of E_P f - E_Q f equals ||P - Q||_1 (LP and closed form)",
          "[property][tv][lp]") {
  for (const bool sub_normalised : {false, true})
    rc::prop(sub_normalised ? "Q sub-normalised" : "Q a distribution", [sub_normalised] {
      const MeasurePair m = *measure_pair(sub_normalised);
      const double l1 = (m.p - m.q).cwiseAbs().sum();
      ILGAP_RC_NEAR(l1, 2.0 * total_variation(m.p, m.q), 1e-15);
      const LpSolution lp = maximise_difference(m.p, m.q, -1.0);
      RC_ASSERT(lp.status == LpStatus::optimal);
      ILGAP_RC_NEAR(-lp.objective, l1, kLpTolerance);
      // The LP's maximiser is feasible and attains the value it reports.
      const Eigen::VectorXd f = Eigen::Map<const Eigen::VectorXd>(lp.primal.data(), m.p.size());
      ILGAP_RC_LE(f.cwiseAbs().maxCoeff(), 1.0, kLpTolerance);
      ILGAP_RC_NEAR(f.dot(m.p - m.q), l1, kLpTolerance);
      // The closed-form maximiser sign(P − Q), and a random bounded f never beats it.
      const Eigen::VectorXd sign =
          (m.p - m.q).unaryExpr([](double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); });
      ILGAP_RC_NEAR(sign.dot(m.p - m.q), l1, 1e-15);
      Eigen::VectorXd g(m.p.size());
      for (Eigen::Index k = 0; k < g.size(); ++k) g(k) = *signed_unit_interval();
      ILGAP_RC_LE(g.dot(m.p - m.q), l1, 1e-15);
    });
}

// The convention (docs/conventions.md) behind "worst-case gap = Σ_t TV": for rewards in
// [0, 1] (not [−1, 1]) and P, Q of equal mass, sup_f E_P f − E_Q f = TV(P, Q).
TEST_CASE("TV: sup over f in [0,1] of E_P f - E_Q f equals TV(P, Q) for distributions",
          "[property][tv][lp]") {
  rc::prop("LP over f in [0,1]^K and the closed form sum (P - Q)^+", [] {
    const MeasurePair m = *measure_pair(false);
    const double positive_part = (m.p - m.q).cwiseMax(0.0).sum();
    ILGAP_RC_NEAR(positive_part, total_variation(m.p, m.q), 1e-15);
    const LpSolution lp = maximise_difference(m.p, m.q, 0.0);
    RC_ASSERT(lp.status == LpStatus::optimal);
    ILGAP_RC_NEAR(-lp.objective, total_variation(m.p, m.q), kLpTolerance);
  });
}

// Proof of Theorem folklore, step (ii): sup over rewards r_t ∈ [0, 1] of
// J_r(π^E) − J_r(π) = Σ_t TV(d^E_t, d^π_t) (the worst-case gap), by one LP over
// all (t, s, a) and in closed form; the instance's own reward never exceeds it.
TEST_CASE("TV: the worst-case gap over rewards in [0,1] is the summed TV of occupancies",
          "[property][tv][lp]") {
  rc::prop("sup_r J_r(pi^E) - J_r(pi) = sum_t TV(d^E_t, d^pi_t)", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const Policy policy = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
    const Occupancy expert = occupancy(mdp, expert_policy(mdp));
    const Occupancy learner = occupancy(mdp, policy);
    const double worst_case = summed_total_variation(expert, learner);
    Eigen::VectorXd p(mdp.horizon() * mdp.states() * mdp.actions()), q(p.size());
    Eigen::Index k = 0;
    for (int t = 0; t < mdp.horizon(); ++t)
      for (int s = 0; s < mdp.states(); ++s)
        for (int a = 0; a < mdp.actions(); ++a, ++k) {
          p(k) = expert(t, s, a);
          q(k) = learner(t, s, a);
        }
    const LpSolution lp = maximise_difference(p, q, 0.0);
    RC_ASSERT(lp.status == LpStatus::optimal);
    ILGAP_RC_NEAR(-lp.objective, worst_case, kLpTolerance);
    ILGAP_RC_LE(expected_reward(mdp, expert) - expected_reward(mdp, learner), worst_case, 1e-12);
  });
}
