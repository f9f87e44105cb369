// ilgap walker: the continuous-control half (docs/walkers.md). Subcommands
// train-expert, train-sac, eval, demos, replay, bc-returns, bench, experiment and
// compass; every result file carries the command's configuration and seed.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ilgap/nn/mlp_io.hpp"
#include "ilgap/walker_commands.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "validators.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

namespace w = ilgap::walkers;

namespace {

// The training task's action noise, for an expert trained under the noise it will act in.
void add_action_noise_options(CLI::App& c, w::EnvOptions& task) {
  c.add_option("--action-noise", task.action_noise_sigma,
               "Train (and evaluate) under N(0, sigma^2) action noise, e.g. 0.5 for the noisy "
               "Walker2d; default 0, noise-free")
      ->check(non_negative);
  c.add_flag("--scalar-noise", task.scalar_action_noise,
             "One noise draw added to every action dimension (the released code's form), not one "
             "per dimension");
}

// train-sac: a SAC expert (an ilgap-mlp-1 actor file, expert_policy.hpp).
void add_train_sac_command(CLI::App& walker) {
  struct Options {
    std::string env = "hopper", out, log;
    w::SacConfig sac;
    bool constant_rate = false;
    int final_episodes = 50;
    w::EnvOptions task;
  };
  auto o = std::make_shared<Options>();
  o->sac.total_steps = 1000000;
  o->sac.eval_every = 10000;
  auto* c = walker.add_subcommand(
      "train-sac",
      "Train a SAC expert from scratch and write its best evaluated actor (defaults: the "
      "paper's table sacparams)");
  c->add_option("--env", o->env, "hopper or walker2d")->default_val("hopper");
  c->add_option("--out,-o", o->out, "Actor file (ilgap-mlp-1 JSON)")->required();
  c->add_option("--log", o->log, "Optional CSV of the training evaluations");
  c->add_option("--seed", o->sac.seed, "Seed")->default_val(0)->check(seed);
  c->add_option("--steps", o->sac.total_steps, "Environment steps")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--width", o->sac.width, "Hidden units per layer")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--depth", o->sac.depth, "Hidden layers")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--gamma", o->sac.gamma, "Discount")->capture_default_str()->check(fraction);
  c->add_option("--tau", o->sac.tau, "Polyak weight of the target critics")
      ->capture_default_str()
      ->check(fraction);
  c->add_option("--learning-rate", o->sac.learning_rate, "Adam's step (all four optimisers)")
      ->capture_default_str()
      ->check(positive);
  c->add_flag("--constant-rate", o->constant_rate,
              "Keep the learning rate constant (default: decayed linearly to 0)");
  c->add_option("--train-freq", o->sac.train_freq, "Environment steps between update bursts")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--gradient-steps", o->sac.gradient_steps, "Updates per burst")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--batch", o->sac.batch, "Minibatch size")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--learning-starts", o->sac.learning_starts,
                "Uniform random steps before the first update")
      ->capture_default_str()
      ->check(integer_in(0, std::int64_t{1} << 40));
  c->add_option("--eval-every", o->sac.eval_every, "Environment steps between evaluations")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--eval-episodes", o->sac.eval_episodes, "Episodes per evaluation")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--final-episodes", o->final_episodes,
                "Episodes of the best actor's final evaluation (in the training task)")
      ->capture_default_str()
      ->check(positive_integer);
  c->add_option("--threads", o->sac.threads,
                "Threads (the two critics; results do not depend on it)")
      ->default_val(1)
      ->check(thread_count);
  add_action_noise_options(*c, o->task);
  c->callback([o] {
    const w::Task task = w::parse_task(o->env);
    o->sac.linear_schedule = !o->constant_rate;
    std::string log = "env_steps,updates,seconds,eval_return,alpha\n";
    const SacExpertTraining t =
        train_sac_expert(task, o->sac, o->final_episodes, o->task, [&](const w::SacPoint& p) {
          std::cerr << fmt::format("steps {:9d} {:8.1f}s return {:8.1f} alpha {:.4f}\n",
                                   p.env_steps, p.seconds, p.eval_return, p.alpha);
          log += fmt::format("{},{},{:.3f},{:.6g},{:.6g}\n", p.env_steps, p.updates, p.seconds,
                             p.eval_return, p.alpha);
        });
    if (!o->log.empty()) write_walker_output(o->log, log);
    const auto metadata = sac_expert_metadata(t, o->sac, o->final_episodes, walker_invocation());
    write_walker_output(o->out, nn::to_json(t.best, metadata).dump(1) + "\n");
    std::cout << fmt::format(
        "{}: best evaluation at {} steps ({:.1f}); {} episodes: {:.1f} +- {:.1f}\n",
        w::task_name(task), t.best_point.env_steps, t.best_point.eval_return, o->final_episodes,
        t.final_eval.mean, t.final_eval.stddev);
  });
}

}  // namespace

