// ilgap walker compass cycle / eval / experiment: the compass-gait walker
// (docs/compass.md) and its rate experiment preset (docs/walkers.md).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/walker_experiment.hpp"
#include "ilgap/walkers/compass_instance.hpp"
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

void add_common(CLI::App* c, CompassCommon& o) {
  c->add_option("--instance", o.instance, "Compass instance file (default: instances/walkers/compass.json)");
  c->add_option("--variant", o.variant, "standard, noisy (action noise) or shifted (learner's initial velocity)")
      ->default_val("noisy");
  c->add_option("--seed", o.seed, "Base seed")->default_val(0);
  c->add_option("--threads", o.threads, "Threads")->default_val(1);
}

// The walker's model and its demonstration / learner environments for a variant.
struct CompassSetup {
  w::CompassInstance instance;
  std::unique_ptr<w::CompassModel> model;
  std::unique_ptr<w::CompassWalker> expert_env, learner_env;
  w::LimitCycleTracker expert;
};

CompassSetup make_setup(const CompassCommon& o) {
  if (o.variant != "standard" && o.variant != "noisy" && o.variant != "shifted")
    throw InputError("unknown variant '" + o.variant + "' (standard, noisy, shifted)");
  CompassSetup s;
  s.instance = w::read_compass_instance(o.instance.empty() ? w::default_compass_path()
                                                           : std::filesystem::path(o.instance));
  s.model = std::make_unique<w::CompassModel>(s.instance.params, s.instance.integration);
  w::CompassOptions demo = s.instance.options;
  if (o.variant == "noisy") demo.action_noise_sigma = s.instance.noisy_sigma;
  w::CompassOptions learner = demo;
  if (o.variant == "shifted") learner.init_velocity_sigma = s.instance.shift_sigma;
  s.expert_env = std::make_unique<w::CompassWalker>(*s.model, demo);
  s.learner_env = std::make_unique<w::CompassWalker>(*s.model, learner);
  s.expert = w::make_tracking_expert(*s.model, s.instance.gains, demo.torque_limit);
  return s;
}

json cycle_json(const w::LimitCycle& c) {
  json eig = json::array();
  for (const auto& l : c.eigenvalues) eig.push_back({{"re", l.real()}, {"im", l.imag()}, {"abs", std::abs(l)}});
  return {{"fixed_point", {{"theta_st", c.fixed_point[0]}, {"theta_sw", c.fixed_point[1]},
                           {"omega_st", c.fixed_point[2]}, {"omega_sw", c.fixed_point[3]}}},
          {"period", c.period},
          {"step_length", c.step_length},
          {"speed", c.step_length / c.period},
          {"newton_iterations", c.newton_iterations},
          {"residual", c.residual},
          {"eigenvalues", eig}};
}

struct ExperimentOptions : CompassCommon {
  std::string preset = "compass", out_dir, format = "png", rule = "average", phase_oracle = "max",
              bc_features;
  std::vector<int> ns;
  int seeds = 0, phase_n = 0, rounds = -1, ars_iterations = 0;
  double step_size = 0;
  bool no_plot = false, no_game = false;
};

// Presets: `compass` is the full experiment, `quick` a seconds-long check.
w::BcConfig compass_bc(const std::string& features) {
  w::BcConfig bc;
  if (features == "linear") bc.features = w::FeatureKind::linear;
  else if (features != "fourier") throw InputError("unknown --bc-features '" + features + "' (linear, fourier)");
  bc.n_fourier = 64;
  bc.ridge = 1e-5;  // actions are O(0.3); 1e-3 over-regularises (docs/compass.md)
  return bc;
}

}  // namespace

