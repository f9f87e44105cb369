#pragma once
// The environment interface shared by every walker (MuJoCo Hopper/Walker2d in
// mujoco_env.hpp, the compass gait in compass_env.hpp). Rollouts, ARS, BC, the
// membership oracles, prefix weights and the replay estimate see walkers only
// through it. An EnvironmentFactory is immutable and shared by threads (the
// model plus the options of one task variant); each thread simulates in its own
// Environment.

#include <Eigen/Core>
#include <memory>

#include "ilgap/rng.hpp"

namespace ilgap::walkers {

struct StepResult {
  double reward = 0;
  bool terminated = false;  // failed (fell) after the step
  bool truncated = false;   // reached the step limit without failing
  bool diverged = false;    // the simulation became unstable (counted as a failure: terminated)
};

// One simulation workspace. Not thread-safe; one per thread.
class Environment {
 public:
  virtual ~Environment() = default;
  // Draws an initial state from rng and returns its observation.
  virtual Eigen::VectorXd reset(Rng& rng) = 0;
  // Applies the action (plus any action noise drawn from rng) for one control step.
  virtual StepResult step(const Eigen::VectorXd& action, Rng& rng) = 0;
  virtual Eigen::VectorXd observation() const = 0;
};

class EnvironmentFactory {
 public:
  virtual ~EnvironmentFactory() = default;
  virtual std::unique_ptr<Environment> make() const = 0;
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  virtual int max_steps() const = 0;  // episode horizon in control steps
};

}  // namespace ilgap::walkers
