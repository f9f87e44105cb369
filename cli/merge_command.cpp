// ilgap merge --out DIR SHARD_DIR...: joins the shards of a sweep run as a
// job array (ilgap sweep --shard i/K) into what one process would have written.
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/io.hpp"
#include "ilgap/sweep_merge.hpp"

namespace ilgap::cli {

void add_merge_command(CLI::App& app) {
  struct Options {
    std::vector<std::filesystem::path> shards;
    std::filesystem::path out;
  };
  auto o = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "merge",
      "Join the K shard directories of a sweep (ilgap sweep --shard i/K) into one directory "
      "with the trials.csv a single process writes, byte for byte, and its summaries; refuses "
      "shards of different configurations, missing or repeated shards and incomplete ones");
  command->add_option("shards", o->shards, "The shard directories, in any order")->required();
  command->add_option("--out,-o", o->out, "Output directory (not one of the shards)")->required();
  command->callback([o] {
    const MergeReport report = merge_shards(o->shards, o->out);
    std::cout << read_text_file(o->out / "summary.md");
    std::cerr << fmt::format("ilgap merge {}: {} trials from {} shards; results in {}\n",
                             report.config.name, report.trials, report.shards.size(),
                             o->out.string())
              << format_balance(report);
  });
}

}  // namespace ilgap::cli
