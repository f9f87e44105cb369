#include "ilgap/walkers/mlp_bc.hpp"

#include "ilgap/errors.hpp"
#include "ilgap/nn/adam.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::walkers {

namespace {
// Stream tags inside one fit's seed: the initial weights and the minibatches.
constexpr std::uint64_t kInit = 0x1417, kBatches = 0xba7c;
}  // namespace

MlpRegressor MlpRegressor::fit(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                               const MlpBcConfig& config, std::uint64_t seed) {
  if (states.cols() != targets.cols()) throw InputError("BC: states and targets differ in count");
  if (states.cols() < 2) throw InputError("BC needs at least two states");
  if (config.width < 1 || config.depth < 0 || config.steps < 0 || config.batch < 1 ||
      !(config.learning_rate > 0))
    throw InputError("MLP BC: needs width, batch >= 1, depth, steps >= 0, learning rate > 0");
  MlpRegressor r;
  r.mean = states.rowwise().mean();
  const Eigen::MatrixXd centred = states.colwise() - r.mean;
  r.stddev = (centred.array().square().rowwise().sum() / static_cast<double>(states.cols()))
                 .sqrt()
                 .matrix();
  for (Eigen::Index i = 0; i < r.stddev.size(); ++i)
    if (!(r.stddev[i] > 1e-8)) r.stddev[i] = 1.0;
  const Eigen::MatrixXf z = (centred.array().colwise() / r.stddev.array()).matrix().cast<float>();
  const Eigen::MatrixXf y = targets.cast<float>();
  const nn::MlpShape shape = nn::mlp_shape(static_cast<int>(states.rows()), config.width,
                                           config.depth, static_cast<int>(targets.rows()));
  r.net = nn::Mlp<float>::orthogonal(shape, mix_seed(seed, std::array<std::uint64_t, 1>{kInit}));
  nn::Adam<float> adam(shape.parameter_count(), {.learning_rate = config.learning_rate});
  nn::MlpTape<float> tape;
  Eigen::MatrixXf xb(z.rows(), config.batch), yb(y.rows(), config.batch), dy;
  Eigen::VectorXf grad(shape.parameter_count());
  Rng rng(mix_seed(seed, std::array<std::uint64_t, 1>{kBatches}));
  const auto n = static_cast<double>(z.cols());
  // d/dy of mean over the batch and the action dimensions of (y - a)^2 (MSELoss).
  const float scale = 2.0f / static_cast<float>(config.batch * y.rows());
  for (int step = 0; step < config.steps; ++step) {
    for (int j = 0; j < config.batch; ++j) {
      const auto i = static_cast<Eigen::Index>(uniform01(rng) * n);
      xb.col(j) = z.col(i);
      yb.col(j) = y.col(i);
    }
    dy = scale * (nn::forward(r.net, xb, tape) - yb);
    grad.setZero();
    nn::backward(r.net, tape, dy, grad);
    adam.step(r.net.parameters, grad);
  }
  return r;
}

Eigen::VectorXd MlpRegressor::predict(const Eigen::VectorXd& obs) const {
  const Eigen::MatrixXf z = (obs - mean).cwiseQuotient(stddev).cast<float>();
  return net(z).cast<double>().cwiseMax(-1.0).cwiseMin(1.0);
}

}  // namespace ilgap::walkers
