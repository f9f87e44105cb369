// ilgap instance NAME ...: builds one of the paper's instances and writes its JSON.
#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"
#include "validators.hpp"

namespace ilgap::cli {

void add_instance_command(CLI::App& app) {
  struct Options {
    std::string name, out;
    InstanceParameters parameters;
    int successors = 0;
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand("instance", "Build a named instance and write it as JSON");
  std::string names;
  for (const auto& name : instance_names()) names += (names.empty() ? "" : ", ") + name;
  command->add_option("name", options->name, "Instance: " + names)->required();
  command
      ->add_option("--n", options->parameters.n,
                   "Number of expert trajectories N the instance is built for")
      ->default_val(100)
      ->check(integer_in(1, std::numeric_limits<int>::max()));
  command->add_option("--horizon,-H", options->parameters.horizon, "Horizon H")
      ->default_val(20)
      ->check(integer_in(1, std::numeric_limits<int>::max()));
  command
      ->add_option("--states,-S", options->parameters.states,
                   "States S (0: the instance's default)")
      ->default_val(0)
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  command
      ->add_option("--actions,-A", options->parameters.actions,
                   "Actions A (0: the instance's default)")
      ->default_val(0)
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  command->add_option("--seed", options->parameters.seed, "Seed of the instance's random parts")
      ->default_val(0)
      ->check(seed);
  command
      ->add_option("--successors", options->successors,
                   "random: next states per (s, a), 0 for dense")
      ->default_val(0)
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  command->add_option("--out,-o", options->out, "Output JSON file")->required();
  command->callback([options] {
    write_instance(build_mdp(make_instance(options->name, options->parameters, options->successors)),
                   options->out);
  });
}

}  // namespace ilgap::cli
