#include "ilgap/walkers/compass_integrator.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

namespace {

namespace odeint = boost::numeric::odeint;

// A strike whose foot height at the root is below this is the gate opening
// with the foot in the ground, not a touchdown (m; far above the root's error).
constexpr double kOnGround = 1e-9;

double strike_event(const CompassParams& p, const CompassIntegration& in, const CompassState& x) {
  return std::max(swing_foot_height(p, x), in.min_interleg - (x[0] - x[1]));
}

}  // namespace

SwingOutcome simulate_swing(const CompassParams& p, const CompassIntegration& in,
                            const CompassState& x, double torque, double duration,
                            bool stop_at_strike) {
  using Stepper = odeint::runge_kutta_dopri5<CompassState>;
  auto stepper = odeint::make_dense_output(in.absolute_tolerance, in.relative_tolerance, Stepper());
  const auto system = [&](const CompassState& s, CompassState& ds, double) {
    ds = swing_derivative(p, s, torque);
  };
  SwingOutcome out;
  double foot = 0;  // stance foot along the slope, relative to the start
  const double l = p.length();
  const double hip_start = l * std::sin(x[0] - p.slope);
  CompassState state = x;
  stepper.initialize(state, 0.0, std::min(in.initial_step, duration));
  double t = 0;
  while (t < duration) {
    const CompassState before = stepper.current_state();
    const double t0 = stepper.current_time();
    stepper.do_step(system);
    const double t1 = std::min(stepper.current_time(), duration);
    CompassState after;
    stepper.calc_state(t1, after);
    const double e0 = strike_event(p, in, before), e1 = strike_event(p, in, after);
    if (e0 > 0 && e1 <= 0) {
      const auto event_at = [&](double time) {
        CompassState s;
        stepper.calc_state(time, s);
        return strike_event(p, in, s);
      };
      std::uintmax_t iterations = 200;
      const auto bracket = boost::math::tools::toms748_solve(
          event_at, t0, t1, e0, e1,
          [&](double lo, double hi) { return hi - lo <= in.strike_time_tolerance; }, iterations);
      // The root's right end has e <= 0: the foot is on (not above) the ground.
      const double t_strike = bracket.second;
      CompassState pre;
      stepper.calc_state(t_strike, pre);
      if (swing_foot_height(p, pre) < -kOnGround) {
        out.scuffed = true;
        state = pre;
        t = t_strike;
        break;
      }
      foot += step_length(p, pre);
      state = impact_map(p, pre);
      ++out.strikes;
      out.last_strike_time = t_strike;
      t = t_strike;
      if (stop_at_strike) break;
      if (t < duration) stepper.initialize(state, t, std::min(in.initial_step, duration - t));
      continue;
    }
    state = after;
    t = t1;
  }
  out.state = state;
  out.elapsed = t;
  out.progress = foot + l * std::sin(state[0] - p.slope) - hip_start;
  for (const double v : state)
    if (!std::isfinite(v)) throw SolverError("compass walker: non-finite state in the swing phase");
  return out;
}

}  // namespace ilgap::walkers
