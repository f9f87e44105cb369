#pragma once
// Decorators of an EnvironmentFactory that keep the dynamics (and the random
// streams) of the task and change what the learner sees: its observations
// mapped to features, or its reward replaced. The moment-matching game
// (game.hpp) trains its policy player in RewardMap(task, -w.phi) seen through
// ObservationMap(., BC's features). The maps must be safe to call from several
// threads at once (read-only state).

#include <functional>
#include <memory>

#include "ilgap/walkers/environment.hpp"

namespace ilgap::walkers {

using ObservationFeatures = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
// r(s_t, a_t): s_t the observation before the step, a_t the policy's action.
using StateActionReward = std::function<double(const Eigen::VectorXd&, const Eigen::VectorXd&)>;

// Observations replaced by map(s) (of dimension dim); actions and rewards unchanged.
class ObservationMap : public EnvironmentFactory {
 public:
  ObservationMap(const EnvironmentFactory& inner, ObservationFeatures map, int dim);
  std::unique_ptr<Environment> make() const override;
  int obs_dim() const override { return dim_; }
  int act_dim() const override { return inner_->act_dim(); }
  int max_steps() const override { return inner_->max_steps(); }

 private:
  const EnvironmentFactory* inner_;
  ObservationFeatures map_;
  int dim_;
};

// Rewards replaced by reward(s_t, a_t); termination and truncation unchanged.
class RewardMap : public EnvironmentFactory {
 public:
  RewardMap(const EnvironmentFactory& inner, StateActionReward reward);
  std::unique_ptr<Environment> make() const override;
  int obs_dim() const override { return inner_->obs_dim(); }
  int act_dim() const override { return inner_->act_dim(); }
  int max_steps() const override { return inner_->max_steps(); }

 private:
  const EnvironmentFactory* inner_;
  StateActionReward reward_;
};

}  // namespace ilgap::walkers
