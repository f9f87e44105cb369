// ilgap walker experiment PRESET --out-dir DIR: BC, MM and RE (each oracle)
// on the MuJoCo walkers over environments, variants, N and seeds — the
// paper's Figures res and moreres (docs/walkers.md). Resumable, and
// bit-identical for any thread count.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/walker_grid.hpp"
#include "ilgap/walkers/env.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "walker_commands.hpp"
#include "walker_setup.hpp"

namespace ilgap::cli {

namespace {

using nlohmann::json;
namespace w = ilgap::walkers;

// What a preset fixes; the command line may override the grid and the budget.
struct Preset {
  std::vector<std::string> envs, variants;
  std::vector<int> ns;
  int seeds = 5, max_steps = 1000, ensemble = 5, n_rep = 20, eval_episodes = 10, truth_episodes = 50;
  w::BcConfig bc;
  w::GameConfig game;
};

// paper: the paper's grid on a CPU budget (docs/walkers.md says what the
// budget buys); quick: seconds, for tests.
Preset make_preset(const std::string& name) {
  Preset p;
  if (name == "paper") {
    p.envs = {"hopper", "walker2d"};
    p.variants = {"standard", "noisy", "shifted"};
    p.ns = {6, 12, 18};
    p.bc = bc_config("fourier", 256, 1e-3);
    p.game.rounds = 6;
    p.game.ars_iterations = 1;
    p.game.directions = 4;
    p.game.top = 2;
    p.game.rollouts = 4;
  } else if (name == "quick") {
    p.envs = {"hopper"};
    p.variants = {"standard"};
    p.ns = {4};
    p.seeds = 2;
    p.max_steps = 40;
    p.ensemble = 2;
    p.n_rep = 2;
    p.eval_episodes = 2;
    p.truth_episodes = 4;
    p.bc = bc_config("fourier", 16, 1e-3);
    p.game.rounds = 1;
    p.game.ars_iterations = 1;
    p.game.directions = 1;
    p.game.top = 1;
    p.game.rollouts = 2;
    p.game.n_features = 8;
  } else {
    throw InputError("unknown walker experiment preset '" + name + "' (paper, quick)");
  }
  return p;
}

struct Options {
  std::string preset, out_dir, format = "png";
  std::vector<std::string> envs, variants;
  std::vector<int> ns;
  int seeds = 0, rounds = -1, rollouts = 0, threads = 1;
  double shift_sigma = 0.1;
  std::uint64_t seed = 0;
  bool resume = false, no_plot = false, quiet = false;
};

// The models, environments and experts every cell points into.
struct Setup {
  std::vector<std::unique_ptr<w::WalkerModel>> models;
  std::vector<std::unique_ptr<w::MujocoWalker>> envs;
  std::vector<std::unique_ptr<w::LinearPolicy>> experts;
  std::vector<WalkerGridCell> cells;
};

std::unique_ptr<Setup> make_setup(const Preset& p, const Options& o) {
  auto s = std::make_unique<Setup>();
  for (const auto& env : p.envs) {
    const w::Task task = w::parse_task(env);
    s->models.push_back(std::make_unique<w::WalkerModel>(task));
    s->experts.push_back(std::make_unique<w::LinearPolicy>(w::read_linear_policy(w::default_expert_path(task), task)));
    for (const auto& name : p.variants) {
      check_variant(name);
      const Variant variant{name, o.shift_sigma};
      w::EnvOptions expert_options = variant.expert_env(task), learner_options = variant.learner_env(task);
      expert_options.max_steps = learner_options.max_steps = p.max_steps;
      s->envs.push_back(std::make_unique<w::MujocoWalker>(*s->models.back(), expert_options));
      s->envs.push_back(std::make_unique<w::MujocoWalker>(*s->models.back(), learner_options));
      WalkerGridCell cell{env, name, {}};
      WalkerExperiment& e = cell.experiment;
      e.expert_env = s->envs[s->envs.size() - 2].get();
      e.learner_env = s->envs.back().get();
      e.expert = s->experts.back()->as_policy();
      for (const auto kind : w::kAllOracles) e.oracles[static_cast<std::size_t>(kind)] = w::paper_oracle_params(task, kind);
      e.bc = p.bc;
      e.ensemble = p.ensemble;
      e.n_rep = p.n_rep;
      e.eval_episodes = p.eval_episodes;
      e.truth_episodes = p.truth_episodes;
      e.ns = p.ns;
      for (const int n : p.ns) {
        if (n < 2) throw InputError(fmt::format("--ns: N = {} (need N >= 2 to split D into D1 and D2)", n));
        e.d1_sizes[n] = std::min(default_d1(n, task, name), n - 1);
      }
      e.seeds = p.seeds;
      e.base_seed = o.seed;
      e.game = p.game;
      s->cells.push_back(std::move(cell));
    }
  }
  return s;
}

json config_document(const Preset& p, const Options& o, const Setup& s) {
  const auto& g = p.game;
  json d1 = json::object();
  for (const auto& cell : s.cells)
    for (const auto& [n, n1] : cell.experiment.d1_sizes) d1[cell.env + "/" + cell.variant][std::to_string(n)] = n1;
  json oracles = json::object();
  for (const auto& cell : s.cells)
    for (const auto kind : w::kAllOracles) {
      const auto& params = cell.experiment.oracles[static_cast<std::size_t>(kind)];
      oracles[cell.env][std::string(w::oracle_name(kind))] = {{"mu", params.mu}, {"beta", params.beta}};
    }
  return {{"kind", "walker-experiment"},
          {"preset", o.preset},
          {"envs", p.envs},
          {"variants", p.variants},
          {"shift_sigma", o.shift_sigma},
          {"ns", p.ns},
          {"d1", d1},
          {"seeds", p.seeds},
          {"seed", o.seed},
          {"horizon", p.max_steps},
          {"ensemble", p.ensemble},
          {"n_rep", p.n_rep},
          {"eval_episodes", p.eval_episodes},
          {"truth_episodes", p.truth_episodes},
          {"rule", "average"},
          {"bc", {{"features", p.bc.features == w::FeatureKind::linear ? "linear" : "fourier"},
                  {"n_fourier", p.bc.n_fourier}, {"ridge", p.bc.ridge}}},
          {"oracles", oracles},
          {"game", {{"rounds", g.rounds}, {"ars_iterations", g.ars_iterations}, {"directions", g.directions},
                    {"top", g.top}, {"step_size", g.step_size}, {"noise", g.noise},
                    {"discriminator_step", g.discriminator_step}, {"optimistic", g.optimistic},
                    {"n_features", g.n_features}, {"rollouts", g.rollouts}}}};
}

}  // namespace

void add_walker_experiment_command(CLI::App& walker) {
  auto o = std::make_shared<Options>();
  auto* c = walker.add_subcommand(
      "experiment",
      "BC, MM and RE (M_EXP, M_RND, M_VAR, M_MAX) on Hopper and Walker2d over variants, N and "
      "seeds: the paper's Figures res and moreres. Writes trials.csv, curves.csv, timings.csv, "
      "summary.json, summary.md and the figures; resumable with --resume");
  c->add_option("preset", o->preset,
                "paper (Hopper, Walker2d x standard, noisy, shifted x N = 6, 12, 18 x 5 seeds) or quick")
      ->required();
  c->add_option("--out-dir,--out", o->out_dir, "Output directory (must not hold a run unless --resume)")->required();
  c->add_flag("--resume", o->resume, "Continue an interrupted run in --out-dir (same configuration)");
  c->add_option("--threads", o->threads, "Worker threads (results do not depend on it)")
      ->default_val(1)->check(CLI::PositiveNumber);
  c->add_option("--envs", o->envs, "Override the preset's environments (hopper, walker2d)")->delimiter(',');
  c->add_option("--variants", o->variants, "Override the preset's variants (standard, noisy, shifted)")->delimiter(',');
  c->add_option("--ns", o->ns, "Override the preset's N values")->delimiter(',');
  c->add_option("--seeds", o->seeds, "Override the preset's number of seeds")->check(CLI::PositiveNumber);
  c->add_option("--rounds", o->rounds, "Override the games' number of rounds")->check(CLI::NonNegativeNumber);
  c->add_option("--rollouts", o->rollouts, "Override the games' measurement rollouts per round")
      ->check(CLI::PositiveNumber);
  c->add_option("--shift-sigma", o->shift_sigma, "Initial-velocity shift of the shifted variant")->default_val(0.1);
  c->add_option("--seed", o->seed, "Base seed")->default_val(0);
  c->add_option("--format", o->format, "Figure format: png, svg or pdf")->default_val("png");
  c->add_flag("--no-plot", o->no_plot, "Skip the figures (no gnuplot needed)");
  c->add_flag("--quiet", o->quiet, "No progress line");
  c->callback([o] {
    Preset p = make_preset(o->preset);
    if (!o->envs.empty()) p.envs = o->envs;
    if (!o->variants.empty()) p.variants = o->variants;
    if (!o->ns.empty()) p.ns = o->ns;
    if (o->seeds > 0) p.seeds = o->seeds;
    if (o->rounds >= 0) p.game.rounds = o->rounds;
    if (o->rollouts > 0) p.game.rollouts = o->rollouts;
    const ImageFormat format = parse_image_format(o->format);
    const auto setup = make_setup(p, *o);
    const json config = config_document(p, *o, *setup);
    const std::filesystem::path out(o->out_dir);
    const WalkerGridReport report =
        run_walker_grid(setup->cells, config, {out, o->resume, o->threads, !o->quiet});
    if (!o->no_plot) {
      PlotOptions plot;
      plot.results = out;
      plot.out = out / "figures";
      plot.format = format;
      plot.command = walker_invocation();
      plot_figures(plot);
    }
    std::cout << fmt::format("walker experiment {}: {} trials ({} resumed) in {:.1f} s wall, {:.1f} s CPU -> {}\n",
                             o->preset, report.trials, report.resumed, report.seconds, report.cpu_seconds,
                             out.string());
  });
}

}  // namespace ilgap::cli
