#pragma once
// The work of the `ilgap walker` commands, one function each, so that a test
// or another front end can call it: training an expert, evaluating a policy,
// demonstrations, the replay study (oracle distances, calibration, prefix
// weights, the replay estimate's moments), BC's returns against N, the
// simulator benchmark, the MuJoCo grid's setup and the compass experiment.
// The command line parses options, calls one of these and writes its outputs.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/walker_experiment.hpp"
#include "ilgap/walker_grid.hpp"
#include "ilgap/walker_presets.hpp"
#include "ilgap/walker_setup.hpp"
#include "ilgap/walkers/ars.hpp"
#include "ilgap/walkers/compass_limit_cycle.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/sac.hpp"

namespace ilgap {

// {"mean", "std", "min", "max", "mean_length"}.
nlohmann::json return_stats_json(const walkers::ReturnStats& stats);

// ARS V2-t, then the best policy on final_episodes episodes, in one task.
struct ExpertTraining {
  walkers::ArsResult ars;
  walkers::EnvOptions options;  // the task's (its action noise)
  walkers::ReturnStats final_eval;
  std::uint64_t final_eval_seed = 0;  // the final episodes' base seed
  std::string model;                  // the MJCF file's name
};
// ARS in the task with `options` (the standard task by default, or e.g. its
// action noise, for an expert trained under the noise it will act in); the
// final episodes run in the same task.
ExpertTraining train_expert(walkers::Task task, const walkers::ArsConfig& config,
                            int final_episodes, const walkers::EnvOptions& options,
                            const std::function<void(const walkers::ArsLogEntry&)>& on_log = {});
// The weight file's metadata: the trainer, its configuration, steps, time and the final evaluation.
nlohmann::json expert_metadata(const ExpertTraining& training, const walkers::ArsConfig& config,
                               int final_episodes, const std::string& command);

// SAC from scratch, then its best evaluated actor (the last one without
// evaluations) on final_episodes episodes, in one task (`options`, as for
// train_expert). The actor is an expert file of its own (expert_policy.hpp).
struct SacExpertTraining {
  nn::Mlp<float> best;           // outputs (mu, log sigma)
  walkers::SacPoint best_point;  // the evaluation that chose it
  std::vector<walkers::SacPoint> curve;
  long long env_steps = 0, updates = 0;
  walkers::EnvOptions options;
  walkers::ReturnStats final_eval;
  std::uint64_t final_eval_seed = 0;
  std::string model;
};
SacExpertTraining train_sac_expert(
    walkers::Task task, const walkers::SacConfig& config, int final_episodes,
    const walkers::EnvOptions& options,
    const std::function<void(const walkers::SacPoint&)>& on_point = {});
nlohmann::json sac_expert_metadata(const SacExpertTraining& training,
                                   const walkers::SacConfig& config, int final_episodes,
                                   const std::string& command);

// Returns of `episodes` episodes (base seed `seed`) and how many fell.
struct PolicyEvaluation {
  walkers::ReturnStats stats;
  int falls = 0;
};
PolicyEvaluation evaluate_policy(const walkers::EnvironmentFactory& env,
                                 const walkers::ContinuousPolicy& policy, int episodes,
                                 std::uint64_t seed, int threads);

// The expert's first n demonstrations of a seed (in the variant's expert environment).
std::vector<walkers::Trajectory> expert_demonstrations(const MujocoVariant& setup, int n,
                                                       std::uint64_t seed, int threads);
// episode,t,obs_*,act_*,reward: one row per step.
std::string trajectories_csv(const std::vector<walkers::Trajectory>& episodes);
// source,t,weight,obs_*,act_*: one row per (s, a) of the sample (source replay or d2).
std::string weighted_sample_csv(const walkers::WeightedSample& sample);

// The replay study of one seed: D (n expert episodes) split into D1 (n1, 0 =
// Table datasplit) and D2; the BC ensemble (k members) and the RND regressor
// on D1; every oracle's distances on n_rep BC rollouts, optionally calibrated
// to M_EXP; for each prefix rule and oracle, the prefix weights' histogram,
// mean and correlation with M_EXP's, and the replay estimate's state-action
// moment error against truth_episodes expert episodes.
struct ReplayStudyOptions {
  int n = 12, n1 = 0, n_rep = 100, k = 5, truth_episodes = 50;
  walkers::BcConfig bc;
  bool calibrate = false;
  // The weighted sample returned for moment matching.
  walkers::OracleKind sample_oracle = walkers::OracleKind::max;
  walkers::PrefixRule sample_rule = walkers::PrefixRule::running_average;
  std::uint64_t seed = 0;
  int threads = 1;
};
struct PrefixWeightSummary {
  std::vector<int> histogram;  // 20 bins on [0, 1]
  double mean = 0, correlation_with_exp = 0;
  double moment_error = 0;  // |moments of the replay estimate - the expert's|_2
  double total_weight = 0;  // of the replay estimate
};
struct ReplayStudy {
  int n1 = 0;
  double bc_return = 0, bc_return_std = 0, expert_return = 0;
  double moment_error_d = 0, moment_error_d2 = 0, moment_error_bc = 0;
  std::array<walkers::OracleParams, 4> params{};  // by OracleKind, after any calibration
  std::map<walkers::PrefixRule, std::array<PrefixWeightSummary, 4>> by_rule;
  walkers::WeightedSample sample;
};
ReplayStudy run_replay_study(const MujocoVariant& setup, const ReplayStudyOptions& options);
// replay.json's fields (without the command's options).
nlohmann::json replay_study_json(const ReplayStudy& study, const ReplayStudyOptions& options);

// BC (ensemble member 0's seed, trained on D1) against N and the variant, per seed.
struct BcReturnsOptions {
  walkers::Task task = walkers::Task::hopper;
  std::filesystem::path expert_file;  // empty: the shipped expert
  std::vector<int> ns{6, 12, 18};
  std::vector<std::string> variants{"standard", "noisy", "shifted"};
  double shift_sigma = 0.1;
  int seeds = 5, episodes = 10;
  walkers::BcConfig bc;
  std::uint64_t seed = 0;
  int threads = 1;
};
struct BcReturnRow {
  std::string variant;
  int n = 0, n1 = 0;
  std::uint64_t seed = 0;
  walkers::ReturnStats stats;
};
// on_row sees each row as it is done (progress).
std::vector<BcReturnRow> run_bc_returns(const BcReturnsOptions& options,
                                        const std::function<void(const BcReturnRow&)>& on_row = {});

// WalkerEnv::step against the bare simulator, and rollout throughput (steps
// per second) of the expert on 1 and `threads` threads.
struct WalkerBench {
  walkers::StepTiming step;
  std::map<int, double> rollout_steps_per_second;
};
WalkerBench bench_walker(const MujocoVariant& setup, int episodes, std::uint64_t seed, int threads);

// The MuJoCo grid of a preset: one cell per (environment, variant), pointing
// into `variants`; `config` is what sweep.json and summary.json record.
struct WalkerGridSetup {
  std::vector<MujocoVariant> variants;
  std::vector<WalkerGridCell> cells;
  nlohmann::json config;
};
WalkerGridSetup make_walker_grid(const WalkerPreset& preset, const std::string& preset_name,
                                 double shift_sigma, std::uint64_t seed);

// What `walker experiment` builds its grid from: the preset as named and its
// document, the command line's overrides, shift and seed. A shard's
// sweep.json records it ("setup"), so that `ilgap merge` rebuilds the grid
// its shards ran, also on another machine or after the preset file changed.
struct WalkerGridRecipe {
  std::string preset;       // a name or a path, as given
  nlohmann::json document;  // the preset file's content
  PresetOverrides overrides;
  double shift_sigma = 0.1;
  std::uint64_t seed = 0;
};
nlohmann::json walker_grid_recipe_json(const WalkerGridRecipe& recipe);
// InputError naming `source` for a malformed recipe.
WalkerGridRecipe parse_walker_grid_recipe(const nlohmann::json& document,
                                          const std::string& source);
// `source` names the preset's document in errors (its file, or the sweep.json holding it).
WalkerGridSetup make_walker_grid(const WalkerGridRecipe& recipe, const std::string& source);
// `ilgap merge` of a walker grid's shards: the grid rebuilt from the first
// shard's recipe, then merge_walker_grid.
MergeReport merge_walker_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                const std::filesystem::path& out, int threads);

// The limit cycle as `walker compass cycle` prints it.
nlohmann::json limit_cycle_json(const walkers::LimitCycle& cycle);

// The compass rate experiment of a preset: trials.csv, curves.csv (with the
// games), summary.json, summary.md and phase.csv (one seed at phase_n, 0:
// the second N) in out_dir.
struct CompassExperimentOptions {
  CompassPreset preset;
  std::string preset_name;
  std::filesystem::path instance;  // empty: instances/walkers/compass.json
  walkers::PrefixRule rule = walkers::PrefixRule::running_average;
  bool games = true;
  int phase_n = 0;
  walkers::OracleKind phase_oracle = walkers::OracleKind::max;
  std::uint64_t seed = 0;
  int threads = 1;
  std::string command;  // stamped into summary.json
  std::filesystem::path out_dir;
};
struct CompassExperimentReport {
  double seconds = 0;
  int phase_n = 0;
};
CompassExperimentReport run_compass_experiment(const CompassExperimentOptions& options);

}  // namespace ilgap
