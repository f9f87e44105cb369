#pragma once
// The paper's neural discriminator for moment matching (experiments
// appendix, table learnerparams, and the released learners): f(s, a) an MLP
// (256 x 2 ReLU, orthogonal initialisation) on the normalised (s, a), trained
// by optimistic Adam to ascend
//   E_pi[f] - E^[f] - lambda E_x~[(|grad_x f(x~)|_2 - c)^2],
// the last term a gradient penalty (Gulrajani et al. 2017) on interpolates
// x~ = alpha x_E + (1 - alpha) x_pi, alpha ~ U(0, 1), between pairs drawn from
// the target and from the learner, with the paper's lambda = 10 and target
// norm c = 0.4. The policy player then maximises -f, as with the ball of
// discriminator.hpp.

#include <Eigen/Core>
#include <cstdint>

#include "ilgap/nn/adam.hpp"
#include "ilgap/nn/mlp.hpp"
#include "ilgap/walkers/replay.hpp"

namespace ilgap::walkers {

struct MlpDiscriminatorConfig {
  int width = 256, depth = 2;
  int steps = 20;               // OAdam steps per game round
  int batch = 2048;             // pairs drawn from each side per step (table learnerparams)
  double learning_rate = 8e-3;  // eta_0; round k >= 1 steps at eta_0 / k (the released learner)
  double penalty_weight = 10, penalty_target = 0.4;
};

class MlpDiscriminator {
 public:
  // mean, stddev: the normalisation of (s, a) pairs (the target's).
  MlpDiscriminator(Eigen::VectorXd mean, Eigen::VectorXd stddev,
                   const MlpDiscriminatorConfig& config, std::uint64_t seed);
  double operator()(const Eigen::VectorXd& obs, const Eigen::VectorXd& action) const;
  // config.steps ascent steps at `learning_rate` on minibatches of the
  // learner's and the target's weighted samples (drawn in proportion to
  // their weights, each side's mean scaled by its total weight, so that the
  // objective's expectation is sum_i w_i f(x_i) over each sample).
  void update(const WeightedSample& learner, const WeightedSample& target, double learning_rate,
              std::uint64_t seed);
  const nn::Mlp<double>& network() const { return net_; }
  double last_penalty() const { return last_penalty_; }

 private:
  Eigen::VectorXd mean_, stddev_;
  MlpDiscriminatorConfig config_;
  nn::Mlp<double> net_;
  nn::Adam<double> optimiser_;
  double last_penalty_ = 0;
};

}  // namespace ilgap::walkers
