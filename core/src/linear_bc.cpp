// BC as a proper linear classifier and the margin oracle of eq. memdef.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/linear_estimators.hpp"

namespace ilgap {

LinearClassifier max_margin_classifier(const LinearMDP& mdp,
                                       const std::vector<LabelledState>& examples) {
  if (examples.empty())
    throw InputError(fmt::format("linear BC on {}: no labelled states to fit", mdp.name()));
  const int d = mdp.dimension(), A = mdp.actions();
  LinearProgram lp;
  for (int j = 0; j < d; ++j) lp.add_column(-1.0, 1.0, 0.0);     // θ_j, ‖θ‖∞ ≤ 1
  const int gamma = lp.add_column(-kInfinity, kInfinity, -1.0);  // maximise γ

  std::vector<int> columns(static_cast<std::size_t>(d) + 1);
  for (int j = 0; j <= d; ++j) columns[static_cast<std::size_t>(j)] = j;
  std::vector<Eigen::VectorXd> differences;
  std::vector<double> coefficients(static_cast<std::size_t>(d) + 1);
  for (const auto& e : examples) {
    const Eigen::VectorXd chosen = mdp.feature(e.t, e.state, e.action);
    for (int other = 0; other < A; ++other) {
      if (other == e.action) continue;
      differences.push_back(chosen - mdp.feature(e.t, e.state, other));
      for (int j = 0; j < d; ++j) coefficients[static_cast<std::size_t>(j)] = differences.back()(j);
      coefficients[static_cast<std::size_t>(d)] = -1.0;
      lp.add_row(columns, coefficients, 0.0, kInfinity);  // ⟨θ, Δ⟩ − γ ≥ 0
    }
  }
  const LpSolution solution = lp.solve();
  if (solution.status != LpStatus::optimal)
    throw SolverError(fmt::format("max-margin LP on {}: solver status is not optimal ({})",
                                  mdp.name(), static_cast<int>(solution.status)));
  Eigen::VectorXd theta(d);
  for (int j = 0; j < d; ++j) theta(j) = solution.primal[static_cast<std::size_t>(j)];
  const double margin = solution.primal[static_cast<std::size_t>(gamma)];
  // Certificate: every constraint holds at the returned point.
  double worst = kInfinity;
  for (const auto& delta : differences) worst = std::min(worst, delta.dot(theta));
  if (!(worst >= margin - 1e-9))
    throw SolverError(
        fmt::format("max-margin LP on {}: certificate failed, the smallest "
                    "margin {:.17g} is below the LP's γ = {:.17g}",
                    mdp.name(), worst, margin));
  LinearClassifier classifier;
  classifier.margin = margin;
  classifier.examples = static_cast<int>(examples.size());
  const double norm = theta.norm();
  // γ = 0 with θ = 0 happens only when no strictly consistent classifier exists
  // (ties in the labels); θ̂ then stays 0 and π^θ̂ plays the smallest action.
  classifier.theta = norm > 0.0 ? Eigen::VectorXd(theta / norm) : theta;
  return classifier;
}

std::vector<Eigen::VectorXd> LinearBc::thetas() const {
  std::vector<Eigen::VectorXd> result;
  for (const auto& c : classifiers) result.push_back(c.theta);
  return result;
}

std::optional<BcLearner> bc_learner_named(const std::string& name) {
  if (name == "max-margin") return BcLearner::max_margin;
  if (name == "logistic") return BcLearner::logistic;
  return std::nullopt;
}

LinearBc linear_behavioural_cloning(const LinearMDP& mdp, const Dataset& data, BcLearner learner) {
  const int H = mdp.horizon();
  std::vector<std::vector<LabelledState>> steps(mdp.shared_expert() ? 1 : H);
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < H; ++t)
      if (data.state(i, t) < mdp.good_states())  // b has no features: nothing to classify
        steps[mdp.shared_expert() ? 0 : static_cast<std::size_t>(t)].push_back(
            {t, data.state(i, t), data.action(i, t)});
  LinearBc bc;
  for (const auto& examples : steps)
    bc.classifiers.push_back(learner == BcLearner::logistic ? logistic_classifier(mdp, examples)
                                                            : max_margin_classifier(mdp, examples));
  bc.policy = classifier_policy(mdp, bc.thetas());
  return bc;
}

