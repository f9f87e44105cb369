// ilgap walker experiment PRESET --out-dir DIR: BC, MM and RE (each oracle)
// on the MuJoCo walkers over environments, variants, N and seeds — the
// paper's Figures res and moreres (docs/walkers.md). The presets are
// benches/sweeps/walkers/*.json. Resumable, and bit-identical for any thread
// count.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/plots.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/walker_commands.hpp"
#include "ilgap/walker_statistics.hpp"
#include "validators.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

void add_walker_experiment_command(CLI::App& walker) {
  struct Options {
    std::string preset, out_dir, format = "png";
    PresetOverrides overrides;
    int threads = 1;
    double shift_sigma = 0.1;
    std::uint64_t seed = 0;
    bool resume = false, summary_only = false, no_plot = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = walker.add_subcommand(
      "experiment",
      "BC, MM and RE (M_EXP, M_RND, M_VAR, M_MAX) on Hopper and Walker2d over variants, N and "
      "seeds: the paper's Figures res and moreres. Writes trials.csv, curves.csv, timings.csv, "
      "summary.json, summary.md and the figures; resumable with --resume");
  c->add_option(
       "preset", o->preset,
       "paper (Hopper, Walker2d x standard, noisy, shifted x N = 6, 12, 18 x 5 seeds), quick, "
       "or a JSON file (benches/sweeps/walkers)")
      ->required();
  c->add_option("--out-dir,--out", o->out_dir,
                "Output directory (must not hold a run unless --resume)")
      ->required();
  c->add_flag("--resume", o->resume,
              "Continue an interrupted run in --out-dir (same configuration)");
  c->add_flag("--summary-only", o->summary_only,
              "Only recompute summary.json, summary.md (and the figures) from the trials in "
              "--out-dir (same configuration); runs no trial");
  c->add_option("--threads", o->threads, "Worker threads (results do not depend on it)")
      ->default_val(1)
      ->check(thread_count);
  auto& ov = o->overrides;
  c->add_option("--envs", ov.envs, "Override the preset's environments (hopper, walker2d)")
      ->delimiter(',');
  c->add_option("--variants", ov.variants,
                "Override the preset's variants (standard, noisy, shifted)")
      ->delimiter(',');
  c->add_option("--ns", ov.ns, "Override the preset's N values")->delimiter(',');
  c->add_option("--seeds", ov.seeds, "Override the preset's number of seeds")->check(positive);
  c->add_option("--rounds", ov.rounds, "Override the games' number of rounds")->check(non_negative);
  c->add_option("--rollouts", ov.rollouts, "Override the games' measurement rollouts per round")
      ->check(positive);
  c->add_option("--start", ov.start,
                "Where the games' policy player starts: scratch (the zero policy, ARS's linear "
                "class) or bc (BC, in BC's class); default: the preset's")
      ->check(CLI::IsMember({"scratch", "bc"}));
  c->add_option("--output", ov.output,
                "The games' returned iterate: final, min_ipm (smallest measured IPM) or auto "
                "(final from scratch, min_ipm from BC); default: the preset's")
      ->check(CLI::IsMember({"auto", "final", "min_ipm"}));
  c->add_option("--re-target", ov.re_target,
                "Every RE game's target: paper (prefix weights, D1/D2 of Table datasplit) or code "
                "(the released code's per-state weights, D1 = 2 trajectories, D2 = D)")
      ->check(CLI::IsMember({"paper", "code"}));
  c->add_option("--bc", ov.bc_learner,
                "BC learner of the BC row, the ensemble and RND: ridge (the preset's default) or "
                "mlp (docs/walkers.md); the games start from ridge BC either way")
      ->check(CLI::IsMember({"ridge", "mlp"}));
  c->add_option("--bc-steps", ov.bc_steps, "Training steps of each MLP (default 100000)")
      ->check(positive);
  c->add_option("--discriminator", ov.discriminator,
                "The games' discriminator: fourier (the ball over Fourier features), saturated "
                "(the same ball with a saturated linear part) or mlp (the paper's network with "
                "a gradient penalty); default: the preset's")
      ->check(CLI::IsMember({"fourier", "saturated", "mlp"}));
  c->add_option("--shift-sigma", o->shift_sigma, "Initial-velocity shift of the shifted variant")
      ->default_val(0.1)
      ->check(non_negative);
  c->add_option("--seed", o->seed, "Base seed")->default_val(0)->check(seed);
  c->add_option("--format", o->format, "Figure format: png, svg or pdf")->default_val("png");
  c->add_flag("--no-plot", o->no_plot, "Skip the figures (no gnuplot needed)");
  c->add_flag("--quiet", o->quiet, "No progress line");
  c->callback([o] {
    install_stop_handlers();
    WalkerPreset preset = load_walker_preset(o->preset, walker_preset_dir("walkers"));
    apply_overrides(preset, o->overrides);
    const ImageFormat format = parse_image_format(o->format);
    const WalkerGridSetup grid = make_walker_grid(preset, o->preset, o->shift_sigma, o->seed);
    const std::filesystem::path out(o->out_dir);
    std::string done = fmt::format("walker experiment {}: summary of {}\n", o->preset, out.string());
    if (o->summary_only) {
      summarise_walker_grid(grid.cells, grid.config, out, o->threads);
    } else {
      const WalkerGridReport report =
          run_walker_grid(grid.cells, grid.config, {out, o->resume, o->threads, !o->quiet});
      done = fmt::format(
          "walker experiment {}: {} trials ({} resumed) in {:.1f} s wall, {:.1f} s CPU -> {}\n",
          o->preset, report.trials, report.resumed, report.seconds, report.cpu_seconds,
          out.string());
    }
    if (!o->no_plot) {
      PlotOptions plot;
      plot.results = out;
      plot.out = out / "figures";
      plot.format = format;
      plot.command = walker_invocation();
      plot_figures(plot);
    }
    std::cout << done;
  });
}

}  // namespace ilgap::cli