void add_walker_compass_commands(CLI::App& walker) {
  auto* compass = walker.add_subcommand(
      "compass", "The compass-gait walker (Boost.Odeint): limit cycle, expert, rate experiment (docs/compass.md)");
  compass->require_subcommand(1);
  // --- cycle ------------------------------------------------------------------
  {
    auto o = std::make_shared<CompassCommon>();
    auto* c = compass->add_subcommand("cycle", "The passive limit cycle: fixed point, period, step-map eigenvalues (JSON)");
    c->add_option("--instance", o->instance, "Compass instance file");
    c->callback([o] {
      const auto instance = w::read_compass_instance(
          o->instance.empty() ? w::default_compass_path() : std::filesystem::path(o->instance));
      const w::CompassModel model(instance.params, instance.integration);
      std::cout << cycle_json(model.limit_cycle()).dump(1) << '\n';
    });
  }
  // --- eval -------------------------------------------------------------------
  {
    auto o = std::make_shared<CompassCommon>();
    auto episodes = std::make_shared<int>(100);
    auto policy = std::make_shared<std::string>("expert");
    auto* c = compass->add_subcommand("eval", "Return and falls of the expert or the passive walker (JSON)");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Episodes")->default_val(100)->check(CLI::PositiveNumber);
    c->add_option("--policy", *policy, "expert or passive")->default_val("expert");
    c->callback([o, episodes, policy] {
      const CompassSetup s = make_setup(*o);
      if (*policy != "expert" && *policy != "passive")
        throw InputError("unknown policy '" + *policy + "' (expert, passive)");
      const w::Policy pi = *policy == "expert"
                               ? s.expert.as_policy()
                               : w::Policy([](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); });
      const auto eps = w::rollout_batch(*s.learner_env, pi, *episodes, o->seed, o->threads, false);
      const auto st = w::return_stats(eps);
      int falls = 0;
      for (const auto& e : eps) falls += e.terminated;
      std::cout << json{{"command", walker_invocation()}, {"variant", o->variant}, {"policy", *policy},
                        {"episodes", *episodes}, {"seed", o->seed},
                        {"return", {{"mean", st.mean}, {"std", st.stddev}, {"min", st.min},
                                    {"max", st.max}, {"mean_length", st.mean_length}}},
                        {"falls", falls}}
                       .dump(1)
                << '\n';
    });
  }
  // --- experiment -------------------------------------------------------------
  {
    auto o = std::make_shared<ExperimentOptions>();
    auto* c = compass->add_subcommand(
        "experiment",
        "Return gaps of BC, MM and RE (each oracle; the moment-matching game) and the replay "
        "estimate's value error over N and seeds, fitted trends, learning curves, phase portrait. "
        "Writes trials.csv, curves.csv, summary.json, summary.md, phase.csv, phase-portrait.png, "
        "learning-curves.png");
    add_common(c, *o);
    c->add_option("--preset", o->preset, "compass (N = 2,4,8,16 x 100 seeds, standard variant, linear BC, MM and RE games) or quick")->default_val("compass");
    c->add_option("--out-dir", o->out_dir, "Output directory")->required();
    c->add_option("--ns", o->ns, "Override the preset's N values")->delimiter(',');
    c->add_option("--seeds", o->seeds, "Override the preset's number of seeds");
    c->add_option("--rule", o->rule, "Prefix rule: product or average")->default_val("average");
    c->add_option("--phase-n", o->phase_n, "N of the phase portrait (default: the second N)");
    c->add_option("--phase-oracle", o->phase_oracle, "Oracle colouring the phase portrait")->default_val("max");
    c->add_option("--format", o->format, "png, svg or pdf")->default_val("png");
    c->add_flag("--no-plot", o->no_plot, "Skip the figure (no gnuplot needed)");
    c->add_option("--bc-features", o->bc_features, "BC's (and the games' policy) class: linear or fourier (default: the preset's)");
    c->add_option("--rounds", o->rounds, "Override the games' number of rounds");
    c->add_option("--ars-iterations", o->ars_iterations, "Override the policy player's ARS iterations per round");
    c->add_option("--step-size", o->step_size, "Override the policy player's ARS step size");
    c->add_flag("--no-game", o->no_game, "Skip the MM and RE games (BC and the value estimates only)");
    c->callback([o, c] {
      WalkerExperiment e;
      std::string variant, features;
      w::GameConfig game;
      if (o->preset == "compass") {
        e.ns = {2, 4, 8, 16};
        e.seeds = 100;
        variant = "standard";
        features = "linear";
        // The linear class on the noise-free task: BC's gap shrinks with N
        // and comes from falls the game's constant feature sees (docs/compass.md).
        game.rounds = 10;
        game.step_size = 0.03;
      } else if (o->preset == "quick") {
        e.ns = {4, 8};
        e.seeds = 4;
        e.n_rep = 5;
        e.eval_episodes = 4;
        e.truth_episodes = 40;
        e.bootstrap = 100;
        variant = "noisy";
        features = "fourier";
        game.rounds = 2;
        game.directions = 2;
        game.top = 1;
        game.rollouts = 3;
        game.n_features = 16;
      } else {
        throw InputError("unknown preset '" + o->preset + "' (compass, quick)");
      }
      if (c->count("--variant") > 0) variant = o->variant;
      if (!o->bc_features.empty()) features = o->bc_features;
      o->variant = variant;
      const CompassSetup s = make_setup(*o);
      if (!o->ns.empty()) e.ns = o->ns;
      if (o->seeds > 0) e.seeds = o->seeds;
      if (o->rounds >= 0) game.rounds = o->rounds;
      if (o->ars_iterations > 0) game.ars_iterations = o->ars_iterations;
      if (o->step_size > 0) game.step_size = o->step_size;
      if (!o->no_game) e.game = game;
      e.expert_env = s.expert_env.get();
      e.learner_env = s.learner_env.get();
      e.expert = s.expert.as_policy();
      e.oracles = s.instance.oracles;
      e.rule = w::parse_prefix_rule(o->rule);
      e.bc = compass_bc(features);
      e.base_seed = o->seed;
      e.threads = o->threads;
      const ImageFormat format = parse_image_format(o->format);
      const w::OracleKind phase_oracle = w::parse_oracle(o->phase_oracle);
      const int phase_n = o->phase_n > 0 ? o->phase_n : e.ns[std::min<std::size_t>(1, e.ns.size() - 1)];
      const auto result = run_walker_experiment(e);
      json config = {{"command", walker_invocation()},
                     {"preset", o->preset},
                     {"instance", o->instance.empty() ? w::default_compass_path().string() : o->instance},
                     {"variant", o->variant},
                     {"seed", o->seed},
                     {"threads", o->threads},
                     {"ns", e.ns},
                     {"seeds", e.seeds},
                     {"split", e.split},
                     {"ensemble", e.ensemble},
                     {"n_rep", e.n_rep},
                     {"eval_episodes", e.eval_episodes},
                     {"truth_episodes", e.truth_episodes},
                     {"rule", w::prefix_rule_name(e.rule)},
                     {"bc", {{"features", features}, {"n_fourier", e.bc.n_fourier}, {"ridge", e.bc.ridge}}},
                     {"limit_cycle", cycle_json(s.model->limit_cycle())}};
      if (e.game)
        config["game"] = {{"rounds", game.rounds}, {"ars_iterations", game.ars_iterations},
                          {"directions", game.directions}, {"top", game.top},
                          {"step_size", game.step_size}, {"noise", game.noise},
                          {"discriminator_step", game.discriminator_step},
                          {"optimistic", game.optimistic}, {"n_features", game.n_features},
                          {"rollouts", game.rollouts}};
      for (const auto kind : w::kAllOracles)
        config["oracles"][std::string(w::oracle_name(kind))] = {
            {"mu", e.oracles[static_cast<std::size_t>(kind)].mu},
            {"beta", e.oracles[static_cast<std::size_t>(kind)].beta}};
      const std::filesystem::path out(o->out_dir);
      write_walker_results(e, result, config, out);
      write_phase_csv(phase_data(e, phase_n, 0, phase_oracle), out / "phase.csv");
      if (!o->no_plot)
        plot_phase_portrait(out / "phase.csv", out, format,
                            fmt::format("Compass walker ({} variant), N = {}, seed 0, oracle M_{{{}}}",
                                        o->variant, phase_n, w::oracle_name(phase_oracle)),
                            walker_invocation());
      if (!o->no_plot && e.game)
        plot_learning_curves(out / "curves.csv", e.ns.front(), out, format,
                             fmt::format("Compass walker ({} variant, {} BC): MM and RE games", o->variant, features),
                             walker_invocation());
      std::cout << fmt::format("compass experiment: {} seeds x {} N in {:.1f} s -> {}\n", e.seeds,
                               e.ns.size(), result.seconds, out.string());
    });
  }
}

}  // namespace ilgap::cli
