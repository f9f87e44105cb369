#pragma once
// Planar MuJoCo walkers (Hopper, Walker2d) with the rules of the Gym v4 tasks
// (docs/walkers.md lists every difference). The model is immutable and shared
// by threads; each thread simulates in its own WalkerEnv, which owns one mjData.
// The task rules below are pure functions (task.cpp, no MuJoCo); WalkerModel,
// WalkerEnv and MujocoWalker need MuJoCo (target ilgap_mujoco_walkers).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "ilgap/walkers/environment.hpp"

struct mjModel_;
struct mjData_;

namespace ilgap::walkers {

enum class Task { hopper, walker2d };

std::string_view task_name(Task task);
// "hopper" or "walker2d"; throws InputError otherwise.
Task parse_task(std::string_view name);
// walker_data_dir()/<task>.xml (instances/walkers in the source tree).
std::filesystem::path default_model_path(Task task);

// Dimensions and health limits of a task (Gym v4 Hopper / Walker2d).
struct TaskSpec {
  int nq = 0, nv = 0, obs_dim = 0, act_dim = 0;
  double z_min = 0, z_max = 0;  // healthy iff z_min < z < z_max
  double angle_limit = 0;       // healthy iff |angle| < angle_limit
  double state_limit = 0;       // Hopper: |qpos[2:], qvel| < state_limit (0 = no check)
};
const TaskSpec& task_spec(Task task);

// Options of one environment; the defaults are the standard task.
struct EnvOptions {
  int frame_skip = 4;
  int max_steps = 1000;
  double reset_noise = 5e-3;        // U(-c, c) added to qpos and qvel at reset
  double action_noise_sigma = 0.0;  // i.i.d. N(0, sigma^2) per action dimension
  // One N(0, sigma^2) draw per step added to every action dimension, as the
  // released code's noise wrapper does (np.random.normal with no size).
  bool scalar_action_noise = false;
  double init_velocity_sigma = 0.0;  // extra N(0, sigma^2) on every qvel at reset
  double healthy_reward = 1.0;
  double ctrl_cost_weight = 1e-3;
  double forward_reward_weight = 1.0;
};
// The paper's noisy variant: sigma = 0.1 (Hopper) or 0.5 (Walker2d).
double paper_action_noise(Task task);

// Gym v4 rules as pure functions of a state, so they can be checked on
// hand-set states. qpos = (x, z, angle, joints...), qvel likewise.
bool is_healthy(Task task, std::span<const double> qpos, std::span<const double> qvel);
// forward_weight * (x_after - x_before) / dt + healthy_reward - ctrl_weight * |a|^2.
double step_reward(double x_before, double x_after, double dt, std::span<const double> action,
                   const EnvOptions& options);
// qpos without x, then qvel clipped to [-10, 10].
Eigen::VectorXd make_observation(Task task, std::span<const double> qpos,
                                 std::span<const double> qvel);

struct ModelDeleter {
  void operator()(mjModel_* model) const;
};
struct DataDeleter {
  void operator()(mjData_* data) const;
};

// An MJCF model loaded once and checked against the task's dimensions.
class WalkerModel {
 public:
  WalkerModel(Task task, const std::filesystem::path& mjcf);
  explicit WalkerModel(Task task) : WalkerModel(task, default_model_path(task)) {}

  Task task() const { return task_; }
  const TaskSpec& spec() const { return task_spec(task_); }
  int obs_dim() const { return spec().obs_dim; }
  int act_dim() const { return spec().act_dim; }
  double timestep() const;
  const mjModel_* raw() const { return model_.get(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  Task task_;
  std::filesystem::path path_;
  std::unique_ptr<mjModel_, ModelDeleter> model_;
};

// One simulation workspace (one mjData) on a shared model.
// terminated = unhealthy after the step; truncated = reached max_steps while healthy.
class WalkerEnv : public Environment {
 public:
  WalkerEnv(const WalkerModel& model, EnvOptions options);

  // Gym reset: init state + U(-c, c) noise (+ the velocity shift if enabled).
  Eigen::VectorXd reset(Rng& rng) override;
  // Applies clip(action + noise, -1, 1) for frame_skip physics steps.
  StepResult step(const Eigen::VectorXd& action, Rng& rng) override;
  // Sets the state exactly (tests, diagnostics) and recomputes derived quantities.
  void set_state(std::span<const double> qpos, std::span<const double> qvel);

  Eigen::VectorXd observation() const override;
  std::span<const double> qpos() const;
  std::span<const double> qvel() const;
  double dt() const { return dt_; }
  int steps() const { return steps_; }
  const EnvOptions& options() const { return options_; }
  const WalkerModel& model() const { return *model_; }

 private:
  const WalkerModel* model_;
  EnvOptions options_;
  std::unique_ptr<mjData_, DataDeleter> data_;
  double dt_ = 0;
  int steps_ = 0;
};

// A MuJoCo task variant as an EnvironmentFactory: the shared model (which must
// outlive it) and one set of options.
class MujocoWalker : public EnvironmentFactory {
 public:
  MujocoWalker(const WalkerModel& model, EnvOptions options) : model_(&model), options_(options) {}
  std::unique_ptr<Environment> make() const override;
  int obs_dim() const override { return model_->obs_dim(); }
  int act_dim() const override { return model_->act_dim(); }
  int max_steps() const override { return options_.max_steps; }
  const WalkerModel& model() const { return *model_; }
  const EnvOptions& options() const { return options_; }

 private:
  const WalkerModel* model_;
  EnvOptions options_;
};

// Steps per second of WalkerEnv::step against the bare mj_step x frame_skip it
// wraps, on the same trajectories: the same constant action from the same
// reset states (a new episode when the walker falls), resets outside the timed
// region, the two loops alternating in blocks so that drift in the machine's
// speed falls on both alike.
struct StepTiming {
  double env_steps_per_second = 0, raw_steps_per_second = 0;
};
StepTiming time_env_step(const WalkerModel& model, int steps, std::uint64_t seed);

}  // namespace ilgap::walkers