ParameterError parameter_error(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth) {
  const double cosine = std::clamp(estimate.dot(truth), -1.0, 1.0);
  return {(estimate - truth).norm(), std::acos(cosine)};
}

double disagreement_mass(const LinearMDP& mdp, int t, const Eigen::VectorXd& theta) {
  double mass = 0.0;
  for (int s = 0; s < mdp.good_states(); ++s)
    if (linear_argmax(mdp, t, s, theta) != mdp.expert_action(t, s)) mass += mdp.initial()(s);
  return mass;
}

Membership margin_membership(const LinearMDP& mdp, const std::vector<Eigen::VectorXd>& thetas,
                             const std::vector<double>& thresholds) {
  const int H = mdp.horizon();
  Membership m(H, mdp.states());
  for (int t = 0; t < H; ++t) {
    const auto& theta = thetas.size() == 1 ? thetas[0] : thetas[static_cast<std::size_t>(t)];
    const double threshold =
        thresholds.size() == 1 ? thresholds[0] : thresholds[static_cast<std::size_t>(t)];
    for (int s = 0; s < mdp.good_states(); ++s) {
      const double margin = linear_margin(mdp, t, s, theta);
      m.at(t, s) = margin > 0.0 && margin >= threshold ? 1.0 : 0.0;
    }
  }
  return m;
}

std::optional<EpsilonRule> epsilon_rule_named(const std::string& name) {
  if (name == "bound") return EpsilonRule::bound;
  if (name == "held-out") return EpsilonRule::held_out;
  if (name == "exact") return EpsilonRule::exact;
  return std::nullopt;
}

namespace {

// Per step, the largest margin of θ̂_t at a held-out good state where π^θ̂
// differs from the demonstrated action (pooled over the steps when one
// classifier serves them all).
std::vector<double> largest_wrong_margins(const LinearMDP& mdp, const LinearBc& bc,
                                          const Dataset& held_out) {
  const bool pooled = bc.classifiers.size() == 1;
  std::vector<double> largest(static_cast<std::size_t>(mdp.horizon()), 0.0);
  for (int i = 0; i < held_out.size(); ++i)
    for (int t = 0; t < mdp.horizon(); ++t) {
      const int s = held_out.state(i, t);
      if (s >= mdp.good_states() || bc.policy(t, s, held_out.action(i, t)) == 1.0) continue;
      auto& slot = largest[pooled ? 0 : static_cast<std::size_t>(t)];
      slot = std::max(slot, linear_margin(mdp, t, s, bc.at(t).theta));
    }
  if (pooled) std::fill(largest.begin(), largest.end(), largest[0]);
  return largest;
}

}  // namespace

std::vector<double> oracle_epsilons(const LinearMDP& mdp, const LinearBc& bc,
                                    const MarginOracleOptions& options, const Dataset& held_out) {
  std::vector<double> epsilons, wrong;
  if (options.rule == EpsilonRule::held_out) wrong = largest_wrong_margins(mdp, bc, held_out);
  for (int t = 0; t < mdp.horizon(); ++t) {
    const LinearClassifier& c = bc.at(t);
    switch (options.rule) {
      case EpsilonRule::held_out:
        epsilons.push_back(wrong[static_cast<std::size_t>(t)] / (2.0 * mdp.lipschitz()) *
                           (1.0 + 1e-12));
        break;
      case EpsilonRule::exact:
        epsilons.push_back(parameter_error(c.theta, mdp.expert_parameter(t)).distance);
        break;
      case EpsilonRule::fixed:
        epsilons.push_back(options.value);
        break;
      case EpsilonRule::bound: {
        // Failure probability δ/H per classifier (the union bound of eq. class-f).
        const double n = c.examples;
        epsilons.push_back(std::numbers::pi / options.c_min *
                           (mdp.dimension() + std::log(mdp.horizon() / options.delta)) *
                           std::log(n) / n);
        break;
      }
    }
  }
  return epsilons;
}

}  // namespace ilgap
