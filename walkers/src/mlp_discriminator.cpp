#include "ilgap/walkers/mlp_discriminator.hpp"

#include <algorithm>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::walkers {

namespace {

// Indices drawn with probability proportional to the (non-negative) weights.
class WeightedDraw {
 public:
  explicit WeightedDraw(const Eigen::VectorXd& weights) : cumulative_(weights.size()) {
    double total = 0;
    for (Eigen::Index i = 0; i < weights.size(); ++i)
      cumulative_[static_cast<std::size_t>(i)] = total += std::max(weights[i], 0.0);
    if (!(total > 0)) throw InputError("MLP discriminator: a sample without positive weight");
  }
  double total() const { return cumulative_.back(); }
  Eigen::Index operator()(Rng& rng) const {
    const double u = uniform01(rng) * total();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
    return std::min<Eigen::Index>(it - cumulative_.begin(),
                                  static_cast<Eigen::Index>(cumulative_.size()) - 1);
  }

 private:
  std::vector<double> cumulative_;
};

}  // namespace

MlpDiscriminator::MlpDiscriminator(Eigen::VectorXd mean, Eigen::VectorXd stddev,
                                   const MlpDiscriminatorConfig& config, std::uint64_t seed)
    : mean_(std::move(mean)),
      stddev_(std::move(stddev)),
      config_(config),
      net_(nn::Mlp<double>::orthogonal(
          nn::mlp_shape(static_cast<int>(mean_.size()), config.width, config.depth, 1), seed)),
      optimiser_(net_.parameters.size(),
                 {.learning_rate = config.learning_rate, .optimistic = true}) {
  if (config.steps < 0 || config.batch < 1 || !(config.penalty_weight >= 0))
    throw InputError("MLP discriminator: needs steps >= 0, batch >= 1, penalty weight >= 0");
}

double MlpDiscriminator::operator()(const Eigen::VectorXd& obs,
                                    const Eigen::VectorXd& action) const {
  Eigen::MatrixXd x(mean_.size(), 1);
  x << obs, action;
  x.col(0) = (x.col(0) - mean_).cwiseQuotient(stddev_);
  return net_(x)(0, 0);
}

void MlpDiscriminator::update(const WeightedSample& learner, const WeightedSample& target,
                              double learning_rate, std::uint64_t seed) {
  const WeightedDraw from_learner(learner.weights), from_target(target.weights);
  const auto dim = mean_.size();
  const int batch = config_.batch;
  const auto pair = [&](const WeightedSample& s, Eigen::Index i) {
    Eigen::VectorXd x(dim);
    x << s.observations.col(i), s.actions.col(i);
    return Eigen::VectorXd((x - mean_).cwiseQuotient(stddev_));
  };
  Rng rng(seed);
  Eigen::MatrixXd xl(dim, batch), xt(dim, batch), xi(dim, batch);
  nn::MlpTape<double> tape;
  Eigen::VectorXd grad(net_.parameters.size());
  optimiser_.set_learning_rate(learning_rate);
  for (int step = 0; step < config_.steps; ++step) {
    for (int j = 0; j < batch; ++j) {
      xl.col(j) = pair(learner, from_learner(rng));
      xt.col(j) = pair(target, from_target(rng));
      const double alpha = uniform01(rng);
      xi.col(j) = alpha * xt.col(j) + (1 - alpha) * xl.col(j);
    }
    // Descend the negated objective: -(W_pi mean f(x_pi) - W^ mean f(x^)) + lambda P.
    grad.setZero();
    nn::forward(net_, xl, tape);
    nn::backward(
        net_, tape,
        Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, batch, -from_learner.total() / batch)), grad);
    nn::forward(net_, xt, tape);
    nn::backward(net_, tape,
                 Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, batch, from_target.total() / batch)),
                 grad);
    last_penalty_ =
        nn::gradient_penalty(net_, xi, config_.penalty_target, config_.penalty_weight, tape, grad);
    optimiser_.step(net_.parameters, grad);
  }
}

}  // namespace ilgap::walkers
