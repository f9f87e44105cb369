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

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/walker_commands.hpp"
#include "ilgap/walker_statistics.hpp"
#include "sweep_ranks.hpp"
#include "validators.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

void add_walker_experiment_command(CLI::App& walker) {
  struct Options {
    std::string preset, out_dir, format = "png", shard;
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
      "summary.json, summary.md and the figures; resumable with --resume. Under mpirun each "
      "rank runs one shard into DIR/shards/ and rank 0 merges them into DIR");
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
  auto* threads = c->add_option("--threads", o->threads,
                                "Worker threads (results do not depend on it; under mpirun: the "
                                "node's cores shared among its ranks)")
                      ->default_val(1)
                      ->check(thread_count);
  c->add_option("--shard", o->shard,
                "Run only shard i of K (0-based, \"i/K\"): every K-th trial, for job arrays; "
                "`ilgap merge` joins the K directories (a shard draws no figures)");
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
  c->add_option("--policy-player", ov.policy_player,
                "The games' policy player: ars (ARS on a linear policy) or sac (a SAC learner "
                "kept across the rounds; from scratch only); default: the preset's")
      ->check(CLI::IsMember({"ars", "sac"}));
  c->add_option("--demonstrations", ov.demonstrations,
                "fresh (a new D per seed) or fixed (every seed's D is the first N of one pool, as "
                "the paper's runs reuse the first N); default: the preset's")
      ->check(CLI::IsMember({"fresh", "fixed"}));
  c->add_option("--noise-form", ov.noise_form,
                "The noisy variant's action noise: per_dimension (one draw per action dimension) "
                "or scalar (one draw on every dimension, the released code's); default: the "
                "preset's")
      ->check(CLI::IsMember({"per_dimension", "scalar"}));
  c->add_option("--shift-sigma", o->shift_sigma, "Initial-velocity shift of the shifted variant")
      ->default_val(0.1)
      ->check(non_negative);
  c->add_option("--seed", o->seed, "Base seed")->default_val(0)->check(seed);
  c->add_option("--format", o->format, "Figure format: png, svg or pdf")->default_val("png");
  c->add_flag("--no-plot", o->no_plot, "Skip the figures (no gnuplot needed)");
  c->add_flag("--quiet", o->quiet, "No progress line");
  c->callback([o, threads] {
    install_stop_handlers();
    const auto path = resolve_preset(o->preset, walker_preset_dir("walkers"));
    const WalkerGridRecipe recipe{o->preset, read_json_file(path), o->overrides, o->shift_sigma,
                                  o->seed};
    const ImageFormat format = parse_image_format(o->format);
    const WalkerGridSetup grid = make_walker_grid(recipe, path.string());
    const std::filesystem::path out(o->out_dir);
    WalkerGridOptions options{out,       o->resume,    o->threads,
                              !o->quiet, std::nullopt, walker_grid_recipe_json(recipe)};
    const std::string what = "walker experiment " + o->preset;
    if (o->summary_only) {
      if (!o->shard.empty()) throw InputError("--summary-only: a shard has no summary; merge it");
      summarise_walker_grid(grid.cells, grid.config, out, o->threads);
    }
    if (!o->shard.empty()) {
      options.shard = parse_shard(o->shard, "--shard");
      const WalkerGridReport report = run_walker_grid(grid.cells, grid.config, options);
      std::cout << fmt::format(
          "{} shard {}: {} trials ({} resumed) in {:.1f} s wall, {:.1f} s CPU -> {}; join the "
          "shards with `ilgap merge --out DIR SHARD_DIR...`\n",
          what, o->shard, report.trials, report.resumed, report.seconds, report.cpu_seconds,
          out.string());
      return;
    }
    RankedRun ranked{
        out,
        o->resume,
        std::nullopt,
        !o->quiet,
        [&](const Shard& shard, const std::filesystem::path& dir, int shard_threads,
            bool progress) {
          WalkerGridOptions run = options;
          run.out = dir;
          run.threads = shard_threads;
          run.progress = progress;
          run.shard = shard;
          run_walker_grid(grid.cells, grid.config, run);
        },
        [&](const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& merged) {
          return merge_walker_grid(grid.cells, grid.config, dirs, merged, o->threads);
        }};
    if (threads->count() > 0) ranked.threads = o->threads;
    const RanksOutcome ranks = o->summary_only ? RanksOutcome{} : run_if_launched(ranked);
    if (ranks.launched && !ranks.report) return;  // not rank 0: rank 0 reports
    const WalkerGridReport report = ranks.launched || o->summary_only
                                        ? WalkerGridReport{}
                                        : run_walker_grid(grid.cells, grid.config, options);
    if (!o->no_plot) {
      PlotOptions plot;
      plot.results = out;
      plot.out = out / "figures";
      plot.format = format;
      plot.command = walker_invocation();
      plot_figures(plot);
    }
    if (o->summary_only)
      std::cout << fmt::format("{}: summary of {}\n", what, out.string());
    else if (ranks.launched)
      std::cerr << format_ranks_report(what, *ranks.report, out);
    else
      std::cout << fmt::format("{}: {} trials ({} resumed) in {:.1f} s wall, {:.1f} s CPU -> {}\n",
                               what, report.trials, report.resumed, report.seconds,
                               report.cpu_seconds, out.string());
  });
}

}  // namespace ilgap::cli
