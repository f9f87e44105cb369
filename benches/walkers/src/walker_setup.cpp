#include "ilgap/walker_setup.hpp"

#include <algorithm>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/expert_policy.hpp"
#include "ilgap/walkers/linear_policy.hpp"

namespace ilgap {

namespace w = ilgap::walkers;

void check_variant(std::string_view name) {
  if (name != "standard" && name != "noisy" && name != "shifted")
    throw InputError("unknown variant '" + std::string(name) + "' (standard, noisy, shifted)");
}

w::EnvOptions Variant::expert_env(w::Task task) const {
  w::EnvOptions o;
  if (name == "noisy") {
    o.action_noise_sigma = w::paper_action_noise(task);
    o.scalar_action_noise = scalar_noise;
  }
  return o;
}

w::EnvOptions Variant::learner_env(w::Task task) const {
  w::EnvOptions o = expert_env(task);
  if (name == "shifted") o.init_velocity_sigma = shift_sigma;
  return o;
}

int default_d1(int n, w::Task task, std::string_view variant) {
  if (task == w::Task::walker2d && variant == "noisy") return n <= 6 ? 5 : n <= 12 ? 10 : 14;
  return std::max(1, n - 2);
}

w::FeatureKind parse_bc_features(std::string_view features) {
  if (features == "linear") return w::FeatureKind::linear;
  if (features == "fourier") return w::FeatureKind::fourier;
  throw InputError("unknown features '" + std::string(features) + "' (linear, fourier)");
}

std::string_view bc_features_name(w::FeatureKind features) {
  return features == w::FeatureKind::linear ? "linear" : "fourier";
}

w::BcConfig bc_config(std::string_view features, int n_fourier, double ridge) {
  w::BcConfig c;
  c.features = parse_bc_features(features);
  c.n_fourier = n_fourier;
  c.ridge = ridge;
  return c;
}

w::BcLearner parse_bc_learner(std::string_view learner) {
  if (learner == "ridge") return w::BcLearner::ridge;
  if (learner == "mlp") return w::BcLearner::mlp;
  throw InputError("unknown BC learner '" + std::string(learner) + "' (ridge, mlp)");
}

std::string_view bc_learner_name(w::BcLearner learner) {
  return learner == w::BcLearner::ridge ? "ridge" : "mlp";
}

nlohmann::json bc_config_json(const w::BcConfig& bc) {
  nlohmann::json j = {{"features", bc_features_name(bc.features)},
                      {"n_fourier", bc.n_fourier},
                      {"ridge", bc.ridge}};
  if (bc.learner == w::BcLearner::mlp) {
    j["learner"] = bc_learner_name(bc.learner);
    j["mlp"] = {{"width", bc.mlp.width},
                {"depth", bc.mlp.depth},
                {"steps", bc.mlp.steps},
                {"batch", bc.mlp.batch},
                {"learning_rate", bc.mlp.learning_rate}};
  }
  return j;
}

MujocoVariant make_mujoco_variant(w::Task task, const Variant& variant, int max_steps,
                                  const std::filesystem::path& expert_file) {
  check_variant(variant.name);
  MujocoVariant v;
  v.variant = variant;
  v.model = std::make_unique<const w::WalkerModel>(task);
  w::EnvOptions expert_options = variant.expert_env(task),
                learner_options = variant.learner_env(task);
  expert_options.max_steps = learner_options.max_steps = max_steps;
  v.expert_env = std::make_unique<const w::MujocoWalker>(*v.model, expert_options);
  v.learner_env = std::make_unique<const w::MujocoWalker>(*v.model, learner_options);
  v.expert =
      w::read_expert_policy(expert_file.empty() ? w::default_expert_path(task) : expert_file, task);
  return v;
}

CompassVariant make_compass_variant(const std::filesystem::path& instance_file,
                                    std::string_view variant) {
  check_variant(variant);
  CompassVariant v;
  v.instance =
      w::read_compass_instance(instance_file.empty() ? w::default_compass_path() : instance_file);
  v.model = std::make_unique<const w::CompassModel>(v.instance.params, v.instance.integration);
  w::CompassOptions demo = v.instance.options;
  if (variant == "noisy") demo.action_noise_sigma = v.instance.noisy_sigma;
  w::CompassOptions learner = demo;
  if (variant == "shifted") learner.init_velocity_sigma = v.instance.shift_sigma;
  v.expert_env = std::make_unique<const w::CompassWalker>(*v.model, demo);
  v.learner_env = std::make_unique<const w::CompassWalker>(*v.model, learner);
  v.expert = w::make_tracking_expert(*v.model, v.instance.gains, demo.torque_limit);
  return v;
}

}  // namespace ilgap
