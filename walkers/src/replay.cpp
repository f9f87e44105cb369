#include "ilgap/walkers/replay.hpp"

#include <string>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

namespace {

struct Builder {
  std::vector<Eigen::VectorXd> obs, act;
  std::vector<int> steps, source;
  std::vector<double> weights, rewards;
  void add(const Trajectory& tr, const Eigen::VectorXd& w, int src) {
    for (int t = 0; t < tr.length(); ++t) {
      obs.push_back(tr.observations.col(t));
      act.push_back(tr.actions.col(t));
      steps.push_back(t);
      source.push_back(src);
      weights.push_back(w[t]);
      rewards.push_back(tr.rewards[t]);
    }
  }
  WeightedSample finish() const {
    WeightedSample s;
    const auto n = static_cast<Eigen::Index>(weights.size());
    if (n == 0) return s;
    s.observations.resize(obs.front().size(), n);
    s.actions.resize(act.front().size(), n);
    s.steps.resize(n);
    s.source.resize(n);
    s.weights.resize(n);
    s.rewards.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      s.observations.col(i) = obs[k];
      s.actions.col(i) = act[k];
      s.steps[i] = steps[k];
      s.source[i] = source[k];
      s.weights[i] = weights[k];
      s.rewards[i] = rewards[k];
    }
    return s;
  }
};

WeightedSample self_normalised_estimate(std::span<const Trajectory> replay,
                                        std::span<const Trajectory> d2, const OracleModels& models,
                                        const ReplayConfig& config) {
  const auto alphas = [&](std::span<const Trajectory> set, double& sum, double& count) {
    std::vector<Eigen::VectorXd> a;
    for (const auto& tr : set) {
      a.push_back(oracle_distances(config.oracle, models, tr.observations).unaryExpr([&](double d) {
        return membership(d, config.params);
      }));
      sum += a.back().sum();
      count += tr.length();
    }
    return a;
  };
  double replay_sum = 0, replay_count = 0, d2_sum = 0, d2_count = 0;
  const auto replay_alpha = alphas(replay, replay_sum, replay_count);
  const auto d2_alpha = alphas(d2, d2_sum, d2_count);
  if (replay_count == 0 || d2_count == 0) throw InputError("replay estimate needs states");
  const double z = replay_sum / replay_count + (d2_count - d2_sum) / d2_count;
  Builder b;
  for (std::size_t i = 0; i < replay.size(); ++i)
    b.add(replay[i], replay_alpha[i] / (replay_count * z), 0);
  for (std::size_t i = 0; i < d2.size(); ++i)
    b.add(d2[i], (1.0 - d2_alpha[i].array()).matrix() / (d2_count * z), 1);
  return b.finish();
}

}  // namespace

WeightedSample replay_estimate(std::span<const Trajectory> replay, std::span<const Trajectory> d2,
                               const OracleModels& models, const ReplayConfig& config) {
  if (replay.empty() || d2.empty()) throw InputError("replay estimate needs D_rep and D2");
  if (config.target == ReplayTarget::code)
    return self_normalised_estimate(replay, d2, models, config);
  const double h = config.horizon;
  Builder b;
  for (const auto& tr : replay) {
    const Eigen::VectorXd p = soft_prefix_weights(
        oracle_distances(config.oracle, models, tr.observations), config.params, config.rule);
    b.add(tr, p / (static_cast<double>(replay.size()) * h), 0);
  }
  for (const auto& tr : d2) {
    const Eigen::VectorXd p = soft_prefix_weights(
        oracle_distances(config.oracle, models, tr.observations), config.params, config.rule);
    b.add(tr, (1.0 - p.array()).matrix() / (static_cast<double>(d2.size()) * h), 1);
  }
  return b.finish();
}

WeightedSample empirical_sample(std::span<const Trajectory> trajectories, int horizon) {
  Builder b;
  const double scale = 1.0 / (static_cast<double>(trajectories.size()) * horizon);
  for (const auto& tr : trajectories) b.add(tr, Eigen::VectorXd::Constant(tr.length(), scale), 1);
  return b.finish();
}

double estimated_return(const WeightedSample& sample, int horizon) {
  return sample.weights.size() == 0 ? 0.0 : horizon * sample.weights.dot(sample.rewards);
}

Eigen::VectorXd state_action_moments(const WeightedSample& sample) {
  Eigen::VectorXd m(sample.observations.rows() + sample.actions.rows());
  m.head(sample.observations.rows()) = sample.observations * sample.weights;
  m.tail(sample.actions.rows()) = sample.actions * sample.weights;
  return m;
}

}  // namespace ilgap::walkers
