#pragma once
// Sweep configurations: presets in benches/sweeps/*.json or a user's file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/estimators.hpp"
#include "ilgap/families.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/staircase_ipm.hpp"

namespace ilgap {

// One grid: an instance family over state counts × action counts × horizons ×
// numbers of trajectories.
struct SweepGrid {
  std::string instance;  // a named instance, or with `theta` a family (ilgap/families.hpp)
  // The S and A axes ("states": 6 or [4, 8, 16]); {0}: the instance's default.
  std::vector<int> states{0}, actions{0};
  std::uint64_t instance_seed = 0;
  std::vector<double> theta;  // the family point; empty for a named instance
  std::vector<int> horizons, n;
};

// The grid's instance at one cell (its S, A, H and N; the seed is the grid's):
// make_instance for a named instance, build_family_instance for a family point.
InstanceSpec grid_instance(const SweepGrid& grid, const InstanceParameters& cell);

// The fields every sweep configuration opens with, tabular or linear.
struct SweepHeader {
  std::string name, description;
  std::uint64_t seed = 0;
  int trials = 0;
};
// Reads them from `document` (InputError naming the field); other fields are the caller's.
SweepHeader read_sweep_header(const nlohmann::json& document, const JsonLocation& root);

struct SweepConfig : SweepHeader {
  std::vector<Algorithm> estimators;
  EstimatorOptions options;
  // MM and RE's LP solver, as lp_solver_kind (solve.hpp) names it: "auto"
  // (choose_lp_solver's size rule, cell by cell), "clp", "staircase-ipm" or
  // "staircase-ipm-sparse". The resolved document always holds it.
  std::string lp_solver = "auto";
  // The confidence of the theorems' bounds the summary checks (δ ∈ (0, 1)).
  double delta = 0.1;
  std::vector<SweepGrid> grids;
  nlohmann::json document;  // the configuration as resolved (stamped on every output)
};

// Parses a configuration; `source` names it in errors (InputError naming the field).
SweepConfig parse_sweep_config(const nlohmann::json& document, const std::string& source);
// A preset name (a file in `preset_dir`) or a path to a JSON file.
// The file a preset names: a path (ending in .json or holding a '/') as given,
// otherwise PRESET_DIR/NAME.json; InputError listing the known names if none.
// The tabular, linear and walker presets are all found this way.
std::filesystem::path resolve_preset(const std::string& preset_or_path,
                                     const std::filesystem::path& preset_dir);
SweepConfig load_sweep_config(const std::string& preset_or_path,
                              const std::filesystem::path& preset_dir);
// Preset names found in `preset_dir`, sorted.
std::vector<std::string> preset_names(const std::filesystem::path& preset_dir);

// One (grid, H, N) cell with its instance parameters.
struct SweepCell {
  int grid = 0;
  InstanceParameters parameters;
};
// The solver `config.lp_solver` stands for on one cell's MDP.
LpSolverKind cell_lp_solver(const SweepConfig& config, const TabularMDP& mdp);

// Cells in canonical order: grid, then S, A, H and N as listed.
std::vector<SweepCell> sweep_cells(const SweepConfig& config);

}  // namespace ilgap
