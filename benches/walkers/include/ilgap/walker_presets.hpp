#pragma once
// The walker experiments' presets: JSON files in benches/sweeps/walkers (the
// MuJoCo grid: paper, quick) and benches/sweeps/compass (the compass rate
// experiment: compass, quick), validated like the tabular sweep files
// (unknown fields and bad values are input errors naming the file and the
// field). The command line's overrides are applied on top.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/walker_experiment.hpp"
#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/game.hpp"

namespace ilgap {

// One (environment, variant) cell of a MuJoCo grid with its own N values and seeds.
struct WalkerCellSpec {
  std::string env, variant;
  std::vector<int> ns;
  int seeds = 0;
};

// The MuJoCo grid (walker_grid.hpp): environments x variants, each over ns x
// seeds, or the listed cells ("cells": a subset with their own ns and seeds).
struct WalkerPreset {
  std::vector<std::string> envs, variants;
  std::vector<int> ns;
  int seeds = 5;
  int horizon = 1000;  // the environments' step limit
  int ensemble = 5, n_rep = 20, eval_episodes = 10, truth_episodes = 50;
  walkers::BcConfig bc;
  walkers::GameConfig game;
  // "game_by_env": an environment's own game (its members over "game"'s).
  std::map<std::string, walkers::GameConfig> env_games;
  std::vector<GameSpec> games = default_games();  // "games": names as game_name's
  int code_d1 = 2;                                // |D1| of the code target
  // "demonstrations": "fixed": every seed's D is the first N trajectories of
  // one pool (the paper's runs reuse the first N); "fresh" (default): D is
  // drawn anew per seed.
  bool fixed_demonstrations = false;
  bool scalar_noise = false;  // "noise_form": "scalar" or "per_dimension" (default)
  // "noisy_experts": {env: file under the walker data}: the expert of that
  // env's noisy cells (one trained under the noise), not the standard one.
  std::map<std::string, std::string> noisy_experts;
  std::optional<walkers::OracleCalibration> calibration;  // "oracle_calibration"
  const walkers::GameConfig& game_for(const std::string& env) const;
  // The grid's cells in order: "cells" if given, else envs x variants.
  std::vector<WalkerCellSpec> cells;
  std::vector<WalkerCellSpec> grid() const;
};

// The compass rate experiment (walker_experiment.hpp) on one variant.
struct CompassPreset {
  std::vector<int> ns;
  int seeds = 100;
  std::string variant = "standard";
  int ensemble = 5, n_rep = 50, eval_episodes = 20, truth_episodes = 2000, bootstrap = 2000;
  double split = 0.5;
  walkers::BcConfig bc;
  walkers::GameConfig game;
  std::vector<GameSpec> games = default_games();          // "games", as WalkerPreset's
  int code_d1 = 2;                                        // |D1| of the code target
  std::optional<walkers::OracleCalibration> calibration;  // "oracle_calibration"
};

// A preset's name in `preset_dir`, or a path to a .json file.
WalkerPreset load_walker_preset(const std::string& preset_or_path,
                                const std::filesystem::path& preset_dir);
CompassPreset load_compass_preset(const std::string& preset_or_path,
                                  const std::filesystem::path& preset_dir);
// `source` names the document in errors.
WalkerPreset parse_walker_preset(const nlohmann::json& document, const std::string& source);
CompassPreset parse_compass_preset(const nlohmann::json& document, const std::string& source);

// What the command line may override; unset fields keep the preset's values.
struct PresetOverrides {
  std::vector<std::string> envs, variants;  // walker presets only
  std::vector<int> ns;
  std::optional<int> seeds, rounds, rollouts, ars_iterations;
  std::optional<double> step_size;
  std::optional<std::string> variant, bc_features;  // compass presets only
  std::optional<std::string> start, output;         // the games' GameStart, GameOutput
  std::optional<std::string> re_target;             // walker presets: every RE game's target
  std::optional<std::string> bc_learner;            // ridge or mlp
  std::optional<int> bc_steps;                      // the MLP learner's training steps
  std::optional<std::string> discriminator;         // the games' discriminator (set_discriminator)
  std::optional<std::string> policy_player;         // the games' policy player: ars or sac
  std::optional<std::string> demonstrations;        // walker presets: fresh or fixed
  std::optional<std::string> noise_form;            // walker presets: per_dimension or scalar
};
void apply_overrides(WalkerPreset& preset, const PresetOverrides& overrides);
void apply_overrides(CompassPreset& preset, const PresetOverrides& overrides);
// The overrides that are set, by field name, and back (InputError naming
// `source` for a malformed document): how a shard records them.
nlohmann::json overrides_json(const PresetOverrides& overrides);
PresetOverrides parse_overrides_json(const nlohmann::json& document, const std::string& source);

// The game's configuration as the result files record it.
nlohmann::json game_config_json(const walkers::GameConfig& game);
// A game's discriminator by name: "fourier" (the ball over bounded Fourier
// features), "saturated" (the ball over features with a saturated linear
// part) or "mlp" (the paper's network; rounds measured on the Fourier ball).
// InputError otherwise.
void set_discriminator(walkers::GameConfig& game, std::string_view name);

}  // namespace ilgap
