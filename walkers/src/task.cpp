// The Gym v4 task rules as pure functions (no MuJoCo calls).
#include "ilgap/walkers/mujoco_env.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"

namespace ilgap::walkers {

namespace {

constexpr std::array<TaskSpec, 2> kSpecs{{
    // Hopper-v4: z > 0.7, |angle| < 0.2, |state| < 100.
    {6, 6, 11, 3, 0.7, HUGE_VAL, 0.2, 100.0},
    // Walker2d-v4: 0.8 < z < 2.0, |angle| < 1.
    {9, 9, 17, 6, 0.8, 2.0, 1.0, 0.0},
}};

}  // namespace

std::string_view task_name(Task task) { return task == Task::hopper ? "hopper" : "walker2d"; }

Task parse_task(std::string_view name) {
  if (name == "hopper") return Task::hopper;
  if (name == "walker2d" || name == "walker") return Task::walker2d;
  throw InputError("unknown walker task '" + std::string(name) + "' (hopper or walker2d)");
}

std::filesystem::path default_model_path(Task task) {
  return walker_data_dir() / (std::string(task_name(task)) + ".xml");
}

const TaskSpec& task_spec(Task task) { return kSpecs[task == Task::hopper ? 0 : 1]; }

double paper_action_noise(Task task) { return task == Task::hopper ? 0.1 : 0.5; }

bool is_healthy(Task task, std::span<const double> qpos, std::span<const double> qvel) {
  const TaskSpec& spec = task_spec(task);
  const double z = qpos[1], angle = qpos[2];
  if (!(spec.z_min < z && z < spec.z_max)) return false;
  if (!(-spec.angle_limit < angle && angle < spec.angle_limit)) return false;
  if (spec.state_limit > 0) {
    const auto inside = [&](double v) { return -spec.state_limit < v && v < spec.state_limit; };
    if (!std::all_of(qpos.begin() + 2, qpos.end(), inside)) return false;
    if (!std::all_of(qvel.begin(), qvel.end(), inside)) return false;
  }
  return true;
}

double step_reward(double x_before, double x_after, double dt, std::span<const double> action,
                   const EnvOptions& options) {
  double squared = 0;
  for (const double a : action) squared += a * a;
  return options.forward_reward_weight * (x_after - x_before) / dt + options.healthy_reward -
         options.ctrl_cost_weight * squared;
}

Eigen::VectorXd make_observation(Task task, std::span<const double> qpos,
                                 std::span<const double> qvel) {
  const TaskSpec& spec = task_spec(task);
  Eigen::VectorXd obs(spec.obs_dim);
  Eigen::Index k = 0;
  for (std::size_t i = 1; i < qpos.size(); ++i) obs[k++] = qpos[i];
  for (const double v : qvel) obs[k++] = std::clamp(v, -10.0, 10.0);
  return obs;
}

}  // namespace ilgap::walkers
