#pragma once
// The planar compass-gait biped on a slope (Goswami, Thuilot and Espiau 1996;
// Garcia et al. 1998): two rigid legs of length l = a + b with point feet, a
// point hip mass m_H and a point mass m on each leg at distance a from its
// foot. docs/compass.md derives the swing equations and the impact map.
//
// Coordinates: x forward and down the slope direction's horizontal, y up;
// the slope descends at angle gamma. Each leg's angle is the angle of its
// foot-to-hip vector from the vertical, positive towards +x, so after heel
// strike the legs simply swap. State x = (theta_st, theta_sw, omega_st,
// omega_sw). The hip torque u acts between the legs with B = (1, -1): u > 0
// swings the swing leg forward and pushes the stance leg forward.

#include <Eigen/Core>
#include <array>

namespace ilgap::walkers {

struct CompassParams {
  double hip_mass = 10.0;                // m_H (kg)
  double leg_mass = 5.0;                 // m (kg)
  double a = 0.5;                        // foot to leg mass (m)
  double b = 0.5;                        // leg mass to hip (m)
  double slope = 0.0523598775598298873;  // gamma = 3 degrees (rad)
  double gravity = 9.81;
  double length() const { return a + b; }
};

// Throws InputError naming the field if a parameter is not physical.
void validate(const CompassParams& params);

using CompassState = std::array<double, 4>;  // theta_st, theta_sw, omega_st, omega_sw

// M(q), C(q, qdot) qdot and G(q) of  M q'' + C q' + G = B u  (docs/compass.md).
Eigen::Matrix2d mass_matrix(const CompassParams& p, const CompassState& x);
Eigen::Vector2d coriolis_forces(const CompassParams& p, const CompassState& x);
Eigen::Vector2d gravity_forces(const CompassParams& p, const CompassState& x);
// dx/dt of the swing phase under hip torque u (N m).
CompassState swing_derivative(const CompassParams& p, const CompassState& x, double torque);

// Kinetic plus potential energy (potential zero at the stance foot's height).
double mechanical_energy(const CompassParams& p, const CompassState& x);
// Height of the swing foot above the slope line through the stance foot,
// l (cos(theta_st - gamma) - cos(theta_sw - gamma)).
double swing_foot_height(const CompassParams& p, const CompassState& x);
// Height of the hip above the slope, l cos(theta_st - gamma).
double hip_height(const CompassParams& p, const CompassState& x);
// Distance along the slope from the stance foot to the swing foot,
// l (sin(theta_st - gamma) - sin(theta_sw - gamma)) (positive: swing foot ahead).
double step_length(const CompassParams& p, const CompassState& x);

// Heel-strike impact and leg swap: the post-impact state, from conservation
// of the whole system's angular momentum about the new contact point and of
// the pre-impact stance leg's angular momentum about the hip. x must be on
// the ground (theta_st + theta_sw = 2 gamma); Q+ qdot+ = Q- qdot- is solved
// in closed form.
CompassState impact_map(const CompassParams& p, const CompassState& pre);

}  // namespace ilgap::walkers
