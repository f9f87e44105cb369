// ilgap walker eval / demos / replay / bc-returns / bench (docs/walkers.md):
// options, one call into ilgap/walker_commands.hpp, the outputs.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/walker_commands.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "validators.hpp"
#include "walker_commands.hpp"

namespace ilgap::cli {

namespace {

using nlohmann::json;
namespace w = ilgap::walkers;

// The options every one of these commands has, and BC's.
struct Common {
  std::string env = "hopper", expert, variant = "standard", features = "fourier";
  double shift_sigma = 0.1, ridge = 1e-3;
  int n_fourier = 256, threads = 1;
  std::uint64_t seed = 0;

  MujocoVariant setup(const std::string& name) const {
    return make_mujoco_variant(w::parse_task(env), {name, shift_sigma}, 1000, expert);
  }
  MujocoVariant setup() const { return setup(variant); }
  w::BcConfig bc() const { return bc_config(features, n_fourier, ridge); }
  json to_json() const {
    return {{"command", walker_invocation()}, {"env", env},     {"variant", variant},
            {"shift_sigma", shift_sigma},     {"seed", seed},   {"features", features},
            {"n_fourier", n_fourier},         {"ridge", ridge}, {"threads", threads}};
  }
};

void add_common(CLI::App* c, Common& o) {
  c->add_option("--env", o.env, "hopper or walker2d")->default_val("hopper");
  c->add_option("--expert", o.expert, "Expert weight file (default: the shipped one)");
  c->add_option("--variant", o.variant, "standard, noisy or shifted")->default_val("standard");
  c->add_option("--shift-sigma", o.shift_sigma, "Initial-velocity shift (shifted variant)")
      ->default_val(0.1)
      ->check(non_negative);
  c->add_option("--seed", o.seed, "Seed")->default_val(0)->check(seed);
  c->add_option("--threads", o.threads, "Rollout threads")->default_val(1)->check(thread_count);
}

void add_bc_options(CLI::App* c, Common& o) {
  c->add_option("--features", o.features, "BC features: linear or fourier")->default_val("fourier");
  c->add_option("--n-fourier", o.n_fourier, "Random Fourier features")
      ->default_val(256)
      ->check(positive);
  c->add_option("--ridge", o.ridge, "Ridge lambda")->default_val(1e-3)->check(positive);
}

}  // namespace

void add_walker_replay_commands(CLI::App& walker) {
  // --- eval -----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto episodes = std::make_shared<int>(50);
    auto* c = walker.add_subcommand(
        "eval", "Mean return of the expert over noise-free (or variant) episodes");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Episodes")->default_val(50)->check(positive);
    c->callback([o, episodes] {
      const MujocoVariant setup = o->setup();
      const PolicyEvaluation e =
          evaluate_policy(*setup.learner_env, setup.expert, *episodes, o->seed, o->threads);
      json out = o->to_json();
      out["episodes"] = *episodes;
      out["return"] = return_stats_json(e.stats);
      std::cout << out.dump(1) << '\n';
    });
  }
  // --- demos ----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto n = std::make_shared<int>(0);
    auto out_path = std::make_shared<std::string>();
    auto* c = walker.add_subcommand(
        "demos",
        "Write N expert trajectories as CSV (episode,t,obs_*,act_*,reward) plus <out>.json");
    add_common(c, *o);
    c->add_option("--n", *n, "Trajectories")->required()->check(positive);
    c->add_option("--out,-o", *out_path, "CSV file")->required();
    c->callback([o, n, out_path] {
      const auto eps = expert_demonstrations(o->setup(), *n, o->seed, o->threads);
      write_walker_output(*out_path, trajectories_csv(eps));
      json meta = o->to_json();
      meta["n"] = *n;
      meta["returns"] = json::array();
      for (const auto& e : eps) meta["returns"].push_back(e.total_return);
      write_walker_output(*out_path + ".json", meta.dump(1) + "\n");
    });
  }
  // --- replay ---------------------------------------------------------------
  {
    struct Options : Common {
      ReplayStudyOptions study;
      std::string rule = "average", oracle = "max", out_dir;
    };
    auto o = std::make_shared<Options>();
    auto* c = walker.add_subcommand(
        "replay",
        "BC ensemble on D1, the four oracles on N_rep BC rollouts (prefix-weight histograms, "
        "correlation with M_EXP), and the replay estimate of the expert's (s, a) moments");
    add_common(c, *o);
    add_bc_options(c, *o);
    c->add_option("--n", o->study.n, "Expert trajectories N")->default_val(12)->check(positive);
    c->add_option("--n1", o->study.n1, "|D1| (default: table datasplit)")->check(positive);
    c->add_option("--n-rep", o->study.n_rep, "BC rollouts N_rep")
        ->default_val(100)
        ->check(positive);
    c->add_option("--k", o->study.k, "Ensemble size")->default_val(5)->check(positive);
    c->add_option("--rule", o->rule, "Prefix rule of the estimate: product or average")
        ->default_val("average");
    c->add_option("--oracle", o->oracle, "Oracle of the written weighted sample")
        ->default_val("max");
    c->add_option("--truth-episodes", o->study.truth_episodes,
                  "Expert episodes for the reference moments")
        ->default_val(50)
        ->check(positive);
    c->add_flag("--calibrate", o->study.calibrate,
                "Calibrate (mu, beta) of RND/VAR/MAX against M_EXP");
    c->add_option("--out-dir", o->out_dir, "Directory for replay.json and weighted_sample.csv")
        ->required();
    c->callback([o] {
      ReplayStudyOptions options = o->study;
      options.bc = o->bc();
      options.sample_oracle = w::parse_oracle(o->oracle);
      options.sample_rule = w::parse_prefix_rule(o->rule);
      options.seed = o->seed;
      options.threads = o->threads;
      const ReplayStudy study = run_replay_study(o->setup(), options);
      json out = o->to_json();
      out.update(replay_study_json(study, options));
      const std::filesystem::path dir(o->out_dir);
      write_walker_output(dir / "replay.json", out.dump(1) + "\n");
      // The weighted sample the moment-matching step consumes.
      write_walker_output(dir / "weighted_sample.csv", weighted_sample_csv(study.sample));
      std::cout << out.dump(1) << '\n';
    });
  }
  // --- bc-returns -----------------------------------------------------------
  {
    struct Options : Common {
      BcReturnsOptions returns;
      std::string out;
    };
    auto o = std::make_shared<Options>();
    auto* c = walker.add_subcommand("bc-returns",
                                    "BC (member 0, trained on D1) return against N and variant");
    add_common(c, *o);
    add_bc_options(c, *o);
    c->add_option("--ns", o->returns.ns, "Numbers of demonstrations")
        ->delimiter(',')
        ->check(positive);
    c->add_option("--variants", o->returns.variants, "Variants")->delimiter(',');
    c->add_option("--seeds", o->returns.seeds, "Seeds 0..S-1 (offset by --seed)")
        ->default_val(5)
        ->check(positive);
    c->add_option("--episodes", o->returns.episodes, "Evaluation episodes per BC policy")
        ->default_val(10)
        ->check(positive);
    c->add_option("--out,-o", o->out, "CSV")->required();
    c->callback([o] {
      BcReturnsOptions options = o->returns;
      options.task = w::parse_task(o->env);
      options.expert_file = o->expert;
      options.shift_sigma = o->shift_sigma;
      options.bc = o->bc();
      options.seed = o->seed;
      options.threads = o->threads;
      std::string csv = "# " + o->to_json().dump() +
                        "\nenv,variant,n,n1,seed,bc_return_mean,bc_return_std,bc_mean_length\n";
      for (const BcReturnRow& r : run_bc_returns(options))
        csv += fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g}\n", w::task_name(options.task),
                           r.variant, r.n, r.n1, r.seed, r.stats.mean, r.stats.stddev,
                           r.stats.mean_length);
      write_walker_output(o->out, csv);
    });
  }
  // --- bench ----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto episodes = std::make_shared<int>(8);
    auto* c = walker.add_subcommand(
        "bench", "env.step vs raw mj_step x frame_skip; rollout throughput 1 vs N threads");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Expert episodes per measurement")
        ->default_val(8)
        ->check(positive);
    c->callback([o, episodes] {
      const WalkerBench b = bench_walker(o->setup("standard"), *episodes, o->seed, o->threads);
      json out = o->to_json();
      out["env_steps_per_second"] = b.step.env_steps_per_second;
      out["raw_steps_per_second"] = b.step.raw_steps_per_second;
      out["env_overhead"] = b.step.raw_steps_per_second / b.step.env_steps_per_second - 1.0;
      for (const auto& [threads, rate] : b.rollout_steps_per_second)
        out["rollout_steps_per_second"][std::to_string(threads)] = rate;
      std::cout << out.dump(1) << '\n';
    });
  }
}

}  // namespace ilgap::cli
