#pragma once
// Neural behaviour cloning, as the paper's learners (experiments appendix,
// table bcparams and the released learners): an MLP (256 x 2 ReLU by default,
// orthogonal initialisation) from normalised observations to actions, trained
// by Adam on the mean squared error over minibatches drawn with replacement.
// a = clip(net(z), -1, 1), z = (s - mean) / std with D's mean and std.

#include <Eigen/Core>
#include <cstdint>

#include "ilgap/nn/mlp.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

struct MlpBcConfig {
  int width = 256, depth = 2;
  int steps = 100000;  // table bcparams: 1e5 training steps
  int batch = 32;
  double learning_rate = 3e-4;  // Adam, as the released BC
};

struct MlpRegressor {
  Eigen::VectorXd mean, stddev;
  nn::Mlp<float> net;

  // states: obs_dim x n, targets: act_dim x n (columns are samples). The
  // network's seed and the minibatch stream both derive from `seed`.
  static MlpRegressor fit(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                          const MlpBcConfig& config, std::uint64_t seed);
  Eigen::VectorXd predict(const Eigen::VectorXd& obs) const;
};

}  // namespace ilgap::walkers
