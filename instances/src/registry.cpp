// Name-based access to the instances (the CLI's `ilgap instance <name>`).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ilgap/errors.hpp"
#include "ilgap/instances.hpp"

namespace ilgap {

const std::vector<std::string>& instance_names() {
  static const std::vector<std::string> names{
      "mm-lower-bound", "bc-lower-bound", "re-lower-bound", "mixture", "fig2", "fig3", "random"};
  return names;
}

InstanceSpec make_instance(const std::string& name, const InstanceParameters& p, int successors) {
  if (name == "mm-lower-bound") return mm_lower_bound(p);
  if (name == "bc-lower-bound") return bc_lower_bound(p);
  if (name == "re-lower-bound") return re_lower_bound(p);
  if (name == "mixture") return mixture(p);
  if (name == "fig2") return fig2(p);
  if (name == "fig3") return fig3(p);
  if (name == "random") return random_instance(p, successors);
  throw InputError(fmt::format("instance: name = \"{}\" is unknown; known instances: {}", name,
                               fmt::join(instance_names(), ", ")));
}

}  // namespace ilgap
