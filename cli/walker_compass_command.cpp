// ilgap walker compass cycle / eval / experiment: the compass-gait walker
// (docs/compass.md) and its rate experiment, whose presets are
// benches/sweeps/compass/*.json (docs/walkers.md).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/walker_commands.hpp"
#include "ilgap/walkers/compass_instance.hpp"
#include "validators.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

namespace {

using nlohmann::json;
namespace w = ilgap::walkers;

struct CompassCommon {
  std::string instance, variant = "noisy";
  std::uint64_t seed = 0;
  int threads = 1;
};

void add_instance(CLI::App* c, CompassCommon& o) {
  c->add_option("--instance", o.instance,
                "Compass instance file (default: instances/walkers/compass.json)");
}

void add_common(CLI::App* c, CompassCommon& o) {
  add_instance(c, o);
  c->add_option("--variant", o.variant,
                "standard, noisy (action noise) or shifted (learner's initial velocity)")
      ->default_val("noisy");
  c->add_option("--seed", o.seed, "Base seed")->default_val(0)->check(seed);
  c->add_option("--threads", o.threads, "Threads")->default_val(1)->check(thread_count);
}

}  // namespace

void add_walker_compass_commands(CLI::App& walker) {
  auto* compass = walker.add_subcommand("compass",
                                        "The compass-gait walker (Boost.Odeint): limit cycle, "
                                        "expert, rate experiment (docs/compass.md)");
  compass->require_subcommand(1);
  // --- cycle ------------------------------------------------------------------
  {
    auto o = std::make_shared<CompassCommon>();
    auto* c = compass->add_subcommand(
        "cycle", "The passive limit cycle: fixed point, period, step-map eigenvalues (JSON)");
    add_instance(c, *o);
    c->callback([o] {
      const auto instance = w::read_compass_instance(
          o->instance.empty() ? w::default_compass_path() : std::filesystem::path(o->instance));
      const w::CompassModel model(instance.params, instance.integration);
      std::cout << limit_cycle_json(model.limit_cycle()).dump(1) << '\n';
    });
  }
  // --- eval -------------------------------------------------------------------
  {
    auto o = std::make_shared<CompassCommon>();
    auto episodes = std::make_shared<int>(100);
    auto policy = std::make_shared<std::string>("expert");
    auto* c = compass->add_subcommand(
        "eval", "Return and falls of the expert or the passive walker (JSON)");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Episodes")->default_val(100)->check(positive);
    c->add_option("--policy", *policy, "expert or passive")->default_val("expert");
    c->callback([o, episodes, policy] {
      const CompassVariant s = make_compass_variant(o->instance, o->variant);
      if (*policy != "expert" && *policy != "passive")
        throw InputError("unknown policy '" + *policy + "' (expert, passive)");
      const w::ContinuousPolicy pi = *policy == "expert"
                                         ? s.expert.as_policy()
                                         : w::ContinuousPolicy([](const Eigen::VectorXd&) {
                                             return Eigen::VectorXd::Zero(1);
                                           });
      const PolicyEvaluation e =
          evaluate_policy(*s.learner_env, pi, *episodes, o->seed, o->threads);
      std::cout << json{{"command", walker_invocation()},
                        {"variant", o->variant},
                        {"policy", *policy},
                        {"episodes", *episodes},
                        {"seed", o->seed},
                        {"return", return_stats_json(e.stats)},
                        {"falls", e.falls}}
                       .dump(1)
                << '\n';
    });
  }
  // --- experiment -------------------------------------------------------------
  {
    struct Options : CompassCommon {
      std::string preset = "compass", out_dir, format = "png", rule = "average",
                  phase_oracle = "max";
      PresetOverrides overrides;
      int phase_n = 0;
      bool no_plot = false, no_game = false;
    };
    auto o = std::make_shared<Options>();
    auto* c = compass->add_subcommand(
        "experiment",
        "Return gaps of BC, MM and RE (each oracle; the moment-matching game) and the replay "
        "estimate's value error over N and seeds, fitted trends, learning curves, phase portrait. "
        "Writes trials.csv, curves.csv, summary.json, summary.md, phase.csv, phase-portrait.png, "
        "learning-curves.png");
    add_common(c, *o);
    auto& ov = o->overrides;
    c->add_option(
         "--preset", o->preset,
         "compass (N = 2,4,8,16 x 100 seeds, standard variant, linear BC, MM and RE games), quick, "
         "scratch and scratch-paper (the games from scratch on the noisy variant; docs/compass.md), "
         "or a JSON file (benches/sweeps/compass)")
        ->default_val("compass");
    c->add_option("--out-dir", o->out_dir, "Output directory")->required();
    c->add_option("--ns", ov.ns, "Override the preset's N values")->delimiter(',');
    c->add_option("--seeds", ov.seeds, "Override the preset's number of seeds")->check(positive);
    c->add_option("--rule", o->rule, "Prefix rule: product or average")->default_val("average");
    c->add_option("--phase-n", o->phase_n, "N of the phase portrait (default: the second N)")
        ->check(positive);
    c->add_option("--phase-oracle", o->phase_oracle, "Oracle colouring the phase portrait")
        ->default_val("max");
    c->add_option("--format", o->format, "png, svg or pdf")->default_val("png");
    c->add_flag("--no-plot", o->no_plot, "Skip the figure (no gnuplot needed)");
    c->add_option("--bc-features", ov.bc_features,
                  "BC's (and the games' policy) class: linear or fourier (default: the preset's)");
    c->add_option("--rounds", ov.rounds, "Override the games' number of rounds")
        ->check(non_negative);
    c->add_option("--ars-iterations", ov.ars_iterations,
                  "Override the policy player's ARS iterations per round")
        ->check(positive);
    c->add_option("--step-size", ov.step_size, "Override the policy player's ARS step size")
        ->check(positive);
    c->add_option("--start", ov.start,
                  "The games' policy player starts from scratch or bc (default: the preset's)")
        ->check(CLI::IsMember({"scratch", "bc"}));
    c->add_option("--output", ov.output,
                  "The games' returned iterate: auto, final or min_ipm (default: the preset's)")
        ->check(CLI::IsMember({"auto", "final", "min_ipm"}));
    c->add_flag("--no-game", o->no_game,
                "Skip the MM and RE games (BC and the value estimates only)");
    c->callback([o, c] {
      CompassExperimentOptions e;
      e.preset = load_compass_preset(o->preset, walker_preset_dir("compass"));
      if (c->count("--variant") > 0) o->overrides.variant = o->variant;
      apply_overrides(e.preset, o->overrides);
      e.preset_name = o->preset;
      e.instance = o->instance;
      e.rule = w::parse_prefix_rule(o->rule);
      e.games = !o->no_game;
      e.phase_n = o->phase_n;
      e.phase_oracle = w::parse_oracle(o->phase_oracle);
      e.seed = o->seed;
      e.threads = o->threads;
      e.command = walker_invocation();
      e.out_dir = o->out_dir;
      const ImageFormat format = parse_image_format(o->format);
      const CompassExperimentReport report = run_compass_experiment(e);
      const std::filesystem::path out(o->out_dir);
      const std::string& variant = e.preset.variant;
      if (!o->no_plot)
        plot_phase_portrait(
            out / "phase.csv", out, format,
            fmt::format("Compass walker ({} variant), N = {}, seed 0, oracle M_{{{}}}", variant,
                        report.phase_n, w::oracle_name(e.phase_oracle)),
            walker_invocation());
      if (!o->no_plot && e.games)
        plot_learning_curves(out / "curves.csv", e.preset.ns.front(), out, format,
                             fmt::format("Compass walker ({} variant, {} BC): MM and RE games",
                                         variant, bc_features_name(e.preset.bc.features)),
                             walker_invocation());
      std::cout << fmt::format("compass experiment: {} seeds x {} N in {:.1f} s -> {}\n",
                               e.preset.seeds, e.preset.ns.size(), report.seconds, out.string());
    });
  }
}

}  // namespace ilgap::cli
