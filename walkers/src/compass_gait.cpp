#include "ilgap/walkers/compass_gait.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

void validate(const CompassParams& p) {
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0))
      throw InputError(std::string("compass walker: ") + name + " must be positive, got " +
                       std::to_string(v));
  };
  positive(p.hip_mass, "hip_mass");
  positive(p.leg_mass, "leg_mass");
  positive(p.a, "a");
  positive(p.b, "b");
  positive(p.gravity, "gravity");
  if (!(std::isfinite(p.slope) && std::abs(p.slope) < 0.5))
    throw InputError("compass walker: slope must lie in (-0.5, 0.5) rad, got " +
                     std::to_string(p.slope));
}

Eigen::Matrix2d mass_matrix(const CompassParams& p, const CompassState& x) {
  const double l = p.length(), m = p.leg_mass;
  const double coupling = -m * l * p.b * std::cos(x[0] - x[1]);
  Eigen::Matrix2d mass;
  mass << p.hip_mass * l * l + m * (p.a * p.a + l * l), coupling, coupling, m * p.b * p.b;
  return mass;
}

Eigen::Vector2d coriolis_forces(const CompassParams& p, const CompassState& x) {
  const double k = p.leg_mass * p.length() * p.b * std::sin(x[0] - x[1]);
  return {-k * x[3] * x[3], k * x[2] * x[2]};
}

Eigen::Vector2d gravity_forces(const CompassParams& p, const CompassState& x) {
  const double l = p.length(), m = p.leg_mass;
  return {-p.gravity * (p.hip_mass * l + m * p.a + m * l) * std::sin(x[0]),
          p.gravity * m * p.b * std::sin(x[1])};
}

CompassState swing_derivative(const CompassParams& p, const CompassState& x, double torque) {
  const Eigen::Vector2d rhs =
      Eigen::Vector2d(torque, -torque) - coriolis_forces(p, x) - gravity_forces(p, x);
  // 2 x 2 solve by Cramer's rule: M is symmetric positive definite.
  const Eigen::Matrix2d mass = mass_matrix(p, x);
  const double det = mass(0, 0) * mass(1, 1) - mass(0, 1) * mass(1, 0);
  return {x[2], x[3], (mass(1, 1) * rhs[0] - mass(0, 1) * rhs[1]) / det,
          (mass(0, 0) * rhs[1] - mass(1, 0) * rhs[0]) / det};
}

double mechanical_energy(const CompassParams& p, const CompassState& x) {
  const Eigen::Vector2d qdot(x[2], x[3]);
  const double l = p.length(), m = p.leg_mass;
  const double kinetic = 0.5 * qdot.dot(mass_matrix(p, x) * qdot);
  const double potential =
      p.gravity * ((p.hip_mass * l + m * p.a + m * l) * std::cos(x[0]) - m * p.b * std::cos(x[1]));
  return kinetic + potential;
}

double swing_foot_height(const CompassParams& p, const CompassState& x) {
  return p.length() * (std::cos(x[0] - p.slope) - std::cos(x[1] - p.slope));
}

double hip_height(const CompassParams& p, const CompassState& x) {
  return p.length() * std::cos(x[0] - p.slope);
}

double step_length(const CompassParams& p, const CompassState& x) {
  return p.length() * (std::sin(x[0] - p.slope) - std::sin(x[1] - p.slope));
}

CompassState impact_map(const CompassParams& p, const CompassState& pre) {
  const double l = p.length(), m = p.leg_mass, a = p.a, b = p.b, mh = p.hip_mass;
  const double c = std::cos(pre[0] - pre[1]);  // cos of the inter-leg angle
  // Row 0: whole system about the new contact point; row 1: the pre-impact
  // stance leg (the post-impact swing leg) about the hip. Both rows negated
  // so that the diagonal is positive (docs/compass.md).
  Eigen::Matrix2d before, after;
  before << (mh * l * l + 2 * m * a * l) * c - m * a * b, -m * a * b,  //
      -m * a * b, 0.0;
  after << mh * l * l + m * a * a + m * l * l - m * b * l * c, m * b * b - m * l * b * c,  //
      -m * b * l * c, m * b * b;
  const Eigen::Vector2d rates = after.inverse() * (before * Eigen::Vector2d(pre[2], pre[3]));
  return {pre[1], pre[0], rates[0], rates[1]};
}

}  // namespace ilgap::walkers
