#include "walker_setup.hpp"

#include <algorithm>

#include "ilgap/errors.hpp"

namespace ilgap::cli {

namespace w = ilgap::walkers;

w::EnvOptions Variant::expert_env(w::Task task) const {
  w::EnvOptions o;
  if (name == "noisy") o.action_noise_sigma = w::paper_action_noise(task);
  return o;
}

w::EnvOptions Variant::learner_env(w::Task task) const {
  w::EnvOptions o = expert_env(task);
  if (name == "shifted") o.init_velocity_sigma = shift_sigma;
  return o;
}

void check_variant(const std::string& name) {
  if (name != "standard" && name != "noisy" && name != "shifted")
    throw InputError("unknown variant '" + name + "' (standard, noisy, shifted)");
}

int default_d1(int n, w::Task task, const std::string& variant) {
  if (task == w::Task::walker2d && variant == "noisy") return n <= 6 ? 5 : n <= 12 ? 10 : 14;
  return std::max(1, n - 2);
}

w::BcConfig bc_config(const std::string& features, int n_fourier, double ridge) {
  w::BcConfig c;
  if (features == "linear") c.features = w::FeatureKind::linear;
  else if (features == "fourier") c.features = w::FeatureKind::fourier;
  else throw InputError("unknown features '" + features + "' (linear, fourier)");
  c.n_fourier = n_fourier;
  c.ridge = ridge;
  return c;
}

}  // namespace ilgap::cli
