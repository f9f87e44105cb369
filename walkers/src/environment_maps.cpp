#include "ilgap/walkers/environment_maps.hpp"

namespace ilgap::walkers {

namespace {

class MappedObservations : public Environment {
 public:
  MappedObservations(std::unique_ptr<Environment> inner, const ObservationFeatures& map)
      : inner_(std::move(inner)), map_(&map) {}
  Eigen::VectorXd reset(Rng& rng) override { return (*map_)(inner_->reset(rng)); }
  StepResult step(const Eigen::VectorXd& action, Rng& rng) override {
    return inner_->step(action, rng);
  }
  Eigen::VectorXd observation() const override { return (*map_)(inner_->observation()); }

 private:
  std::unique_ptr<Environment> inner_;
  const ObservationFeatures* map_;
};

class ReplacedReward : public Environment {
 public:
  ReplacedReward(std::unique_ptr<Environment> inner, const StateActionReward& reward)
      : inner_(std::move(inner)), reward_(&reward) {}
  Eigen::VectorXd reset(Rng& rng) override { return inner_->reset(rng); }
  StepResult step(const Eigen::VectorXd& action, Rng& rng) override {
    const double r = (*reward_)(inner_->observation(), action);
    StepResult result = inner_->step(action, rng);
    result.reward = r;
    return result;
  }
  Eigen::VectorXd observation() const override { return inner_->observation(); }

 private:
  std::unique_ptr<Environment> inner_;
  const StateActionReward* reward_;
};

}  // namespace

ObservationMap::ObservationMap(const EnvironmentFactory& inner, ObservationFeatures map, int dim)
    : inner_(&inner), map_(std::move(map)), dim_(dim) {}

std::unique_ptr<Environment> ObservationMap::make() const {
  return std::make_unique<MappedObservations>(inner_->make(), map_);
}

RewardMap::RewardMap(const EnvironmentFactory& inner, StateActionReward reward)
    : inner_(&inner), reward_(std::move(reward)) {}

std::unique_ptr<Environment> RewardMap::make() const {
  return std::make_unique<ReplacedReward>(inner_->make(), reward_);
}

}  // namespace ilgap::walkers
