#pragma once
// An expert's weight file, whichever learner trained it: a linear ARS policy
// (ilgap-linear-policy-1, linear_policy.hpp) or a SAC actor (ilgap-mlp-1 with
// outputs (mu, log sigma), sac.hpp), which acts as tanh(mu(s)). The file's
// "format" decides; the dimensions must be the task's.

#include <filesystem>

#include "ilgap/walkers/mujoco_env.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap::walkers {

ContinuousPolicy read_expert_policy(const std::filesystem::path& path, Task task);

}  // namespace ilgap::walkers
