// ilgap merge --out DIR SHARD_DIR...: joins the shards of a tabular, linear or
// walker sweep run as a job array (--shard i/K) into what one process would
// have written; the shards' sweep.json says which kind they are.
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/linear_sweep.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/sweep_merge.hpp"
#include "ilgap/walker_commands.hpp"
#include "validators.hpp"

namespace ilgap::cli {

void add_merge_command(CLI::App& app) {
  struct Options {
    std::vector<std::filesystem::path> shards;
    std::filesystem::path out;
    int threads = 1;
  };
  auto o = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "merge",
      "Join the K shard directories of a sweep (ilgap sweep, ilgap linear sweep or ilgap walker "
      "experiment with --shard i/K) into one directory with the trials.csv a single process "
      "writes, byte for byte, and its summaries; refuses shards of different configurations, "
      "missing or repeated shards and incomplete ones");
  command->add_option("shards", o->shards, "The shard directories, in any order")->required();
  command->add_option("--out,-o", o->out, "Output directory (not one of the shards)")->required();
  command
      ->add_option("--threads,-j", o->threads,
                   "Threads of a walker grid's summary (its experts' returns; results do not "
                   "depend on it)")
      ->default_val(std::max(1u, std::thread::hardware_concurrency()))
      ->check(thread_count);
  command->callback([o] {
    const std::string kind = stamp_kind(read_stamp(o->shards.front()));
    MergeReport report;
    if (kind == "sweep")
      report = merge_shards(o->shards, o->out);
    else if (kind == "linear")
      report = merge_linear_shards(o->shards, o->out);
    else if (kind == "walker")
      report = merge_walker_shards(o->shards, o->out, o->threads);
    else
      throw InputError(fmt::format("{}: kind '{}' is not sweep, linear or walker",
                                   (o->shards.front() / "sweep.json").string(), kind));
    std::cout << read_text_file(o->out / "summary.md");
    std::cerr << fmt::format("ilgap merge {}: {} trials from {} shards; results in {}\n",
                             report.name, report.trials, report.shards.size(), o->out.string())
              << format_balance(report);
  });
}

}  // namespace ilgap::cli
