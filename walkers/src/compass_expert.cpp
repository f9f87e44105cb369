#include "ilgap/walkers/compass_expert.hpp"

#include <algorithm>
#include <boost/math/interpolators/cubic_hermite.hpp>
#include <vector>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

namespace detail {
struct ConstraintCurve {
  boost::math::interpolators::cubic_hermite<std::vector<double>> spline;
};
}  // namespace detail

double LimitCycleTracker::constraint(double stance) const {
  return curve->spline(std::clamp(stance, stance_min, stance_max));
}

double LimitCycleTracker::constraint_slope(double stance) const {
  if (stance < stance_min || stance > stance_max) return 0;  // f is constant outside
  return curve->spline.prime(stance);
}

Eigen::VectorXd LimitCycleTracker::act(const Eigen::VectorXd& obs) const {
  const double u = gains.kp * (obs[1] - constraint(obs[0])) +
                   gains.kd * (obs[3] - constraint_slope(obs[0]) * obs[2]);
  return Eigen::VectorXd::Constant(1, std::clamp(u / torque_limit, -1.0, 1.0));
}

ContinuousPolicy LimitCycleTracker::as_policy() const {
  auto shared = std::make_shared<const LimitCycleTracker>(*this);
  return [shared](const Eigen::VectorXd& obs) { return shared->act(obs); };
}

LimitCycleTracker make_tracking_expert(const CompassModel& model, const TrackingGains& gains,
                                       double torque_limit, double sample_period) {
  if (!(torque_limit > 0)) throw InputError("tracking expert: torque_limit must be positive");
  if (!(sample_period > 0)) throw InputError("tracking expert: sample_period must be positive");
  const CompassParams& p = model.params();
  const CompassIntegration in = limit_cycle_integration();
  std::vector<double> stance, swing, slope;
  CompassState x = model.limit_cycle().fixed_point;
  const auto add = [&](const CompassState& s) {
    if (!(s[2] > 0)) throw SolverError("tracking expert: the stance leg stops on the cycle");
    if (!stance.empty() && !(s[0] > stance.back())) return;
    stance.push_back(s[0]);
    swing.push_back(s[1]);
    slope.push_back(s[3] / s[2]);
  };
  for (int i = 0; i < 100000; ++i) {
    add(x);
    const SwingOutcome o = simulate_swing(p, in, x, 0.0, sample_period, true);
    if (o.strikes > 0) break;
    x = o.state;
  }
  if (stance.size() < 4) throw SolverError("tracking expert: too few samples of the cycle");
  LimitCycleTracker t;
  t.stance_min = stance.front();
  t.stance_max = stance.back();
  t.gains = gains;
  t.torque_limit = torque_limit;
  t.curve = std::make_shared<const detail::ConstraintCurve>(
      detail::ConstraintCurve{boost::math::interpolators::cubic_hermite<std::vector<double>>(
          std::move(stance), std::move(swing), std::move(slope))});
  return t;
}

}  // namespace ilgap::walkers
