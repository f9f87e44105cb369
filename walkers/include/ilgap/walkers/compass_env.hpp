#pragma once
// The actuated compass gait as a walker environment (environment.hpp): a hip
// torque held for one control period, reward = forward hip progress along the
// slope minus a small torque cost, termination on a fall or a failed step.
// CompassModel (parameters, integration settings and the passive limit cycle,
// computed once) is immutable and shared; each thread steps its own CompassEnv.

#include <filesystem>
#include <memory>

#include "ilgap/walkers/compass_limit_cycle.hpp"
#include "ilgap/walkers/environment.hpp"

namespace ilgap::walkers {

struct CompassOptions {
  double control_period = 0.05;      // s a torque is held (one control step)
  int max_steps = 200;               // horizon H in control steps
  double torque_limit = 5.0;         // N m at |action| = 1
  double ctrl_cost_weight = 1e-3;    // reward -= weight * a^2 (a the applied action)
  double reset_noise = 0.01;         // U(-c, c) on each coordinate of the fixed point
  double action_noise_sigma = 0.0;   // i.i.d. N(0, sigma^2) added to the action
  double init_velocity_sigma = 0.0;  // extra N(0, sigma^2) on both velocities at reset
  double min_hip_height = 0.7;       // fraction of l: a lower hip has fallen
  double max_step_time = 2.0;        // s without a heel strike: the step failed
};
// Throws InputError naming the field if an option is out of range.
void validate(const CompassOptions& options);

class CompassModel {
 public:
  CompassModel(const CompassParams& params, const CompassIntegration& integration);
  const CompassParams& params() const { return params_; }
  const CompassIntegration& integration() const { return integration_; }
  const LimitCycle& limit_cycle() const { return cycle_; }

 private:
  CompassParams params_;
  CompassIntegration integration_;
  LimitCycle cycle_;
};

// Observation: (theta_st, theta_sw, omega_st, omega_sw); action: one number in
// [-1, 1], the hip torque over torque_limit (clipped after the noise).
class CompassEnv : public Environment {
 public:
  CompassEnv(const CompassModel& model, CompassOptions options);
  Eigen::VectorXd reset(Rng& rng) override;
  StepResult step(const Eigen::VectorXd& action, Rng& rng) override;
  Eigen::VectorXd observation() const override;

  void set_state(const CompassState& x);  // tests, diagnostics
  const CompassState& state() const { return state_; }
  int strikes() const { return strikes_; }       // heel strikes since reset
  double distance() const { return distance_; }  // hip progress since reset (m)

 private:
  const CompassModel* model_;
  CompassOptions options_;
  CompassState state_{};
  double since_strike_ = 0;
  int steps_ = 0, strikes_ = 0;
  double distance_ = 0;
};

class CompassWalker : public EnvironmentFactory {
 public:
  CompassWalker(const CompassModel& model, CompassOptions options);
  std::unique_ptr<Environment> make() const override;
  int obs_dim() const override { return 4; }
  int act_dim() const override { return 1; }
  int max_steps() const override { return options_.max_steps; }
  const CompassModel& model() const { return *model_; }
  const CompassOptions& options() const { return options_; }

 private:
  const CompassModel* model_;
  CompassOptions options_;
};

}  // namespace ilgap::walkers
