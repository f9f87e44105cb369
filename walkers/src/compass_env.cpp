#include "ilgap/walkers/compass_env.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

void validate(const CompassOptions& o) {
  const auto check = [](bool ok, const char* field, double value) {
    if (!ok)
      throw InputError(std::string("compass walker: ") + field + " out of range, got " +
                       std::to_string(value));
  };
  check(o.control_period > 0 && o.control_period <= 1, "control_period", o.control_period);
  check(o.max_steps >= 1, "max_steps", o.max_steps);
  check(o.torque_limit >= 0 && std::isfinite(o.torque_limit), "torque_limit", o.torque_limit);
  check(o.ctrl_cost_weight >= 0 && std::isfinite(o.ctrl_cost_weight), "ctrl_cost_weight",
        o.ctrl_cost_weight);
  check(o.reset_noise >= 0 && o.reset_noise < 0.2, "reset_noise", o.reset_noise);
  check(o.action_noise_sigma >= 0 && std::isfinite(o.action_noise_sigma), "action_noise_sigma",
        o.action_noise_sigma);
  check(o.init_velocity_sigma >= 0 && std::isfinite(o.init_velocity_sigma), "init_velocity_sigma",
        o.init_velocity_sigma);
  check(o.min_hip_height > 0 && o.min_hip_height < 1, "min_hip_height", o.min_hip_height);
  check(o.max_step_time > 0 && std::isfinite(o.max_step_time), "max_step_time", o.max_step_time);
}

namespace {

// Iterates the passive step map from a post-impact state near the
// Goswami-Thuilot-Espiau gait, then polishes by Newton.
LimitCycle passive_cycle(const CompassParams& p) {
  const CompassIntegration in = limit_cycle_integration();
  Eigen::Vector3d z(0.25, 1.0, -0.2);
  for (int i = 0; i < 40; ++i) {
    const StepMap f = step_map(p, in, z);
    if (!f.ok) throw SolverError("compass walker: no passive gait for these parameters");
    z = f.next;
  }
  return find_limit_cycle(p, in, section_state(p, z));
}

}  // namespace

CompassModel::CompassModel(const CompassParams& params, const CompassIntegration& integration)
    : params_(params), integration_(integration) {
  validate(params_);
  cycle_ = passive_cycle(params_);
}

CompassEnv::CompassEnv(const CompassModel& model, CompassOptions options)
    : model_(&model), options_(options) {
  validate(options_);
}

Eigen::VectorXd CompassEnv::reset(Rng& rng) {
  state_ = model_->limit_cycle().fixed_point;
  const double c = options_.reset_noise;
  for (double& v : state_) v += c * (2 * uniform01(rng) - 1);
  if (options_.init_velocity_sigma > 0) {
    std::normal_distribution<double> shift(0.0, options_.init_velocity_sigma);
    state_[2] += shift(rng);
    state_[3] += shift(rng);
  }
  since_strike_ = 0;
  steps_ = strikes_ = 0;
  distance_ = 0;
  return observation();
}

StepResult CompassEnv::step(const Eigen::VectorXd& action, Rng& rng) {
  double a = action[0];
  if (options_.action_noise_sigma > 0) {
    std::normal_distribution<double> noise(0.0, options_.action_noise_sigma);
    a += noise(rng);
  }
  a = std::clamp(a, -1.0, 1.0);
  const CompassParams& p = model_->params();
  const SwingOutcome swing = simulate_swing(p, model_->integration(), state_,
                                            a * options_.torque_limit, options_.control_period);
  state_ = swing.state;
  strikes_ += swing.strikes;
  since_strike_ =
      swing.strikes > 0 ? swing.elapsed - swing.last_strike_time : since_strike_ + swing.elapsed;
  distance_ += swing.progress;
  ++steps_;
  StepResult result;
  result.reward = swing.progress - options_.ctrl_cost_weight * a * a;
  result.terminated = swing.scuffed ||
                      hip_height(p, state_) < options_.min_hip_height * p.length() ||
                      since_strike_ > options_.max_step_time;
  result.truncated = !result.terminated && steps_ >= options_.max_steps;
  return result;
}

Eigen::VectorXd CompassEnv::observation() const {
  return Eigen::Vector4d(state_[0], state_[1], state_[2], state_[3]);
}

void CompassEnv::set_state(const CompassState& x) {
  state_ = x;
  since_strike_ = 0;
}

CompassWalker::CompassWalker(const CompassModel& model, CompassOptions options)
    : model_(&model), options_(options) {
  validate(options_);
}

std::unique_ptr<Environment> CompassWalker::make() const {
  return std::make_unique<CompassEnv>(*model_, options_);
}

}  // namespace ilgap::walkers
