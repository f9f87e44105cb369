#include "ilgap/nn/adam.hpp"

#include <cmath>

#include "ilgap/errors.hpp"

namespace ilgap::nn {

template <class Scalar>
Adam<Scalar>::Adam(Eigen::Index parameters, AdamConfig config)
    : config_(config),
      m_(Vector<Scalar>::Zero(parameters)),
      v_(Vector<Scalar>::Zero(parameters)),
      last_direction_(Vector<Scalar>::Zero(parameters)) {
  if (!(config.learning_rate >= 0) || !(config.beta1 >= 0 && config.beta1 < 1) ||
      !(config.beta2 >= 0 && config.beta2 < 1) || !(config.epsilon > 0))
    throw InputError("Adam: needs learning rate >= 0, 0 <= beta1, beta2 < 1 and epsilon > 0");
}

template <class Scalar>
void Adam<Scalar>::step(Vector<Scalar>& theta, const Vector<Scalar>& gradient) {
  if (theta.size() != m_.size() || gradient.size() != m_.size())
    throw InputError("Adam: parameter or gradient size differs from the optimiser's");
  ++t_;
  const auto b1 = static_cast<Scalar>(config_.beta1), b2 = static_cast<Scalar>(config_.beta2);
  m_ = b1 * m_ + (Scalar(1) - b1) * gradient;
  v_ = b2 * v_ + (Scalar(1) - b2) * gradient.cwiseAbs2();
  const auto c1 = static_cast<Scalar>(1 - std::pow(config_.beta1, static_cast<double>(t_)));
  const auto c2 = static_cast<Scalar>(1 - std::pow(config_.beta2, static_cast<double>(t_)));
  const auto eta = static_cast<Scalar>(config_.learning_rate);
  const auto eps = static_cast<Scalar>(config_.epsilon);
  if (!config_.optimistic) {
    theta.array() -= eta * (m_.array() / c1) / ((v_.array() / c2).sqrt() + eps);
    return;
  }
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const Scalar d = (m_[i] / c1) / (std::sqrt(v_[i] / c2) + eps);
    theta[i] -= eta * (Scalar(2) * d - last_direction_[i]);
    last_direction_[i] = d;
  }
}

template <class Scalar>
void soft_update(Vector<Scalar>& target, const Vector<Scalar>& source, double tau) {
  if (target.size() != source.size()) throw InputError("soft update: sizes differ");
  const auto t = static_cast<Scalar>(tau);
  target = (Scalar(1) - t) * target + t * source;
}

template class Adam<float>;
template class Adam<double>;
template void soft_update(Vector<float>&, const Vector<float>&, double);
template void soft_update(Vector<double>&, const Vector<double>&, double);

}  // namespace ilgap::nn
