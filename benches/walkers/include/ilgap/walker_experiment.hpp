#pragma once
// The walker rate experiment: over N and many seeds, behaviour cloning's return
// gap and the error of the replay estimate of the expert's return with each
// membership oracle, against the plain empirical estimates from D and D2; and,
// when a game is configured, the return gaps of MM (target D) and RE (target
// the replay estimate, each oracle) as policy optimisation (walkers/game.hpp).
// Generic over the environment interface (ilgap/walkers/environment.hpp).
// Seed s's work depends only on (base seed, s), and results are stored by
// index, so the output is bit-identical for any thread count.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/mean.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/environment.hpp"
#include "ilgap/walkers/game.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/rollout.hpp"

namespace ilgap {

// One moment-matching game of a trial: MM (target D) or RE with an oracle and
// a replay target (walkers/replay.hpp: the paper's, or its released code's).
struct GameSpec {
  bool replay = false;
  walkers::OracleKind oracle = walkers::OracleKind::max;
  walkers::ReplayTarget target = walkers::ReplayTarget::paper;
};
// "mm", "re_<oracle>" (the paper's target) or "re_<oracle>_code".
std::string game_name(const GameSpec& game);
GameSpec parse_game_name(std::string_view name);  // InputError otherwise
// MM and RE with each oracle, the paper's target: the games of the BC-start presets.
std::vector<GameSpec> default_games();

struct WalkerExperiment {
  const walkers::EnvironmentFactory* expert_env = nullptr;   // demonstrations
  const walkers::EnvironmentFactory* learner_env = nullptr;  // BC evaluation, replay rollouts
  walkers::ContinuousPolicy expert;
  std::array<walkers::OracleParams, 4> oracles{};  // indexed by OracleKind
  walkers::PrefixRule rule = walkers::PrefixRule::running_average;
  walkers::BcConfig bc;
  int ensemble = 5;             // k
  int n_rep = 50;               // BC rollouts in the replay estimate
  int eval_episodes = 20;       // episodes per BC policy evaluation
  int truth_episodes = 2000;    // expert episodes for J(pi^E)
  double split = 0.5;           // |D1| = floor(split N) clamped to [1, N - 1] ...
  std::map<int, int> d1_sizes;  // ... unless this gives |D1| for N (the paper's Table datasplit)
  std::vector<int> ns{4, 8, 16, 32};
  int seeds = 200;
  std::uint64_t base_seed = 0;
  int threads = 1;
  int bootstrap = 2000;  // replicates of the exponent fits
  // MM and RE games, started from BC on D or from scratch (the game's seed
  // and threads are set per trial); none: BC and the value estimates only.
  std::optional<walkers::GameConfig> game;
  std::vector<GameSpec> games = default_games();
  // The code target's D1: its first code_d1 demonstrations (the released
  // code's 2); its D2 is all of D.
  int code_d1 = 2;
  // Every seed's demonstrations are the first N of one pool (seed 0's
  // stream), not a fresh draw per seed.
  bool fixed_demonstrations = false;
  // Each trial's (mu, beta) calibrated on its own ensemble (oracles.hpp);
  // none: `oracles` as given.
  std::optional<walkers::OracleCalibration> calibration;
};

// Bins of the prefix weights' histogram per trial (Figure pdists).
inline constexpr int kPrefixBins = 20;

// One game of a trial: the returned policy's mean return over eval_episodes
// (the same episode seeds as BC's), its measured moment distance to the target
// (the IPM of game.hpp; trials.csv calls it <game>_ipm), the start's (round
// 0), the average iterate's return and distance, the oracle's (mu, beta) (RE
// games) and the learning curve.
struct WalkerGameOutcome {
  double game_return = 0, moment_distance = 0, start_moment_distance = 0;
  double average_return = 0, average_moment_distance = 0;
  walkers::OracleParams oracle;
  std::vector<walkers::GameRound> curve;
};

struct WalkerTrial {
  int n = 0, n1 = 0, seed = 0;
  double bc_return = 0;     // BC trained on all of D
  double bc_d1_return = 0;  // BC trained on D1 (the replayed policy): mean of its N_rep rollouts
  double value_d = 0;       // mean return of D
  double value_d2 = 0;      // mean return of D2
  std::array<double, 4> value_re{};     // H sum_i w_i r_i of the replay estimate, per oracle
  std::array<double, 4> prefix_mean{};  // mean prefix weight on the BC rollouts, per oracle
  // On the same BC rollouts, per oracle: Pearson's correlation of its prefix
  // weights with M_EXP's (Figure res, right) and the share of steps whose
  // weight falls in each of kPrefixBins equal bins of [0, 1] (Figure pdists).
  std::array<double, 4> prefix_correlation{};
  std::array<std::array<double, kPrefixBins>, 4> prefix_histogram{};
  std::vector<WalkerGameOutcome> games;  // in the experiment's `games` order
};

struct WalkerExperimentResult {
  double expert_return = 0, expert_return_std = 0;  // over truth_episodes in learner_env
  Interval expert_return_ci95;                      // mean.hpp's mean_with_ci
  std::vector<WalkerTrial> trials;                  // seed-major, then N in order
  double seconds = 0;
};

WalkerExperimentResult run_walker_experiment(const WalkerExperiment& experiment);

// The pieces run_walker_experiment is made of, for drivers that schedule and
// store trials themselves (walker_grid.hpp): J(pi^E) over truth_episodes in
// learner_env, and one (seed, N) trial. A trial depends only on (base seed,
// seed, N); its demonstrations are the first N of the seed's expert episodes.
walkers::ReturnStats expert_return_stats(const WalkerExperiment& experiment);
// What a driver keeps of a trial's finished games (walker_checkpoints.hpp):
// `load` gives game g's outcome if it was kept, `save` keeps it. A game's
// streams depend only on (base seed, seed, N), so a kept game need not be
// played again.
struct WalkerGameStore {
  std::function<std::optional<WalkerGameOutcome>(std::size_t game)> load;
  std::function<void(std::size_t game, const WalkerGameOutcome&)> save;
};
WalkerTrial run_walker_trial(const WalkerExperiment& experiment, int seed, int n,
                             const WalkerGameStore* store = nullptr);

// trials.csv's columns (with or without the games) and one trial's values in
// that order, without a newline; and curves.csv's header and one trial's rows
// (each line starting with `prefix`: the columns a driver puts first).
std::string walker_trials_header(const WalkerExperiment& experiment);
std::string walker_trial_fields(const WalkerExperiment& experiment, const WalkerTrial& trial);
// prefix.csv's columns after a driver's own (the grid's env,variant): n, seed,
// correlation_<oracle> and prefix_<oracle>_<bin> (WalkerTrial's prefix_*), and
// one trial's row of them without a newline.
std::string walker_prefix_header();
std::string walker_prefix_fields(const WalkerTrial& trial);
inline constexpr const char* kWalkerCurvesHeader =
    "n,seed,estimator,round,env_steps,ipm,true_return";
std::string walker_curve_rows(const WalkerExperiment& experiment, const WalkerTrial& trial,
                              const std::string& prefix);

// One seed's data for the phase portrait: the demonstrations, BC's rollouts
// (BC on D1) with their prefix weights under `oracle`, the replay estimate's
// weighted sample and, with a game, rollouts of RE's policy (that oracle).
struct PhaseData {
  std::vector<walkers::Trajectory> demos, bc_rollouts, d2, re_rollouts;
  std::vector<Eigen::VectorXd> bc_prefix, d2_prefix;
};
PhaseData phase_data(const WalkerExperiment& experiment, int n, int seed,
                     walkers::OracleKind oracle);

// trials.csv, curves.csv (with a game: n,seed,estimator,round,env_steps,ipm,
// true_return), summary.json (expert return with CI; per metric and N the mean
// with a 95% CI; fitted exponent of N with a bootstrap CI) and summary.md.
// `config` is stamped into summary.json.
nlohmann::json write_walker_results(const WalkerExperiment& experiment,
                                    const WalkerExperimentResult& result,
                                    const nlohmann::json& config,
                                    const std::filesystem::path& out_dir);

// phase.csv: kPhaseColumns, then obs_0,...,obs_{d-1} (panel demos, bc, d2
// or re; weight: the prefix weight P_t for bc, 1 - P_t for d2, 1 otherwise).
inline constexpr const char* kPhaseColumns = "panel,episode,t,weight";
void write_phase_csv(const PhaseData& data, const std::filesystem::path& path);

}  // namespace ilgap
