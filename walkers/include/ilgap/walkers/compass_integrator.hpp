#pragma once
// Hybrid simulation of the compass gait: the swing ODE integrated by Boost.Odeint's
// dense-output Dormand-Prince 5(4) stepper, heel strike located as a root of the
// swing-foot height on the dense output (TOMS 748), then the impact map.
//
// Foot scuffing: with rigid legs the swing foot passes below the slope near
// mid-stance. As is standard, that is ignored: a heel strike counts only once
// the swing foot is ahead of the stance foot by an inter-leg angle
// theta_st - theta_sw >= min_interleg. The event function
// e(x) = max(h(x), min_interleg - (theta_st - theta_sw)) crossing from > 0 to
// <= 0 is a heel strike if h(x*) = 0 there; if instead the inter-leg gate
// opens with the foot already below the slope, the step has failed (the foot
// is in the ground ahead of the walker).

#include "ilgap/walkers/compass_gait.hpp"

namespace ilgap::walkers {

struct CompassIntegration {
  double absolute_tolerance = 1e-10;  // dopri5 error control
  double relative_tolerance = 1e-10;
  double strike_time_tolerance = 1e-12;  // s: width of the final root bracket
  double min_interleg = 0.1;             // rad: gate against mid-stance scuffing
  double initial_step = 1e-3;            // s: first trial step after (re)initialisation
};

struct SwingOutcome {
  CompassState state{};          // at the end (after the impact map, if a strike ended it)
  double elapsed = 0;            // s integrated
  int strikes = 0;               // heel strikes (impact maps applied)
  double progress = 0;           // displacement of the hip along the slope (m)
  double last_strike_time = -1;  // s from the start, -1 if none
  bool scuffed = false;          // the step failed: foot below the slope when the gate opened
};

// Integrates from x under constant hip torque for `duration` seconds, applying
// the impact map at each heel strike; with stop_at_strike it returns right
// after the first impact instead (the step map).
SwingOutcome simulate_swing(const CompassParams& params, const CompassIntegration& integration,
                            const CompassState& x, double torque, double duration,
                            bool stop_at_strike = false);

}  // namespace ilgap::walkers
