#pragma once
// The passive compass gait's step map (Poincare map on the post-impact section)
// and its period-one fixed point, found by Newton's method.

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "ilgap/walkers/compass_integrator.hpp"

namespace ilgap::walkers {

// Post-impact states lie on theta_st + theta_sw = 2 gamma; the section's
// coordinates are z = (alpha, omega_st, omega_sw) with theta_st = gamma - alpha,
// theta_sw = gamma + alpha (alpha: half the inter-leg angle).
CompassState section_state(const CompassParams& params, const Eigen::Vector3d& z);
Eigen::Vector3d section_coordinates(const CompassParams& params, const CompassState& x);

struct StepMap {
  Eigen::Vector3d next = Eigen::Vector3d::Zero();  // z after the next heel strike
  double period = 0;                               // s from impact to impact
  bool ok = false;                                 // false: fell, scuffed or no strike
};
// One passive step from the post-impact state z (at most max_time seconds).
StepMap step_map(const CompassParams& params, const CompassIntegration& integration,
                 const Eigen::Vector3d& z, double max_time = 5.0);

struct LimitCycle {
  CompassState fixed_point{};  // post-impact state of the period-one gait
  double period = 0;           // s
  double step_length = 0;      // m along the slope
  Eigen::Matrix3d jacobian;    // of the step map at the fixed point (central differences)
  std::vector<std::complex<double>> eigenvalues;  // of the jacobian, by decreasing modulus
  int newton_iterations = 0;
  double residual = 0;  // |P(z*) - z*|
};

// Newton's method on P(z) - z from `guess` (a post-impact state); the
// Jacobian is by central differences of step h. Throws SolverError if it
// does not converge to `tolerance`.
LimitCycle find_limit_cycle(const CompassParams& params, const CompassIntegration& integration,
                            const CompassState& guess, double tolerance = 1e-10, double h = 1e-6);

// Integration settings for the limit cycle (tighter than a rollout's).
CompassIntegration limit_cycle_integration();

}  // namespace ilgap::walkers
