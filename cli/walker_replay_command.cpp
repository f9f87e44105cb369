// ilgap walker eval / demos / replay / bc-returns / bench (docs/walkers.md).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/env.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"
#include "walker_commands.hpp"
#include "walker_setup.hpp"
#include "validators.hpp"

namespace ilgap::cli {

namespace {

using nlohmann::json;
namespace w = ilgap::walkers;

std::uint64_t stream(std::uint64_t seed, std::uint64_t tag) {
  const std::array<std::uint64_t, 1> words{tag};
  return mix_seed(seed, words);
}

struct Common {
  std::string env = "hopper", expert, variant = "standard", features = "fourier";
  double shift_sigma = 0.1, ridge = 1e-3;
  int n_fourier = 256, threads = 1;
  std::uint64_t seed = 0;
};

void add_common(CLI::App* c, Common& o) {
  c->add_option("--env", o.env, "hopper or walker2d")->default_val("hopper");
  c->add_option("--expert", o.expert, "Expert weight file (default: the shipped one)");
  c->add_option("--variant", o.variant, "standard, noisy or shifted")->default_val("standard");
  c->add_option("--shift-sigma", o.shift_sigma, "Initial-velocity shift (shifted variant)")
      ->default_val(0.1);
  c->add_option("--seed", o.seed, "Seed")->default_val(0);
  c->add_option("--threads", o.threads, "Rollout threads")->default_val(1);
}

void add_bc_options(CLI::App* c, Common& o) {
  c->add_option("--features", o.features, "BC features: linear or fourier")->default_val("fourier");
  c->add_option("--n-fourier", o.n_fourier, "Random Fourier features")->default_val(256);
  c->add_option("--ridge", o.ridge, "Ridge lambda")->default_val(1e-3);
}

w::LinearPolicy load_expert(const Common& o, w::Task task) {
  return w::read_linear_policy(o.expert.empty() ? w::default_expert_path(task) : std::filesystem::path(o.expert), task);
}

json common_json(const Common& o) {
  return {{"command", walker_invocation()}, {"env", o.env},          {"variant", o.variant},
          {"shift_sigma", o.shift_sigma},   {"seed", o.seed},        {"features", o.features},
          {"n_fourier", o.n_fourier},       {"ridge", o.ridge},      {"threads", o.threads}};
}

}  // namespace

void add_walker_replay_commands(CLI::App& walker) {
  // --- eval -----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto episodes = std::make_shared<int>(50);
    auto* c = walker.add_subcommand("eval", "Mean return of the expert over noise-free (or variant) episodes");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Episodes")->default_val(50);
    c->callback([o, episodes] {
      check_variant(o->variant);
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      const Variant v{o->variant, o->shift_sigma};
      const auto eps = w::rollout_batch(w::MujocoWalker(model, v.learner_env(task)), load_expert(*o, task).as_policy(),
                                        *episodes, o->seed, o->threads, false);
      const auto s = w::return_stats(eps);
      json out = common_json(*o);
      out["episodes"] = *episodes;
      out["return"] = {{"mean", s.mean}, {"std", s.stddev}, {"min", s.min}, {"max", s.max},
                       {"mean_length", s.mean_length}};
      std::cout << out.dump(1) << '\n';
    });
  }
  // --- demos ----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto n = std::make_shared<int>(0);
    auto out_path = std::make_shared<std::string>();
    auto* c = walker.add_subcommand(
        "demos", "Write N expert trajectories as CSV (episode,t,obs_*,act_*,reward) plus <out>.json");
    add_common(c, *o);
    c->add_option("--n", *n, "Trajectories")->required()->check(positive);
    c->add_option("--out,-o", *out_path, "CSV file")->required();
    c->callback([o, n, out_path] {
      check_variant(o->variant);
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      const Variant v{o->variant, o->shift_sigma};
      const auto eps = w::rollout_batch(w::MujocoWalker(model, v.expert_env(task)), load_expert(*o, task).as_policy(),
                                        *n, stream(o->seed, 0xde305ULL), o->threads, true);
      std::ofstream csv(*out_path);
      if (!csv) throw InputError("cannot write " + *out_path);
      csv << "episode,t";
      for (int i = 0; i < model.obs_dim(); ++i) csv << ",obs_" << i;
      for (int i = 0; i < model.act_dim(); ++i) csv << ",act_" << i;
      csv << ",reward\n";
      for (std::size_t e = 0; e < eps.size(); ++e)
        for (int t = 0; t < eps[e].length(); ++t) {
          csv << e << ',' << t;
          for (int i = 0; i < model.obs_dim(); ++i) csv << fmt::format(",{:.17g}", eps[e].observations(i, t));
          for (int i = 0; i < model.act_dim(); ++i) csv << fmt::format(",{:.17g}", eps[e].actions(i, t));
          csv << fmt::format(",{:.17g}\n", eps[e].rewards[t]);
        }
      json meta = common_json(*o);
      meta["n"] = *n;
      meta["returns"] = json::array();
      for (const auto& e : eps) meta["returns"].push_back(e.total_return);
      walker_write_json(meta, *out_path + ".json");
    });
  }
  // --- replay ---------------------------------------------------------------
  {
    struct Options : Common {
      int n = 12, n1 = 0, n_rep = 100, k = 5, truth_episodes = 50, bc_eval = 10;
      std::string rule = "average", oracle = "max", out_dir;
      bool calibrate = false;
    };
    auto o = std::make_shared<Options>();
    auto* c = walker.add_subcommand(
        "replay",
        "BC ensemble on D1, the four oracles on N_rep BC rollouts (prefix-weight histograms, "
        "correlation with M_EXP), and the replay estimate of the expert's (s, a) moments");
    add_common(c, *o);
    add_bc_options(c, *o);
    c->add_option("--n", o->n, "Expert trajectories N")->default_val(12);
    c->add_option("--n1", o->n1, "|D1| (default: table datasplit)");
    c->add_option("--n-rep", o->n_rep, "BC rollouts N_rep")->default_val(100);
    c->add_option("--k", o->k, "Ensemble size")->default_val(5);
    c->add_option("--rule", o->rule, "Prefix rule of the estimate: product or average")
        ->default_val("average");
    c->add_option("--oracle", o->oracle, "Oracle of the written weighted sample")->default_val("max");
    c->add_option("--truth-episodes", o->truth_episodes, "Expert episodes for the reference moments")
        ->default_val(50);
    c->add_flag("--calibrate", o->calibrate, "Calibrate (mu, beta) of RND/VAR/MAX against M_EXP");
    c->add_option("--out-dir", o->out_dir, "Directory for replay.json and weighted_sample.csv")
        ->required();
    c->callback([o] {
      check_variant(o->variant);
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      const Variant v{o->variant, o->shift_sigma};
      const w::LinearPolicy expert = load_expert(*o, task);
      const w::Policy expert_policy = expert.as_policy();
      const int n1 = o->n1 > 0 ? o->n1 : default_d1(o->n, task, o->variant);
      if (n1 >= o->n) throw InputError("need |D1| < N");
      const auto demos = w::rollout_batch(w::MujocoWalker(model, v.expert_env(task)), expert_policy, o->n,
                                          stream(o->seed, 0xde305ULL), o->threads, true);
      const std::vector<w::Trajectory> d1(demos.begin(), demos.begin() + n1);
      const std::vector<w::Trajectory> d2(demos.begin() + n1, demos.end());
      const w::BcConfig config = bc_config(o->features, o->n_fourier, o->ridge);
      const w::BcEnsemble ensemble = w::train_ensemble(d1, config, o->k, stream(o->seed, 0xbcULL));
      const w::RidgeRegressor rnd = w::train_rnd(ensemble, d1, config, stream(o->seed, 0x2dULL));
      const w::OracleModels models{&ensemble, &rnd, &expert_policy};
      const auto replay = w::rollout_batch(w::MujocoWalker(model, v.learner_env(task)), ensemble.bc().as_policy(),
                                           o->n_rep, stream(o->seed, 0x4e9ULL), o->threads, true);
      const auto truth = w::rollout_batch(w::MujocoWalker(model, v.learner_env(task)), expert_policy,
                                          o->truth_episodes, stream(o->seed, 0x7a7ULL), o->threads, true);
      // Distances of every oracle on the BC rollouts.
      std::array<std::vector<Eigen::VectorXd>, 4> dist;
      for (const auto kind : w::kAllOracles)
        for (const auto& tr : replay)
          dist[static_cast<std::size_t>(kind)].push_back(w::oracle_distances(kind, models, tr.observations));
      std::array<w::OracleParams, 4> params;
      for (const auto kind : w::kAllOracles) params[static_cast<std::size_t>(kind)] = w::paper_oracle_params(task, kind);
      if (o->calibrate) {
        auto flat = [](const std::vector<Eigen::VectorXd>& parts) {
          Eigen::Index n = 0;
          for (const auto& x : parts) n += x.size();
          Eigen::VectorXd out(n);
          Eigen::Index i = 0;
          for (const auto& x : parts) out.segment(i, x.size()) = x, i += x.size();
          return out;
        };
        const Eigen::VectorXd e = flat(dist[0]);
        for (const auto kind : {w::OracleKind::rnd, w::OracleKind::var, w::OracleKind::max})
          params[static_cast<std::size_t>(kind)] =
              w::calibrate_to_exp(flat(dist[static_cast<std::size_t>(kind)]), e, params[0]);
      }
      json out = common_json(*o);
      out["n"] = o->n;
      out["n1"] = n1;
      out["n2"] = o->n - n1;
      out["n_rep"] = o->n_rep;
      out["k"] = o->k;
      out["rollout_policy"] = "ensemble member 0 (ridge BC on all of D1)";
      out["bc_return"] = w::return_stats(replay).mean;
      out["bc_return_std"] = w::return_stats(replay).stddev;
      out["expert_return"] = w::return_stats(truth).mean;
      const Eigen::VectorXd true_m = w::state_action_moments(w::empirical_sample(truth, 1000));
      out["moment_error"]["empirical_D"] =
          (w::state_action_moments(w::empirical_sample(demos, 1000)) - true_m).norm();
      out["moment_error"]["empirical_D2"] =
          (w::state_action_moments(w::empirical_sample(d2, 1000)) - true_m).norm();
      out["moment_error"]["bc_rollouts"] =
          (w::state_action_moments(w::empirical_sample(replay, 1000)) - true_m).norm();
      for (const auto rule : {w::PrefixRule::product, w::PrefixRule::running_average}) {
        const std::string rname(w::prefix_rule_name(rule));
        std::array<std::vector<double>, 4> weights;
        for (const auto kind : w::kAllOracles) {
          const auto ki = static_cast<std::size_t>(kind);
          for (const auto& d : dist[ki]) {
            const Eigen::VectorXd p = w::prefix_weights(d, params[ki], rule);
            weights[ki].insert(weights[ki].end(), p.data(), p.data() + p.size());
          }
          std::vector<int> histogram(20, 0);
          for (const double p : weights[ki]) ++histogram[static_cast<std::size_t>(std::min(19, static_cast<int>(p * 20)))];
          const std::string oname(w::oracle_name(kind));
          out["oracles"][oname]["mu"] = params[ki].mu;
          out["oracles"][oname]["beta"] = params[ki].beta;
          out["prefix_weights"][rname][oname]["histogram_20_bins"] = histogram;
          out["prefix_weights"][rname][oname]["correlation_with_exp"] = pearson_correlation(weights[ki], weights[0]);
          double mean = 0;
          for (const double p : weights[ki]) mean += p;
          out["prefix_weights"][rname][oname]["mean"] = mean / static_cast<double>(weights[ki].size());
          w::ReplayConfig rc{kind, params[ki], rule, 1000};
          const w::WeightedSample sample = w::replay_estimate(replay, d2, models, rc);
          out["moment_error"]["replay"][rname][oname] = (w::state_action_moments(sample) - true_m).norm();
          out["replay_total_weight"][rname][oname] = sample.total_weight();
        }
      }
      std::filesystem::create_directories(o->out_dir);
      walker_write_json(out, (std::filesystem::path(o->out_dir) / "replay.json").string());
      // The weighted sample the moment-matching step consumes.
      const auto kind = w::parse_oracle(o->oracle);
      const w::WeightedSample sample = w::replay_estimate(
          replay, d2, models, {kind, params[static_cast<std::size_t>(kind)], w::parse_prefix_rule(o->rule), 1000});
      std::ofstream csv(std::filesystem::path(o->out_dir) / "weighted_sample.csv");
      csv << "source,t,weight";
      for (int i = 0; i < model.obs_dim(); ++i) csv << ",obs_" << i;
      for (int i = 0; i < model.act_dim(); ++i) csv << ",act_" << i;
      csv << '\n';
      for (Eigen::Index j = 0; j < sample.weights.size(); ++j) {
        csv << (sample.source[j] == 0 ? "replay" : "d2") << ',' << sample.steps[j] << ','
            << fmt::format("{:.17g}", sample.weights[j]);
        for (int i = 0; i < model.obs_dim(); ++i) csv << fmt::format(",{:.17g}", sample.observations(i, j));
        for (int i = 0; i < model.act_dim(); ++i) csv << fmt::format(",{:.17g}", sample.actions(i, j));
        csv << '\n';
      }
      std::cout << out.dump(1) << '\n';
    });
  }
  // --- bc-returns -----------------------------------------------------------
  {
    struct Options : Common {
      std::vector<int> ns{6, 12, 18};
      std::vector<std::string> variants{"standard", "noisy", "shifted"};
      int seeds = 5, episodes = 10;
      std::string out;
    };
    auto o = std::make_shared<Options>();
    auto* c = walker.add_subcommand("bc-returns", "BC (member 0, trained on D1) return against N and variant");
    add_common(c, *o);
    add_bc_options(c, *o);
    c->add_option("--ns", o->ns, "Numbers of demonstrations")->delimiter(',');
    c->add_option("--variants", o->variants, "Variants")->delimiter(',');
    c->add_option("--seeds", o->seeds, "Seeds 0..S-1 (offset by --seed)")->default_val(5);
    c->add_option("--episodes", o->episodes, "Evaluation episodes per BC policy")->default_val(10);
    c->add_option("--out,-o", o->out, "CSV")->required();
    c->callback([o] {
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      const w::LinearPolicy expert = load_expert(*o, task);
      const w::BcConfig config = bc_config(o->features, o->n_fourier, o->ridge);
      std::ofstream csv(o->out);
      if (!csv) throw InputError("cannot write " + o->out);
      csv << "# " << common_json(*o).dump() << '\n';
      csv << "env,variant,n,n1,seed,bc_return_mean,bc_return_std,bc_mean_length\n";
      const int max_n = *std::max_element(o->ns.begin(), o->ns.end());
      for (const auto& name : o->variants) {
        check_variant(name);
        const Variant v{name, o->shift_sigma};
        for (int s = 0; s < o->seeds; ++s) {
          const std::uint64_t seed = o->seed + static_cast<std::uint64_t>(s);
          const auto demos = w::rollout_batch(w::MujocoWalker(model, v.expert_env(task)), expert.as_policy(), max_n,
                                              stream(seed, 0xde305ULL), o->threads, true);
          for (const int n : o->ns) {
            const int n1 = default_d1(n, task, name);
            const std::vector<w::Trajectory> d1(demos.begin(), demos.begin() + n1);
            const auto bc = w::RidgeRegressor::fit(w::stack_observations(d1), w::stack_actions(d1), config,
                                                   mix_seed(stream(seed, 0xbcULL), std::array<std::uint64_t, 2>{0x6263ULL, 0}));
            const auto eps = w::rollout_batch(w::MujocoWalker(model, v.learner_env(task)), bc.as_policy(), o->episodes,
                                              stream(seed, 0x4e9ULL), o->threads, false);
            const auto st = w::return_stats(eps);
            csv << fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g}\n", w::task_name(task), name, n, n1,
                               seed, st.mean, st.stddev, st.mean_length) << std::flush;
          }
        }
      }
    });
  }
  // --- bench ----------------------------------------------------------------
  {
    auto o = std::make_shared<Common>();
    auto episodes = std::make_shared<int>(8);
    auto* c = walker.add_subcommand("bench", "env.step vs raw mj_step x frame_skip; rollout throughput 1 vs N threads");
    add_common(c, *o);
    c->add_option("--episodes", *episodes, "Expert episodes per measurement")->default_val(8);
    c->callback([o, episodes] {
      const w::Task task = w::parse_task(o->env);
      const w::WalkerModel model(task);
      const w::LinearPolicy expert = load_expert(*o, task);
      const w::EnvOptions options;
      using clock = std::chrono::steady_clock;
      const auto seconds = [](clock::time_point a) {
        return std::chrono::duration<double>(clock::now() - a).count();
      };
      // (a) env.step vs the bare mj_step x frame skip on the same trajectories.
      const w::StepTiming timing = w::time_env_step(model, 20000, o->seed);
      // (b) rollout throughput.
      json out = common_json(*o);
      out["env_steps_per_second"] = timing.env_steps_per_second;
      out["raw_steps_per_second"] = timing.raw_steps_per_second;
      out["env_overhead"] = timing.raw_steps_per_second / timing.env_steps_per_second - 1.0;
      for (const int t : {1, o->threads}) {
        const auto t0 = clock::now();
        const auto eps = w::rollout_batch(w::MujocoWalker(model, options), expert.as_policy(), *episodes, o->seed, t, false);
        const double s = seconds(t0);
        long long total = 0;
        for (const auto& e : eps) total += e.length();
        out["rollout_steps_per_second"][std::to_string(t)] = static_cast<double>(total) / s;
      }
      std::cout << out.dump(1) << '\n';
    });
  }
}

}  // namespace ilgap::cli