void add_walker_command(CLI::App& app) {
  auto* walker = app.add_subcommand(
      "walker",
      "MuJoCo Hopper/Walker2d and the compass gait: ARS experts, demonstrations, BC "
      "ensembles, membership oracles and the replay estimate (docs/walkers.md, docs/compass.md)");
  walker->require_subcommand(1);
  add_walker_replay_commands(*walker);
  add_walker_compass_commands(*walker);
  add_walker_experiment_command(*walker);

  // --- train-expert -------------------------------------------------------
  struct Options {
    std::string env = "hopper", out, log, init;
    w::ArsConfig ars;
    int final_episodes = 50;
    w::EnvOptions task;
  };
  auto o = std::make_shared<Options>();
  auto* c = walker->add_subcommand("train-expert",
                                   "Train a linear expert with ARS V2-t and write its weight file");
  c->add_option("--env", o->env, "hopper or walker2d")->default_val("hopper");
  c->add_option("--out,-o", o->out, "Weight file (JSON)")->required();
  c->add_option("--log", o->log, "Optional CSV of the training evaluations");
  c->add_option("--seed", o->ars.seed, "Seed")->default_val(0)->check(seed);
  c->add_option("--iterations", o->ars.iterations, "Maximum ARS iterations")
      ->default_val(1000)
      ->check(positive);
  c->add_option("--directions", o->ars.directions, "N directions per iteration")
      ->default_val(8)
      ->check(positive);
  c->add_option("--top", o->ars.top, "b best directions used")->default_val(4)->check(positive);
  c->add_option("--step-size", o->ars.step_size, "alpha")->default_val(0.02)->check(positive);
  c->add_option("--noise", o->ars.noise, "nu (exploration noise)")
      ->default_val(0.03)
      ->check(positive);
  c->add_option("--shift", o->ars.shift, "Survival-bonus shift per step")
      ->default_val(1.0)
      ->check(finite);
  c->add_option("--eval-every", o->ars.eval_every, "Iterations between evaluations")
      ->default_val(10)
      ->check(positive);
  c->add_option("--eval-episodes", o->ars.eval_episodes, "Episodes per evaluation")
      ->default_val(10)
      ->check(non_negative);
  c->add_option("--target", o->ars.target_return, "Stop once an evaluation reaches this")
      ->check(finite);
  c->add_option("--max-seconds", o->ars.max_seconds, "Wall-clock budget in seconds")
      ->check(positive);
  c->add_option("--threads", o->ars.threads, "Rollout threads")
      ->default_val(1)
      ->check(thread_count);
  add_action_noise_options(*c, o->task);
  c->add_option("--init", o->init,
                "Start from this expert (e.g. the standard one, to train it under noise) and keep "
                "its normalisation fixed (ARS V1)")
      ->check(CLI::ExistingFile);
  c->add_option("--final-episodes", o->final_episodes,
                "Episodes of the final evaluation (in the training task)")
      ->default_val(50)
      ->check(positive);
  c->callback([o] {
    const w::Task task = w::parse_task(o->env);
    if (!o->init.empty()) {
      o->ars.initial = w::read_linear_policy(o->init, task);
      o->ars.normalise = false;
    }
    std::string log = "iteration,env_steps,seconds,eval_mean,eval_std\n";
    const ExpertTraining t =
        train_expert(task, o->ars, o->final_episodes, o->task, [&](const w::ArsLogEntry& e) {
          std::cerr << fmt::format("iter {:5d} steps {:9d} {:7.1f}s return {:8.1f} +- {:6.1f}\n",
                                   e.iteration, e.env_steps, e.seconds, e.eval_mean, e.eval_std);
          log += fmt::format("{},{},{:.3f},{:.6g},{:.6g}\n", e.iteration, e.env_steps, e.seconds,
                             e.eval_mean, e.eval_std);
        });
    if (!o->log.empty()) write_walker_output(o->log, log);
    const auto metadata = expert_metadata(t, o->ars, o->final_episodes, walker_invocation());
    write_walker_output(o->out, w::to_json(t.ars.best, task, metadata).dump(1) + "\n");
    std::cout << fmt::format(
        "{}: best iteration {} ({} steps, {:.1f}s); {} episodes: {:.1f} +- {:.1f}\n",
        w::task_name(task), t.ars.best_iteration, t.ars.best_env_steps, t.ars.seconds,
        o->final_episodes, t.final_eval.mean, t.final_eval.stddev);
  });
  add_train_sac_command(*walker);
}

}  // namespace ilgap::cli
