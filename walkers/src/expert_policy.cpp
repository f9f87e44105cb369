#include "ilgap/walkers/expert_policy.hpp"

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/nn/mlp_io.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "ilgap/walkers/sac.hpp"

namespace ilgap::walkers {

ContinuousPolicy read_expert_policy(const std::filesystem::path& path, Task task) {
  const nlohmann::json document = read_json_file(path);
  if (document.is_object() && document.value("format", "") == "ilgap-mlp-1") {
    const nn::Mlp<float> actor = nn::mlp_from_json<float>(document, path.string());
    const TaskSpec& spec = task_spec(task);
    const auto& sizes = actor.shape.sizes;
    if (sizes.front() != spec.obs_dim || sizes.back() != 2 * spec.act_dim)
      throw InputError(fmt::format(
          "{}: \"sizes\": a SAC actor for {} needs {} inputs and {} outputs (mu, log sigma), "
          "not {} and {}",
          path.string(), task_name(task), spec.obs_dim, 2 * spec.act_dim, sizes.front(),
          sizes.back()));
    return deterministic_policy(actor);
  }
  try {
    return linear_policy_from_json(document, task).as_policy();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

}  // namespace ilgap::walkers
