#pragma once
// The walkers' experimental setup, shared by the experiments and the `ilgap
// walker` commands: the task variants, Table datasplit's |D1|, BC's class, and
// a variant's model, environments and expert built once (MuJoCo or compass).

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/compass_env.hpp"
#include "ilgap/walkers/compass_expert.hpp"
#include "ilgap/walkers/compass_instance.hpp"
#include "ilgap/walkers/mujoco_env.hpp"

namespace ilgap {

// InputError unless standard, noisy or shifted.
void check_variant(std::string_view name);

// The standard task, the paper's i.i.d. action noise, and the initial-velocity
// shift (learner only; demonstrations start from the standard reset).
struct Variant {
  std::string name = "standard";
  double shift_sigma = 0.1;
  bool scalar_noise = false;  // noisy: one draw on every action dimension (EnvOptions)
  walkers::EnvOptions expert_env(walkers::Task task) const;
  walkers::EnvOptions learner_env(walkers::Task task) const;
};

// Table datasplit: |D1| = 4, 10, 16 for N = 6, 12, 18 (noisy Walker2d: 5, 10, 14).
int default_d1(int n, walkers::Task task, std::string_view variant);

// features: linear or fourier (InputError otherwise).
walkers::FeatureKind parse_bc_features(std::string_view features);
std::string_view bc_features_name(walkers::FeatureKind features);
walkers::BcConfig bc_config(std::string_view features, int n_fourier, double ridge);
// learner: ridge or mlp (InputError otherwise).
walkers::BcLearner parse_bc_learner(std::string_view learner);
std::string_view bc_learner_name(walkers::BcLearner learner);
// BC's configuration as the result files record it (the MLP's fields only for mlp).
nlohmann::json bc_config_json(const walkers::BcConfig& bc);

// One MuJoCo task variant: its model, the demonstrations' and the learner's
// environments (which point into the model) and the expert.
struct MujocoVariant {
  Variant variant;
  std::unique_ptr<const walkers::WalkerModel> model;
  std::unique_ptr<const walkers::MujocoWalker> expert_env, learner_env;
  walkers::ContinuousPolicy expert;
};
// expert_file empty: the shipped expert of the task.
MujocoVariant make_mujoco_variant(walkers::Task task, const Variant& variant, int max_steps = 1000,
                                  const std::filesystem::path& expert_file = {});

// The compass walker's instance, model, environments and expert for a variant
// (the variant's noise levels come from the instance file).
struct CompassVariant {
  walkers::CompassInstance instance;
  std::unique_ptr<const walkers::CompassModel> model;
  std::unique_ptr<const walkers::CompassWalker> expert_env, learner_env;
  walkers::LimitCycleTracker expert;
};
// instance_file empty: instances/walkers/compass.json.
CompassVariant make_compass_variant(const std::filesystem::path& instance_file,
                                    std::string_view variant);

}  // namespace ilgap
