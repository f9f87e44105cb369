// ilgap linear {instance,run,sweep}: the linear-expert setting (docs/linear.md).
#include <charconv>
#include <cmath>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/linear_sweep.hpp"
#include "ilgap/linear_theory.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/sweep_partition.hpp"
#include "sweep_ranks.hpp"
#include "validators.hpp"

namespace ilgap::cli {
namespace {

constexpr const char* kEpsilonHelp =
    "ε of the margin oracle: bound (Lemma Etheta at δ = 0.1), held-out (calibrated on RE's D2), "
    "exact (‖θ̂ − θ*‖₂, reads θ*) or a number";

// --epsilon as the configuration's "epsilon": a rule's name, or a number for
// the fixed rule.
nlohmann::json epsilon_option(const std::string& text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc() && end == text.data() + text.size() && std::isfinite(value))
    return {{"rule", "fixed"}, {"value", value}};
  return text;
}

BcLearner parse_bc_option(const std::string& text) {
  if (const auto learner = bc_learner_named(text)) return *learner;
  throw InputError(fmt::format("--bc: '{}' is not max-margin or logistic", text));
}

}  // namespace

void add_linear_command(CLI::App& app) {
  auto* linear = app.add_subcommand(
      "linear",
      "The linear-expert setting: linear BC, the margin membership oracle, RE and MM "
      "with linear discriminators, sweeps over N, d and H");
  linear->require_subcommand(1);

  struct InstanceOptions {
    std::string config, tabular;
  };
  auto io = std::make_shared<InstanceOptions>();
  auto* instance = linear->add_subcommand(
      "instance", "Build a linear instance from its JSON description and describe it");
  instance->add_option("config", io->config, "Instance description (JSON file)")->required();
  instance->add_option("--tabular", io->tabular,
                       "Also write the equivalent tabular instance JSON here (small S only)");
  instance->callback([io] {
    if (!io->tabular.empty()) require_distinct_output(io->tabular, io->config);
    const auto p = parse_linear_instance(read_json_file(io->config), io->config);
    const LinearMDP mdp = build_linear_mdp(linear_instance(p));
    const BoundedDensity density = bounded_density(p);
    nlohmann::json out = linear_instance_to_json(p);
    out["name"] = mdp.name();
    out["lipschitz"] = mdp.lipschitz();
    out["bounded_density"] = {
        {"holds", density.holds},
        {"c_min", density.c_min},
        {"c_max", density.holds ? nlohmann::json(density.c_max) : nlohmann::json(nullptr)}};
    if (density.holds)
      out["weak_margin_lemma_mu"] = weak_margin_lemma_mu(p.dimension, density.c_max);
    out["expert_value"] =
        linear_expected_reward(mdp, linear_occupancy(mdp, linear_expert_policy(mdp)));
    if (!io->tabular.empty()) write_instance(build_mdp(linear_to_tabular(mdp)), io->tabular);
    std::cout << out.dump(2) << '\n';
  });

  struct RunOptions {
    std::string config, epsilon = "bound", bc = "max-margin";
    int n = 0;
    std::uint64_t seed = 0;
    bool no_lp = false;
  };
  auto ro = std::make_shared<RunOptions>();
  auto* run = linear->add_subcommand(
      "run", "Sample N expert trajectories and run BC, MM and RE once; prints the outcome as JSON");
  run->add_option("config", ro->config, "Instance description (JSON file)")->required();
  run->add_option("-n,--n", ro->n, "Number of expert trajectories")
      ->required()
      ->check(CLI::Range(2, 1 << 24));
  run->add_option("--seed", ro->seed, "Seed of the dataset")->default_val(0)->check(seed);
  run->add_option("--epsilon", ro->epsilon, kEpsilonHelp)->default_val("bound");
  run->add_option("--bc", ro->bc,
                  "BC's classifier: max-margin (the LP) or logistic (softmax regression, NLopt)")
      ->default_val("max-margin");
  run->add_flag("--no-lp", ro->no_lp, "Targets and estimation errors only (no MM/RE LP)");
  run->callback([ro] {
    const auto p = parse_linear_instance(read_json_file(ro->config), ro->config);
    const LinearMDP mdp = build_linear_mdp(linear_instance(p));
    LinearEstimatorOptions options;
    options.oracle = parse_margin_oracle(epsilon_option(ro->epsilon), {"--epsilon", ""});
    options.bc = parse_bc_option(ro->bc);
    options.solve_lp = !ro->no_lp;
    const Occupancy expert = linear_occupancy(mdp, linear_expert_policy(mdp));
    Rng rng(ro->seed);
    const Dataset data = sample_linear_dataset(mdp, ro->n, rng);
    std::optional<LinearMatchingLp> lp;
    if (options.solve_lp) lp.emplace(mdp);
    const LinearOutcome o = run_linear_estimators(mdp, expert, data, options, lp ? &*lp : nullptr);
    const auto optional = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    nlohmann::json out = {{"expert_value", o.expert_value},
                          {"bc",
                           {{"gap", o.bc_gap},
                            {"worst_case_gap", o.bc_worst_case_gap},
                            {"parameter_error", o.bc_parameter_error},
                            {"angle", o.bc_angle},
                            {"disagreement", o.bc_disagreement}}},
                          {"re",
                           {{"estimation_error", o.re_estimation_error},
                            {"estimation_error_l2", o.re_estimation_error_l2},
                            {"gap", optional(o.re_gap)},
                            {"worst_case_gap", optional(o.re_worst_case_gap)},
                            {"objective", optional(o.re_objective)},
                            {"unmasked", o.re_unmasked},
                            {"epsilon", o.re_epsilon},
                            {"parameter_error", o.re_parameter_error},
                            {"agreement_violations", o.re_agreement_violations}}},
                          {"mm",
                           {{"estimation_error", o.mm_estimation_error},
                            {"estimation_error_l2", o.mm_estimation_error_l2},
                            {"gap", optional(o.mm_gap)},
                            {"worst_case_gap", optional(o.mm_worst_case_gap)},
                            {"objective", optional(o.mm_objective)}}}};
    std::cout << out.dump(2) << '\n';
  });

  struct SweepOptions {
    std::string config, epsilon, shard;
    SweepRunOptions run;
    int trials = 0;
    bool quiet = false;
  };
  auto so = std::make_shared<SweepOptions>();
  auto* sweep = linear->add_subcommand(
      "sweep",
      "Run a linear sweep over N, d and H; writes trials.csv, timings.csv, summary.json "
      "and summary.md. Under mpirun each rank runs one shard into DIR/shards/ and rank 0 "
      "merges them into DIR");
  sweep
      ->add_option("config", so->config,
                   "Preset in benches/sweeps/linear (e.g. linear-quick) or a JSON file")
      ->required();
  sweep->add_option("--out,-o", so->run.out, "Output directory")->required();
  sweep->add_option("--trials", so->trials, "Trials per cell (overrides the configuration)")
      ->check(positive);
  sweep->add_option("--epsilon", so->epsilon,
                    std::string(kEpsilonHelp) + " (overrides the configuration)");
  auto* threads =
      sweep
          ->add_option("--threads,-j", so->run.threads,
                       "Worker threads (results do not depend on it; under mpirun: the node's "
                       "cores shared among its ranks)")
          ->default_val(std::max(1u, std::thread::hardware_concurrency()))
          ->check(thread_count);
  sweep->add_option("--shard", so->shard,
                    "Run only shard i of K (0-based, \"i/K\"): a cost-balanced share of the "
                    "trials, for job arrays; `ilgap merge` joins the K directories");
  sweep->add_flag("--resume", so->run.resume,
                  "Continue an interrupted sweep in --out (skips trials already written)");
  sweep->add_flag("--quiet,-q", so->quiet, "No progress on stderr");
  sweep->callback([so, threads] {
    install_stop_handlers();
    const auto path = resolve_preset(so->config, preset_dir() / "linear");
    LinearSweepConfig config = parse_linear_sweep_config(read_json_file(path), path.string());
    if (so->trials > 0) {
      config.trials = so->trials;
      config.document["trials"] = so->trials;
    }
    if (!so->epsilon.empty()) {
      const nlohmann::json epsilon = epsilon_option(so->epsilon);
      config.options.oracle = parse_margin_oracle(epsilon, {"--epsilon", ""});
      config.document["estimators"]["epsilon"] = epsilon;
    }
    so->run.progress = !so->quiet;
    const std::string what = "ilgap linear sweep " + config.name;
    if (!so->shard.empty()) {
      so->run.shard = parse_shard(so->shard, "--shard");
      const SweepReport report = run_linear_sweep(config, so->run);
      std::cerr << fmt::format(
          "{} shard {}: {} trials ({} resumed) in {:.1f} s; results in {}; join the shards with "
          "`ilgap merge --out DIR SHARD_DIR...`\n",
          what, so->shard, report.trials, report.trials_resumed, report.seconds,
          so->run.out.string());
      return;
    }
    RankedRun ranked{so->run.out, so->run.resume, std::nullopt, so->run.progress,
                     [&](const Shard& shard, const std::filesystem::path& dir, int shard_threads,
                         bool progress) {
                       SweepRunOptions run = so->run;
                       run.shard = shard;
                       run.out = dir;
                       run.threads = shard_threads;
                       run.progress = progress;
                       run_linear_sweep(config, run);
                     },
                     merge_linear_shards};
    if (threads->count() > 0) ranked.threads = so->run.threads;
    if (const RanksOutcome ranks = run_if_launched(ranked); ranks.launched) {
      if (!ranks.report) return;  // not rank 0: rank 0 reports
      std::cout << read_text_file(so->run.out / "summary.md");
      std::cerr << format_ranks_report(what, *ranks.report, so->run.out);
      return;
    }
    const SweepReport report = run_linear_sweep(config, so->run);
    std::cout << read_text_file(so->run.out / "summary.md");
    std::cerr << fmt::format(
        "ilgap linear sweep {}: {} trials ({} resumed) in {:.1f} s; results in {}\n", config.name,
        report.trials, report.trials_resumed, report.seconds, so->run.out.string());
  });
}

}  // namespace ilgap::cli
