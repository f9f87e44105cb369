// ilgap sample: draws N expert trajectories from an instance file.
#include "commands.hpp"
#include "ilgap/dataset.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rng.hpp"
#include "validators.hpp"

namespace ilgap::cli {

void add_sample_command(CLI::App& app) {
  struct Options {
    std::string instance, out;
    int n = 0, trial = 0;
    std::uint64_t seed = 0;
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "sample",
      "Sample N expert trajectories; the stream is trial_seed(seed, stream_key, N, H, trial), the "
      "same one a sweep uses for that trial");
  command->add_option("--instance,-i", options->instance, "Instance JSON file")->required();
  command->add_option("--n", options->n, "Number of trajectories N")->required()->check(positive);
  command->add_option("--seed", options->seed, "Base seed")->default_val(0)->check(seed);
  command->add_option("--trial", options->trial, "Trial index within the seed's streams")
      ->default_val(0)
      ->check(non_negative);
  command->add_option("--out,-o", options->out, "Output CSV file")->required();
  command->callback([options] {
    require_distinct_output(options->out, options->instance);
    const TabularMDP mdp = read_instance(options->instance);
    Rng rng(trial_seed(options->seed, stream_key(mdp), options->n, mdp.horizon(), options->trial));
    write_dataset(sample_dataset(mdp, options->n, rng), options->out);
  });
}

}  // namespace ilgap::cli
