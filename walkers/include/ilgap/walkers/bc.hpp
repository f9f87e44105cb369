#pragma once
// Behaviour cloning for the walkers: ridge regression (Eigen) from normalised
// observation features to actions or an MLP (mlp_bc.hpp), and ensembles of
// either.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "ilgap/walkers/mlp_bc.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

enum class FeatureKind {
  linear,           // (z, 1) with z = (s - mean) / std
  fourier,          // (z, 1, sqrt(2/D) cos(Omega z + b)): linear plus D random Fourier features
  bounded_fourier,  // (1, sqrt(2/D) cos(Omega z + b)): |phi|^2 <= 3 (the game's discriminator)
  // (1, tanh(z / 3) / sqrt(d), sqrt(2/D) cos(Omega z + b)): |phi|^2 <= 4; the
  // saturated linear part gives the discriminator a slope far from the data,
  // where the Fourier part is flat (a discriminator for games from scratch).
  saturated_fourier,
};

// Observation -> feature vector; the normalisation is fitted on training states.
struct FeatureMap {
  FeatureKind kind = FeatureKind::linear;
  Eigen::VectorXd mean, stddev;
  Eigen::MatrixXd omega;  // D x obs_dim, rows ~ N(0, I / lengthscale^2)
  Eigen::VectorXd phase;  // D, ~ U(0, 2 pi)

  static FeatureMap fit(FeatureKind kind, const Eigen::MatrixXd& states, int n_fourier,
                        double lengthscale, std::uint64_t seed);
  int dim() const;
  Eigen::VectorXd operator()(const Eigen::VectorXd& obs) const;
};

enum class BcLearner { ridge, mlp };

struct BcConfig {
  BcLearner learner = BcLearner::ridge;
  MlpBcConfig mlp;  // the mlp learner's network and training
  FeatureKind features = FeatureKind::fourier;
  int n_fourier = 256;
  double lengthscale = 0;  // 0: sqrt(obs_dim) in normalised units
  double ridge = 1e-3;     // lambda in  sum |a - W phi|^2 + lambda n |W|^2
};

// a = clip(W phi(s), -1, 1), W fitted by ridge regression.
struct RidgeRegressor {
  FeatureMap features;
  Eigen::MatrixXd coef;  // act_dim x feature dim

  // states: obs_dim x n, targets: act_dim x n (columns are samples).
  static RidgeRegressor fit(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                            const BcConfig& config, std::uint64_t seed);
  Eigen::VectorXd predict(const Eigen::VectorXd& obs) const;
  ContinuousPolicy as_policy() const;
};

// A trained BC regressor of either kind, as the oracles and rollouts read it.
class Regressor {
 public:
  Regressor() = default;
  Regressor(RidgeRegressor ridge) : model_(std::move(ridge)) {}  // NOLINT: implicit on purpose
  Regressor(MlpRegressor mlp) : model_(std::move(mlp)) {}        // NOLINT
  Eigen::VectorXd predict(const Eigen::VectorXd& obs) const;
  ContinuousPolicy as_policy() const;

 private:
  std::variant<RidgeRegressor, MlpRegressor> model_;
};

// RidgeRegressor::fit or MlpRegressor::fit, as config.learner says.
Regressor fit_regressor(const Eigen::MatrixXd& states, const Eigen::MatrixXd& targets,
                        const BcConfig& config, std::uint64_t seed);

// Columns of all trajectories' observations / actions, in order.
Eigen::MatrixXd stack_observations(std::span<const Trajectory> trajectories);
Eigen::MatrixXd stack_actions(std::span<const Trajectory> trajectories);

// k members of config.learner's kind; member 0 is trained on all of D1 (it is pi^BC, the policy
// that rolls out in the replay estimate); members 1..k-1 on bootstrap resamples of D1's
// trajectories. Member i uses feature seed ensemble_member_seed(seed, i).
struct BcEnsemble {
  std::vector<Regressor> members;
  const Regressor& bc() const { return members.front(); }
};
std::uint64_t ensemble_member_seed(std::uint64_t seed, int i);
BcEnsemble train_ensemble(std::span<const Trajectory> d1, const BcConfig& config, int k,
                          std::uint64_t seed);

}  // namespace ilgap::walkers
