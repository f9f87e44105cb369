#pragma once
// The discriminator of the moment-matching game (game.hpp): the integral
// probability metric class F = { f_w(s, a) = w . phi(s, a) : |w|_2 <= 1 },
// phi a bounded random-Fourier-feature map of the normalised (s, a)
// (FeatureKind::bounded_fourier). F is symmetric (f in F => -f in F), so
//   max_{f in F} E_pi[f] - E^[f] = max_{|w|<=1} w . (mu_pi - mu^) = |mu_pi - mu^|_2,
// bounded (|f| <= |phi| <= sqrt 3), and contains the constants |c| <= 1 (the
// feature 1: the total visitation mass, i.e. how long episodes last) and, as
// D grows, approximates the unit ball of the RKHS of 1 + a Gaussian kernel.
// The discriminator plays optimistic projected online gradient ascent on the
// ball (optimistic mirror descent with the Euclidean mirror map; Rakhlin and
// Sridharan 2013), the last gradient as its hint.

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/replay.hpp"

namespace ilgap::walkers {

// phi(s, a) = (1, sqrt(2/D) cos(Omega z + b)) (bounded_fourier) or with a
// saturated linear part (saturated_fourier, bc.hpp), z the (s, a) normalised
// by the mean and std of `sample`'s pairs (unweighted), Omega ~ N(0, I / lengthscale^2).
struct MomentFeatures {
  FeatureMap map;
  static MomentFeatures fit(const WeightedSample& sample, int n_features, double lengthscale,
                            std::uint64_t seed,
                            FeatureKind kind = FeatureKind::bounded_fourier);
  int dim() const { return map.dim(); }
  Eigen::VectorXd operator()(const Eigen::VectorXd& obs, const Eigen::VectorXd& action) const;
};

// mu = sum_i w_i phi(s_i, a_i): the target's moments (for empirical_sample of
// rollouts, (1/(n H)) sum over episodes and steps).
Eigen::VectorXd feature_moments(const MomentFeatures& features, const WeightedSample& sample);

// Euclidean projection onto { |w|_2 <= radius }.
Eigen::VectorXd project_to_ball(const Eigen::VectorXd& w, double radius = 1.0);

// The discriminator's best response to the moment gap g = mu_pi - mu^:
// argmax_{|w|<=1} w . g = g / |g| (0 if g = 0), with value |g|.
Eigen::VectorXd best_response(const Eigen::VectorXd& gap);

// Online projected gradient ascent on the ball. Optimistic (two sequences):
//   w~_{t+1} = P(w~_t + eta g_t),  w_{t+1} = P(w~_{t+1} + eta g_t),
// plays w_t; plain: w_{t+1} = P(w_t + eta g_t). Both sequences start at `start`.
class BallAscent {
 public:
  BallAscent(const Eigen::VectorXd& start, double step, bool optimistic = true,
             double radius = 1.0);
  const Eigen::VectorXd& play() const { return played_; }
  void update(const Eigen::VectorXd& gradient);
  void set_step(double step) { step_ = step; }

 private:
  Eigen::VectorXd secondary_, played_;
  double step_, radius_;
  bool optimistic_;
};

}  // namespace ilgap::walkers
