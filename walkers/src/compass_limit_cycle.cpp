#include "ilgap/walkers/compass_limit_cycle.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

CompassState section_state(const CompassParams& p, const Eigen::Vector3d& z) {
  return {p.slope - z[0], p.slope + z[0], z[1], z[2]};
}

Eigen::Vector3d section_coordinates(const CompassParams&, const CompassState& x) {
  return {0.5 * (x[1] - x[0]), x[2], x[3]};
}

StepMap step_map(const CompassParams& p, const CompassIntegration& in, const Eigen::Vector3d& z,
                 double max_time) {
  const SwingOutcome swing = simulate_swing(p, in, section_state(p, z), 0.0, max_time, true);
  StepMap out;
  out.ok = swing.strikes == 1 && !swing.scuffed;
  out.period = swing.elapsed;
  out.next = section_coordinates(p, swing.state);
  return out;
}

namespace {

Eigen::Matrix3d step_jacobian(const CompassParams& p, const CompassIntegration& in,
                              const Eigen::Vector3d& z, double h) {
  Eigen::Matrix3d jac;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d plus = z, minus = z;
    plus[j] += h;
    minus[j] -= h;
    const StepMap fp = step_map(p, in, plus), fm = step_map(p, in, minus);
    if (!fp.ok || !fm.ok) throw SolverError("compass limit cycle: step map failed near the guess");
    jac.col(j) = (fp.next - fm.next) / (2 * h);
  }
  return jac;
}

}  // namespace

CompassIntegration limit_cycle_integration() {
  CompassIntegration in;
  in.absolute_tolerance = 1e-12;
  in.relative_tolerance = 1e-12;
  return in;
}

LimitCycle find_limit_cycle(const CompassParams& p, const CompassIntegration& in,
                            const CompassState& guess, double tolerance, double h) {
  Eigen::Vector3d z = section_coordinates(p, guess);
  LimitCycle out;
  for (int iteration = 1; iteration <= 30; ++iteration) {
    const StepMap f = step_map(p, in, z);
    if (!f.ok) throw SolverError("compass limit cycle: the passive walker fell from the guess");
    const Eigen::Vector3d residual = f.next - z;
    out.newton_iterations = iteration;
    if (residual.norm() < tolerance) break;
    const Eigen::Matrix3d jac = step_jacobian(p, in, z, h);
    z -= (jac - Eigen::Matrix3d::Identity()).partialPivLu().solve(residual);
    if (iteration == 30) throw SolverError("compass limit cycle: Newton did not converge");
  }
  const StepMap f = step_map(p, in, z);
  out.fixed_point = section_state(p, z);
  out.period = f.period;
  out.residual = (f.next - z).norm();
  out.step_length = 2 * p.length() * std::sin(z[0]);
  out.jacobian = step_jacobian(p, in, z, h);
  const Eigen::EigenSolver<Eigen::Matrix3d> eig(out.jacobian);
  for (int i = 0; i < 3; ++i) out.eigenvalues.push_back(eig.eigenvalues()[i]);
  std::sort(out.eigenvalues.begin(), out.eigenvalues.end(),
            [](auto x, auto y) { return std::abs(x) > std::abs(y); });
  return out;
}

}  // namespace ilgap::walkers
