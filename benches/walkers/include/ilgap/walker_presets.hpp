#pragma once
// The walker experiments' presets: JSON files in benches/sweeps/walkers (the
// MuJoCo grid: paper, quick) and benches/sweeps/compass (the compass rate
// experiment: compass, quick), validated like the tabular sweep files
// (unknown fields and bad values are input errors naming the file and the
// field). The command line's overrides are applied on top.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/walkers/bc.hpp"
#include "ilgap/walkers/game.hpp"

namespace ilgap {

// The MuJoCo grid (walker_grid.hpp): environments x variants, each over ns x seeds.
struct WalkerPreset {
  std::vector<std::string> envs, variants;
  std::vector<int> ns;
  int seeds = 5;
  int horizon = 1000;  // the environments' step limit
  int ensemble = 5, n_rep = 20, eval_episodes = 10, truth_episodes = 50;
  walkers::BcConfig bc;
  walkers::GameConfig game;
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
  std::optional<std::string> bc_learner;            // ridge or mlp
  std::optional<int> bc_steps;                      // the MLP learner's training steps
  std::optional<std::string> discriminator;         // the games' discriminator: rff or mlp
};
void apply_overrides(WalkerPreset& preset, const PresetOverrides& overrides);
void apply_overrides(CompassPreset& preset, const PresetOverrides& overrides);

// The game's configuration as the result files record it.
nlohmann::json game_config_json(const walkers::GameConfig& game);
// rff or mlp (InputError otherwise).
walkers::DiscriminatorKind parse_discriminator(std::string_view name);

}  // namespace ilgap
