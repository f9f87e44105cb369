#include "ilgap/no_regret.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {
namespace {

// The learner's state between iterations: its last best response and the
// state distribution it induces, H x S each (the optimistic prediction of the
// next gain is d^{π_last} − τ, rebuilt from these).
struct Iterate {
  std::vector<int> action;   // (t, s) -> a
  std::vector<double> mass;  // (t, s) -> μ_t(s)
};

// Σ_t TV(D_t / count, τ_t).
double averaged_objective(const Occupancy& sums, double count, const Occupancy& target) {
  double total = 0.0;
  for (int t = 0; t < target.horizon(); ++t)
    total += 0.5 * (sums.at(t) / count - target.at(t)).cwiseAbs().sum();
  return total;
}

}  // namespace

NoRegretSolution solve_tv_matching_no_regret(const TabularMDP& mdp, const Occupancy& target,
                                             const Policy& fallback,
                                             const NoRegretOptions& options) {
  require_target_shape(mdp, target, "no-regret TV matching");
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  if (options.iterations < 1)
    throw InputError(fmt::format("no-regret TV matching: iterations = {} must be at least 1",
                                 options.iterations));
  const auto start = std::chrono::steady_clock::now();
  const auto cell = [S](int t, int s) {
    return static_cast<std::size_t>(t) * static_cast<std::size_t>(S) + static_cast<std::size_t>(s);
  };
  Occupancy sums(H, S, A);  // D = Σ_j d^{π_j}
  Iterate last{std::vector<int>(static_cast<std::size_t>(H) * static_cast<std::size_t>(S), 0),
               std::vector<double>(static_cast<std::size_t>(H) * static_cast<std::size_t>(S), 0.0)};
  Iterate next = last;
  Eigen::VectorXd future(S), value(S), state(S), successor(S);
  Eigen::MatrixXd cost(S, A);
  NoRegretSolution solution;
  solution.lower_bound = 0.0;  // the objective is non-negative
  for (int k = 1; k <= options.iterations; ++k) {
    const double eta = options.step / std::sqrt(static_cast<double>(k));
    const double played = static_cast<double>(k - 1);
    const bool predict = options.optimistic && k > 1;
    // Best response to f_t(s,a) = tanh(η (D − (k−1)τ + prediction)): backward
    // induction on the cost f, the first minimiser wins.
    double target_pairing = 0.0;  // Σ ⟨f, τ⟩
    future.setZero();
    for (int t = H - 1; t >= 0; --t) {
      const Eigen::MatrixXd& sum_t = sums.at(t);
      const Eigen::MatrixXd& tau_t = target.at(t);
      for (int a = 0; a < A; ++a)
        for (int s = 0; s < S; ++s) {
          double gain = sum_t(s, a) - played * tau_t(s, a);
          if (predict)
            gain += (last.action[cell(t, s)] == a ? last.mass[cell(t, s)] : 0.0) - tau_t(s, a);
          const double f = std::tanh(eta * gain);
          target_pairing += f * tau_t(s, a);
          cost(s, a) = f;
        }
      if (t + 1 < H) {
        const auto& kernel = mdp.transitions(t);
        for (int s = 0; s < S; ++s)
          for (int a = 0; a < A; ++a) {
            double expected = 0.0;
            for (const auto& succ : kernel.successors(s, a))
              expected += succ.probability * future(succ.state);
            cost(s, a) += expected;
          }
      }
      for (int s = 0; s < S; ++s) {
        int best = 0;
        for (int a = 1; a < A; ++a)
          if (cost(s, a) < cost(s, best)) best = a;
        next.action[cell(t, s)] = best;
        value(s) = cost(s, best);
      }
      future.swap(value);
    }
    solution.lower_bound =
        std::max(solution.lower_bound, 0.5 * (mdp.initial().dot(future) - target_pairing));
    // Forward pass of the best response; its occupancy joins the running sums.
    state = mdp.initial();
    for (int t = 0; t < H; ++t) {
      for (int s = 0; s < S; ++s) {
        next.mass[cell(t, s)] = state(s);
        sums.at(t)(s, next.action[cell(t, s)]) += state(s);
      }
      if (t + 1 < H) {
        successor.setZero();
        const auto& kernel = mdp.transitions(t);
        for (int s = 0; s < S; ++s) {
          if (state(s) == 0.0) continue;
          for (const auto& succ : kernel.successors(s, next.action[cell(t, s)]))
            successor(succ.state) += state(s) * succ.probability;
        }
        state.swap(successor);
      }
    }
    std::swap(last, next);
    const bool report =
        k == options.iterations || (options.report_every > 0 && k % options.report_every == 0);
    if (report)
      solution.history.push_back(
          {k, averaged_objective(sums, static_cast<double>(k), target), solution.lower_bound,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  // π̄_t(a|s) ∝ D_t(s,a): its occupancy is the averaged one.
  solution.policy = Policy(H, S, A);
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s) {
      const double mass = sums.at(t).row(s).sum();
      for (int a = 0; a < A; ++a)
        solution.policy(t, s, a) = mass > 0.0 ? sums(t, s, a) / mass : fallback(t, s, a);
    }
  // Exact objective by a streaming forward pass (no second H·S·A table).
  state = mdp.initial();
  Eigen::MatrixXd step(S, A);
  solution.objective = 0.0;
  for (int t = 0; t < H; ++t) {
    step = solution.policy.at(t).array().colwise() * state.array();
    solution.objective += total_variation(step, target.at(t));
    if (t + 1 < H) state = propagate(mdp.transitions(t), step);
  }
  return solution;
}

}  // namespace ilgap
