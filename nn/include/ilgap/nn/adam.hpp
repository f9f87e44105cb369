#pragma once
// Adam (Kingma and Ba 2015) and its optimistic variant OAdam (Daskalakis,
// Ilyas, Syrgkanis and Zeng 2018, the optimiser the paper uses for both
// players of moment matching) on a flat parameter vector. Both descend:
// a player that maximises passes the negated gradient.

#include <Eigen/Core>

#include "ilgap/nn/mlp.hpp"

namespace ilgap::nn {

struct AdamConfig {
  double learning_rate = 3e-4;
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
  // OAdam: theta_{t+1} = theta_t - eta (2 d_t - d_{t-1}), d_t = m^_t / (sqrt(v^_t) + eps),
  // instead of Adam's theta_t - eta d_t.
  bool optimistic = false;
};

template <class Scalar>
class Adam {
 public:
  Adam(Eigen::Index parameters, AdamConfig config);
  // One step of theta against `gradient` (same length), at the current learning rate.
  void step(Vector<Scalar>& theta, const Vector<Scalar>& gradient);
  void set_learning_rate(double learning_rate) { config_.learning_rate = learning_rate; }
  const AdamConfig& config() const { return config_; }
  long steps() const { return t_; }

 private:
  AdamConfig config_;
  Vector<Scalar> m_, v_, last_direction_;
  long t_ = 0;
};

// Polyak averaging of target networks: target <- (1 - tau) target + tau source.
template <class Scalar>
void soft_update(Vector<Scalar>& target, const Vector<Scalar>& source, double tau);

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace ilgap::nn
