#pragma once
// The compass walker's expert: hip-torque feedback that tracks the passive
// limit cycle. Along the cycle the swing angle is a function of the stance
// angle (theta_st rises monotonically over a step), theta_sw = f(theta_st),
// with slope f' = omega_sw / omega_st: f is the cubic Hermite interpolant
// (Boost.Math) of the cycle's (theta_st, theta_sw, omega_sw / omega_st)
// sampled every few milliseconds. The expert is the PD law on the
// virtual-constraint error
//   u = kp (theta_sw - f(theta_st)) + kd (omega_sw - f'(theta_st) omega_st),
//   a = clip(u / torque_limit, -1, 1),
// which is zero on the cycle and pulls the swing leg back onto it elsewhere
// (theta_st is clamped to the cycle's range inside f). Deterministic.

#include <Eigen/Core>
#include <memory>

#include "ilgap/walkers/compass_env.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

struct TrackingGains {
  double kp = 5.0;   // N m / rad
  double kd = 12.0;  // N m s / rad
};

namespace detail {
struct ConstraintCurve;  // the interpolant (compass_expert.cpp)
}

struct LimitCycleTracker {
  std::shared_ptr<const detail::ConstraintCurve> curve;  // f on [stance_min, stance_max]
  double stance_min = 0, stance_max = 0;
  TrackingGains gains;
  double torque_limit = 1;

  double constraint(double stance) const;        // f
  double constraint_slope(double stance) const;  // f'
  Eigen::VectorXd act(const Eigen::VectorXd& obs) const;
  ContinuousPolicy as_policy() const;
};

// Fits f to the model's limit cycle sampled every `sample_period` seconds of one step.
LimitCycleTracker make_tracking_expert(const CompassModel& model, const TrackingGains& gains,
                                       double torque_limit, double sample_period = 0.005);

}  // namespace ilgap::walkers
