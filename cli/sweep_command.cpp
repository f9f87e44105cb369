// ilgap sweep PRESET|CONFIG.json --out DIR: the rate sweeps (the main job).
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "validators.hpp"
#include "ilgap/io.hpp"
#include "ilgap/sweep.hpp"

namespace ilgap::cli {

void add_sweep_command(CLI::App& app) {
  struct Options {
    std::string config;
    SweepRunOptions run;
    int trials = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  const std::filesystem::path preset_dir = ILGAP_PRESET_DIR;
  std::string presets;
  for (const auto& name : preset_names(preset_dir)) presets += (presets.empty() ? "" : ", ") + name;
  auto* command = app.add_subcommand(
      "sweep",
      "Run a rate sweep: every (instance, H, N, trial) of a grid, every estimator on the same "
      "dataset; writes trials.csv, summary.json and summary.md");
  command->add_option("config", o->config, "Preset (" + presets + ") or a sweep JSON file")
      ->required();
  command->add_option("--out,-o", o->run.out, "Output directory")->required();
  command->add_option("--seeds,--trials", o->trials,
                      "Trials per cell (overrides the configuration's `trials`)")
      ->check(positive);
  command->add_option("--threads,-j", o->run.threads, "Worker threads (results do not depend on it)")
      ->default_val(std::max(1u, std::thread::hardware_concurrency()))
      ->check(positive);
  command->add_flag("--resume", o->run.resume,
                    "Continue an interrupted sweep in --out (skips trials already written)");
  command->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  command->callback([o, preset_dir] {
    SweepConfig config = load_sweep_config(o->config, preset_dir);
    if (o->trials > 0) {
      config.trials = o->trials;
      config.document["trials"] = o->trials;
    }
    o->run.progress = !o->quiet;
    const SweepReport report = run_sweep(config, o->run);
    std::cout << read_text_file(o->run.out / "summary.md");
    std::cerr << fmt::format("ilgap sweep {}: {} trials ({} resumed) in {:.1f} s; results in {}\n",
                             config.name, report.trials, report.trials_resumed, report.seconds,
                             o->run.out.string());
  });
}

}  // namespace ilgap::cli
