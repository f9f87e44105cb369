#pragma once
// Deterministic linear policy on normalised observations,
// pi(s) = clip(W (s - mean) / std, -1, 1): the experts of the walker tasks.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ilgap/walkers/mujoco_env.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

struct LinearPolicy {
  Eigen::VectorXd mean, stddev;  // observation normalisation
  Eigen::MatrixXd weights;       // act_dim x obs_dim

  static LinearPolicy zeros(int obs_dim, int act_dim);
  Eigen::VectorXd act(const Eigen::VectorXd& obs) const;
  // A copyable callable sharing this policy's parameters (read-only).
  ContinuousPolicy as_policy() const;
};

// Weight file: {"format": "ilgap-linear-policy-1", "task", "mean", "std",
// "weights" (row-major, act_dim rows), "metadata"}.
nlohmann::json to_json(const LinearPolicy& policy, Task task, const nlohmann::json& metadata);
LinearPolicy linear_policy_from_json(const nlohmann::json& j, Task task);
LinearPolicy read_linear_policy(const std::filesystem::path& path, Task task);
// walker_data_dir()/experts/<task>.json (instances/walkers/experts in the source tree).
std::filesystem::path default_expert_path(Task task);

}  // namespace ilgap::walkers
