// ilgap sweep PRESET|CONFIG.json --out DIR: the rate sweeps (the main job),
// whole, as one shard (--shard i/K), or across the ranks of an MPI job.
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/sweep_merge.hpp"
#include "sweep_ranks.hpp"
#include "validators.hpp"

namespace ilgap::cli {

void add_sweep_command(CLI::App& app) {
  struct Options {
    std::string config, shard;
    SweepRunOptions run;
    int trials = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  std::string presets;
  try {
    for (const auto& name : preset_names(preset_dir()))
      presets += (presets.empty() ? "" : ", ") + name;
  } catch (const InputError&) {
    presets = "none: data directory not found";  // the help still prints; a run says why
  }
  auto* command = app.add_subcommand(
      "sweep",
      "Run a rate sweep: every (instance, H, N, trial) of a grid, every estimator on the same "
      "dataset; writes trials.csv, summary.json and summary.md. Under mpirun each rank runs one "
      "shard into DIR/shards/ and rank 0 merges them into DIR");
  command->add_option("config", o->config, "Preset (" + presets + ") or a sweep JSON file")
      ->required();
  command->add_option("--out,-o", o->run.out, "Output directory")->required();
  command
      ->add_option("--seeds,--trials", o->trials,
                   "Trials per cell (overrides the configuration's `trials`)")
      ->check(positive);
  auto* threads = command
                      ->add_option("--threads,-j", o->run.threads,
                                   "Worker threads (results do not depend on it; under mpirun: the "
                                   "node's cores shared among its ranks)")
                      ->default_val(std::max(1u, std::thread::hardware_concurrency()))
                      ->check(thread_count);
  command->add_option("--shard", o->shard,
                      "Run only shard i of K (0-based, \"i/K\"): a cost-balanced share of the "
                      "trials, for job arrays; `ilgap merge` joins the K directories");
  command->add_flag("--resume", o->run.resume,
                    "Continue an interrupted sweep (or shard) in --out (skips trials already "
                    "written)");
  command->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  command->callback([o, threads] {
    install_stop_handlers();
    SweepConfig config = load_sweep_config(o->config, preset_dir());
    if (o->trials > 0) {
      config.trials = o->trials;
      config.document["trials"] = o->trials;
    }
    o->run.progress = !o->quiet;
    if (!o->shard.empty()) {
      o->run.shard = parse_shard(o->shard, "--shard");
      const SweepReport report = run_sweep(config, o->run);
      std::cerr << fmt::format(
          "ilgap sweep {} shard {}: {} trials ({} resumed) in {:.1f} s, {:.1f} s busy; results in "
          "{}; join the shards with `ilgap merge --out DIR SHARD_DIR...`\n",
          config.name, o->shard, report.trials, report.trials_resumed, report.seconds,
          report.busy_seconds, o->run.out.string());
      return;
    }
    RankedRun ranked{o->run.out, o->run.resume, std::nullopt, o->run.progress,
                     [&](const Shard& shard, const std::filesystem::path& dir, int shard_threads,
                         bool progress) {
                       SweepRunOptions run = o->run;
                       run.shard = shard;
                       run.out = dir;
                       run.threads = shard_threads;
                       run.progress = progress;
                       run_sweep(config, run);
                     },
                     merge_shards};
    if (threads->count() > 0) ranked.threads = o->run.threads;
    if (const RanksOutcome ranks = run_if_launched(ranked); ranks.launched) {
      if (!ranks.report) return;  // not rank 0: rank 0 reports
      std::cout << read_text_file(o->run.out / "summary.md");
      std::cerr << format_ranks_report("ilgap sweep " + config.name, *ranks.report, o->run.out);
      return;
    }
    const SweepReport report = run_sweep(config, o->run);
    std::cout << read_text_file(o->run.out / "summary.md");
    std::cerr << fmt::format("ilgap sweep {}: {} trials ({} resumed) in {:.1f} s; results in {}\n",
                             config.name, report.trials, report.trials_resumed, report.seconds,
                             o->run.out.string());
  });
}

}  // namespace ilgap::cli
