#include "ilgap/walkers/bc.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/streams.hpp"

namespace ilgap::walkers {

FeatureMap FeatureMap::fit(FeatureKind kind, const Eigen::MatrixXd& states, int n_fourier,
                           double lengthscale, std::uint64_t seed) {
  if (states.cols() < 2) throw InputError("BC needs at least two states");
  FeatureMap map;
  map.kind = kind;
  map.mean = states.rowwise().mean();
  const Eigen::MatrixXd centred = states.colwise() - map.mean;
  map.stddev = (centred.array().square().rowwise().sum() / static_cast<double>(states.cols()))
                   .sqrt()
                   .matrix();
  for (Eigen::Index i = 0; i < map.stddev.size(); ++i)
    if (!(map.stddev[i] > 1e-8)) map.stddev[i] = 1.0;
  if (kind != FeatureKind::linear) {
    const auto d = states.rows();
    const double ell = lengthscale > 0 ? lengthscale : std::sqrt(static_cast<double>(d));
    Rng rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0 / ell);
    map.omega.resize(n_fourier, d);
    for (Eigen::Index i = 0; i < map.omega.size(); ++i) map.omega.data()[i] = gauss(rng);
    map.phase.resize(n_fourier);
    for (Eigen::Index i = 0; i < n_fourier; ++i)
      map.phase[i] = 2 * std::numbers::pi * uniform01(rng);
  }
  return map;
}

int FeatureMap::dim() const {
  switch (kind) {
    case FeatureKind::linear:
      return static_cast<int>(mean.size() + 1);
    case FeatureKind::fourier:
      return static_cast<int>(mean.size() + 1 + phase.size());
    case FeatureKind::bounded_fourier:
      return static_cast<int>(1 + phase.size());
    case FeatureKind::saturated_fourier:
      return static_cast<int>(1 + mean.size() + phase.size());
  }
  return 0;
}

Eigen::VectorXd FeatureMap::operator()(const Eigen::VectorXd& obs) const {
  Eigen::VectorXd phi(dim());
  const Eigen::VectorXd z = (obs - mean).cwiseQuotient(stddev);
  if (kind == FeatureKind::saturated_fourier) {
    phi[0] = 1.0;
    phi.segment(1, z.size()) =
        (z.array() / 3.0).tanh().matrix() / std::sqrt(static_cast<double>(z.size()));
    const double scale = std::sqrt(2.0 / static_cast<double>(phase.size()));
    phi.tail(phase.size()) = scale * (omega * z + phase).array().cos().matrix();
    return phi;
  }
  const auto d = kind == FeatureKind::bounded_fourier ? 0 : mean.size();
  phi.head(d) = z;
  phi[d] = 1.0;
  if (kind != FeatureKind::linear) {
    const double scale = std::sqrt(2.0 / static_cast<double>(phase.size()));
    phi.tail(phase.size()) = scale * (omega * z + phase).array().cos().matrix();
  }
  return phi;
}

RidgeRegressor RidgeRegressor::fit(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                                   const BcConfig& config, std::uint64_t seed) {
  if (states.cols() != targets.cols()) throw InputError("BC: states and targets differ in count");
  RidgeRegressor r;
  r.features = FeatureMap::fit(config.features, states, config.n_fourier, config.lengthscale, seed);
  const int p = r.features.dim();
  const auto n = states.cols();
  Eigen::MatrixXd phi(p, n);
  for (Eigen::Index j = 0; j < n; ++j) phi.col(j) = r.features(states.col(j));
  Eigen::MatrixXd gram = phi * phi.transpose();
  gram.diagonal().array() += config.ridge * static_cast<double>(n);
  r.coef = gram.ldlt().solve(phi * targets.transpose()).transpose();
  return r;
}

Eigen::VectorXd RidgeRegressor::predict(const Eigen::VectorXd& obs) const {
  return (coef * features(obs)).cwiseMax(-1.0).cwiseMin(1.0);
}

ContinuousPolicy RidgeRegressor::as_policy() const {
  auto shared = std::make_shared<const RidgeRegressor>(*this);
  return [shared](const Eigen::VectorXd& obs) { return shared->predict(obs); };
}

Eigen::VectorXd Regressor::predict(const Eigen::VectorXd& obs) const {
  return std::visit([&](const auto& model) { return model.predict(obs); }, model_);
}

ContinuousPolicy Regressor::as_policy() const {
  auto shared = std::make_shared<const Regressor>(*this);
  return [shared](const Eigen::VectorXd& obs) { return shared->predict(obs); };
}

Regressor fit_regressor(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                        const BcConfig& config, std::uint64_t seed) {
  if (config.learner == BcLearner::mlp) return MlpRegressor::fit(states, targets, config.mlp, seed);
  return RidgeRegressor::fit(states, targets, config, seed);
}

namespace {
template <class Member>
Eigen::MatrixXd stack(std::span<const Trajectory> trajectories, Member member) {
  Eigen::Index rows = 0, cols = 0;
  for (const auto& t : trajectories) {
    rows = (t.*member).rows();
    cols += (t.*member).cols();
  }
  Eigen::MatrixXd out(rows, cols);
  Eigen::Index c = 0;
  for (const auto& t : trajectories) {
    out.middleCols(c, (t.*member).cols()) = t.*member;
    c += (t.*member).cols();
  }
  return out;
}
}  // namespace

Eigen::MatrixXd stack_observations(std::span<const Trajectory> trajectories) {
  return stack(trajectories, &Trajectory::observations);
}
Eigen::MatrixXd stack_actions(std::span<const Trajectory> trajectories) {
  return stack(trajectories, &Trajectory::actions);
}

std::uint64_t ensemble_member_seed(std::uint64_t seed, int i) {
  return stream_seed(seed, Stream::bc_member, i);
}

BcEnsemble train_ensemble(std::span<const Trajectory> d1, const BcConfig& config, int k,
                          std::uint64_t seed) {
  if (d1.empty() || k < 1) throw InputError("an ensemble needs D1 and k >= 1");
  BcEnsemble ensemble;
  for (int i = 0; i < k; ++i) {
    const std::uint64_t member_seed = ensemble_member_seed(seed, i);
    std::vector<Trajectory> sample;
    if (i == 0) {
      sample.assign(d1.begin(), d1.end());
    } else {
      Rng rng(xor_stream(member_seed, Stream::bootstrap));
      for (std::size_t j = 0; j < d1.size(); ++j)
        sample.push_back(
            d1[static_cast<std::size_t>(uniform01(rng) * static_cast<double>(d1.size()))]);
    }
    ensemble.members.push_back(
        fit_regressor(stack_observations(sample), stack_actions(sample), config, member_seed));
  }
  return ensemble;
}

}  // namespace ilgap::walkers
