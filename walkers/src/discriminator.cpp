#include "ilgap/walkers/discriminator.hpp"

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

namespace {
Eigen::VectorXd concat(const Eigen::VectorXd& obs, const Eigen::VectorXd& action) {
  Eigen::VectorXd x(obs.size() + action.size());
  x << obs, action;
  return x;
}
}  // namespace

MomentFeatures MomentFeatures::fit(const WeightedSample& sample, int n_features, double lengthscale,
                                   std::uint64_t seed, FeatureKind kind) {
  if (n_features < 1) throw InputError("the discriminator needs at least one Fourier feature");
  if (kind != FeatureKind::bounded_fourier && kind != FeatureKind::saturated_fourier)
    throw InputError("the discriminator's features must be bounded");
  Eigen::MatrixXd pairs(sample.observations.rows() + sample.actions.rows(),
                        sample.observations.cols());
  pairs << sample.observations, sample.actions;
  return {FeatureMap::fit(kind, pairs, n_features, lengthscale, seed)};
}

Eigen::VectorXd MomentFeatures::operator()(const Eigen::VectorXd& obs,
                                           const Eigen::VectorXd& action) const {
  return map(concat(obs, action));
}

Eigen::VectorXd feature_moments(const MomentFeatures& features, const WeightedSample& sample) {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(features.dim());
  for (Eigen::Index i = 0; i < sample.weights.size(); ++i)
    mu += sample.weights[i] * features(sample.observations.col(i), sample.actions.col(i));
  return mu;
}

Eigen::VectorXd project_to_ball(const Eigen::VectorXd& w, double radius) {
  const double norm = w.norm();
  return norm > radius ? Eigen::VectorXd(w * (radius / norm)) : w;
}

Eigen::VectorXd best_response(const Eigen::VectorXd& gap) {
  const double norm = gap.norm();
  return norm > 0 ? Eigen::VectorXd(gap / norm) : Eigen::VectorXd::Zero(gap.size());
}

BallAscent::BallAscent(const Eigen::VectorXd& start, double step, bool optimistic, double radius)
    : secondary_(project_to_ball(start, radius)),
      played_(secondary_),
      step_(step),
      radius_(radius),
      optimistic_(optimistic) {}

void BallAscent::update(const Eigen::VectorXd& gradient) {
  if (optimistic_) {
    secondary_ = project_to_ball(secondary_ + step_ * gradient, radius_);
    played_ = project_to_ball(secondary_ + step_ * gradient, radius_);
  } else {
    played_ = project_to_ball(played_ + step_ * gradient, radius_);
  }
}

}  // namespace ilgap::walkers
