// ilgap walker: the continuous-control half (docs/walkers.md). Subcommands
// train-expert, eval, demos, replay, bc-returns and bench; every result file
// carries the command's configuration and seed.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/walkers/ars.hpp"
#include "ilgap/walkers/env.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "ilgap/walkers/rollout.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

namespace {

using nlohmann::json;
namespace w = ilgap::walkers;

}  // namespace

void walker_write_json(const json& j, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError("cannot write " + path);
    out << j.dump(1) << '\n';
  }
  std::filesystem::rename(tmp, p);
}

void add_walker_command(CLI::App& app) {
  auto* walker = app.add_subcommand(
      "walker", "MuJoCo Hopper/Walker2d and the compass gait: ARS experts, demonstrations, BC "
                "ensembles, membership oracles and the replay estimate (docs/walkers.md, docs/compass.md)");
  walker->require_subcommand(1);
  add_walker_replay_commands(*walker);
  add_walker_compass_commands(*walker);
  add_walker_experiment_command(*walker);

  // --- train-expert -------------------------------------------------------
  {
    struct Options {
      std::string env = "hopper", out, log;
      w::ArsConfig ars;
      int final_episodes = 50;
    };
    auto o = std::make_shared<Options>();
    auto* c = walker->add_subcommand(
        "train-expert", "Train a linear expert with ARS V2-t and write its weight file");
    c->add_option("--env", o->env, "hopper or walker2d")->default_val("hopper");
    c->add_option("--out,-o", o->out, "Weight file (JSON)")->required();
    c->add_option("--log", o->log, "Optional CSV of the training evaluations");
    c->add_option("--seed", o->ars.seed, "Seed")->default_val(0);
    c->add_option("--iterations", o->ars.iterations, "Maximum ARS iterations")->default_val(1000);
    c->add_option("--directions", o->ars.directions, "N directions per iteration")->default_val(8);
    c->add_option("--top", o->ars.top, "b best directions used")->default_val(4);
    c->add_option("--step-size", o->ars.step_size, "alpha")->default_val(0.02);
    c->add_option("--noise", o->ars.noise, "nu (exploration noise)")->default_val(0.03);
    c->add_option("--shift", o->ars.shift, "Survival-bonus shift per step")->default_val(1.0);
    c->add_option("--eval-every", o->ars.eval_every, "Iterations between evaluations")
        ->default_val(10);
    c->add_option("--eval-episodes", o->ars.eval_episodes, "Episodes per evaluation")
        ->default_val(10);
    c->add_option("--target", o->ars.target_return, "Stop once an evaluation reaches this");
    c->add_option("--max-seconds", o->ars.max_seconds, "Wall-clock budget in seconds");
    c->add_option("--threads", o->ars.threads, "Rollout threads")->default_val(1);
    c->add_option("--final-episodes", o->final_episodes,
                  "Noise-free episodes of the final evaluation")
        ->default_val(50);
    c->callback([o, c] {
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      std::ofstream log;
      if (!o->log.empty()) {
        log.open(o->log);
        log << "iteration,env_steps,seconds,eval_mean,eval_std\n";
      }
      const w::MujocoWalker env(model, w::EnvOptions{});
      const auto result = w::train_ars(env, env, o->ars, [&](const w::ArsLogEntry& e) {
        std::cerr << fmt::format("iter {:5d} steps {:9d} {:7.1f}s return {:8.1f} +- {:6.1f}\n",
                                 e.iteration, e.env_steps, e.seconds, e.eval_mean, e.eval_std);
        if (log) log << fmt::format("{},{},{:.3f},{:.6g},{:.6g}\n", e.iteration, e.env_steps,
                                    e.seconds, e.eval_mean, e.eval_std) << std::flush;
      });
      const auto finals = w::rollout_batch(env, result.best.as_policy(),
                                           o->final_episodes, 0xe7a1ULL, o->ars.threads, false);
      const auto s = w::return_stats(finals);
      const json metadata = {
          {"trainer", "ARS V2-t"},
          {"command", walker_invocation()},
          {"seed", o->ars.seed},
          {"config",
           {{"iterations", o->ars.iterations}, {"directions", o->ars.directions},
            {"top", o->ars.top}, {"step_size", o->ars.step_size}, {"noise", o->ars.noise},
            {"shift", o->ars.shift}, {"eval_every", o->ars.eval_every},
            {"eval_episodes", o->ars.eval_episodes}, {"threads", o->ars.threads}}},
          {"model", model.path().filename().string()},
          {"iterations_run", result.iterations},
          {"env_steps", result.env_steps},
          {"seconds", result.seconds},
          {"best_iteration", result.best_iteration},
          {"best_env_steps", result.best_env_steps},
          {"training_eval_return", result.best_return},
          {"final_eval",
           {{"episodes", o->final_episodes}, {"base_seed", 0xe7a1ULL}, {"mean", s.mean},
            {"std", s.stddev}, {"min", s.min}, {"max", s.max}, {"mean_length", s.mean_length}}}};
      walker_write_json(w::to_json(result.best, task, metadata), o->out);
      std::cout << fmt::format("{}: best iteration {} ({} steps, {:.1f}s); {} episodes: {:.1f} +- {:.1f}\n",
                               w::task_name(task), result.best_iteration, result.best_env_steps,
                               result.seconds, o->final_episodes, s.mean, s.stddev);
      (void)c;
    });
  }
}

}  // namespace ilgap::cli
