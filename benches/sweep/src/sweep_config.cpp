#include "ilgap/sweep_config.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/solve.hpp"

namespace ilgap {
namespace {

using nlohmann::json;

// A family point: every parameter of the family, by name.
std::vector<double> parse_theta(const json& value, const InstanceFamily& family,
                                const JsonLocation& where) {
  json_object(value, where);
  std::map<std::string, double> values;
  for (const auto& [name, number] : value.items())
    values[name] = json_number(number, where.member(name));
  try {
    return family_point(family, values);
  } catch (const InputError& e) {
    where.fail(e.what());
  }
}

// "states": 6 or [4, 8, 16] (each ≥ 1 and listed once; 0 in the scalar form: the default).
std::vector<int> int_or_int_list(const json& value, const JsonLocation& where) {
  if (!value.is_array()) return {json_int(value, where)};
  return json_int_list(value, where, 1);
}

// The grid's cells in canonical order (S, A, H, N as listed).
std::vector<InstanceParameters> grid_cells(const SweepGrid& grid) {
  std::vector<InstanceParameters> cells;
  for (const int states : grid.states)
    for (const int actions : grid.actions)
      for (const int h : grid.horizons)
        for (const int n : grid.n) cells.push_back({n, h, states, actions, grid.instance_seed});
  return cells;
}

SweepGrid parse_grid(const json& value, const JsonLocation& where, std::uint64_t seed,
                     const EstimatorOptions& options) {
  json_object(value, where);
  json_reject_unknown(
      value, {"instance", "family", "theta", "states", "actions", "instance_seed", "horizons", "n"},
      where);
  SweepGrid grid;
  if (value.contains("family")) {
    // A family point: its S and A are the family's, and it has no random parts.
    for (const auto* key : {"instance", "states", "actions", "instance_seed"})
      if (value.contains(key))
        where.member(key).fail("is not used with \"family\" (the family fixes it)");
    grid.instance = json_string(value["family"], where.member("family"));
    try {
      find_family(grid.instance);
    } catch (const InputError& e) {
      where.member("family").fail(e.what());
    }
    grid.theta = parse_theta(json_required(value, "theta", where), find_family(grid.instance),
                             where.member("theta"));
  } else {
    if (value.contains("theta")) where.member("theta").fail("needs \"family\"");
    grid.instance = json_string(json_required(value, "instance", where), where.member("instance"));
    const auto& names = instance_names();
    if (std::find(names.begin(), names.end(), grid.instance) == names.end())
      where.member("instance").fail(fmt::format("unknown instance '{}'", grid.instance));
    for (const auto& [key, axis] : {std::pair{"states", &grid.states}, {"actions", &grid.actions}})
      if (value.contains(key)) *axis = int_or_int_list(value[key], where.member(key));
    grid.instance_seed = seed;
    if (value.contains("instance_seed"))
      grid.instance_seed = json_seed(value["instance_seed"], where.member("instance_seed"));
  }
  grid.horizons =
      json_int_list(json_required(value, "horizons", where), where.member("horizons"), 1);
  grid.n = json_int_list(json_required(value, "n", where), where.member("n"), 1);
  // Build every cell's instance once now, so a bad parameter fails before any trial runs.
  for (const auto& cell : grid_cells(grid)) {
    const int h = cell.horizon, n = cell.n;
    try {
      build_mdp(grid_instance(grid, cell));
      require_dataset_fits("N", n, h);
      if (options.replay_rollouts > 0) require_dataset_fits("replay", options.replay_rollouts, h);
    } catch (const InputError& e) {
      const bool states_axis = grid.states.size() > 1, actions_axis = grid.actions.size() > 1;
      where.fail(fmt::format(
          "cell {}{}H = {}, N = {}: {}", states_axis ? fmt::format("S = {}, ", cell.states) : "",
          actions_axis ? fmt::format("A = {}, ", cell.actions) : "", h, n, e.what()));
    }
  }
  return grid;
}

// The learned oracles' settings (re-exp … re-max).
LearnedOracleOptions parse_oracle(const json& value, const JsonLocation& where) {
  json_object(value, where);
  json_reject_unknown(value, {"ensemble", "fallback", "prefix", "beta_fraction", "seed"}, where);
  LearnedOracleOptions oracle;
  if (value.contains("ensemble")) {
    oracle.ensemble = json_int(value["ensemble"], where.member("ensemble"));
    if (oracle.ensemble < 2)
      where.member("ensemble").fail(fmt::format("{} members; at least 2", oracle.ensemble));
  }
  const auto named = [&](const char* key, auto parse, auto& field) {
    if (!value.contains(key)) return;
    try {
      field = parse(json_string(value[key], where.member(key)));
    } catch (const InputError& e) {
      where.member(key).fail(e.what());
    }
  };
  named("fallback", parse_ensemble_fallback, oracle.fallback);
  named("prefix", parse_prefix_rule, oracle.rule);
  if (value.contains("beta_fraction")) {
    oracle.beta_fraction = json_number(value["beta_fraction"], where.member("beta_fraction"));
    if (!(oracle.beta_fraction > 0.0))
      where.member("beta_fraction").fail(fmt::format("{} must be positive", oracle.beta_fraction));
  }
  if (value.contains("seed")) oracle.seed = json_seed(value["seed"], where.member("seed"));
  return oracle;
}

EstimatorOptions parse_options(const json& value, const JsonLocation& where) {
  json_object(value, where);
  json_reject_unknown(
      value,
      {"split", "replay", "replay_seed", "re_second_term", "bc_fallback", "re_target", "oracle"},
      where);
  EstimatorOptions options;
  if (value.contains("split")) {
    options.split = json_number(value["split"], where.member("split"));
    if (!(options.split > 0.0 && options.split < 1.0))
      where.member("split").fail(fmt::format("{} is not in (0, 1)", options.split));
  }
  if (value.contains("replay")) {
    const auto& replay = value["replay"];
    if (replay.is_string()) {
      if (replay.get<std::string>() != "exact")
        where.member("replay").fail(
            fmt::format("expected \"exact\" or a number of rollouts, got {}", quoted_json(replay)));
    } else {
      options.replay_rollouts = json_int(replay, where.member("replay"));
      if (options.replay_rollouts < 1)
        where.member("replay").fail("the number of rollouts must be at least 1");
    }
  }
  if (value.contains("replay_seed"))
    options.replay_seed = json_seed(value["replay_seed"], where.member("replay_seed"));
  if (value.contains("re_second_term")) {
    const auto term = json_string(value["re_second_term"], where.member("re_second_term"));
    if (term != "d2" && term != "all")
      where.member("re_second_term").fail(fmt::format("'{}' is not d2 or all", term));
    options.second_term = term == "all" ? SecondTerm::all : SecondTerm::d2;
  }
  if (value.contains("bc_fallback")) {
    const auto& fallback = value["bc_fallback"];
    if (fallback.is_string()) {
      if (fallback.get<std::string>() != "uniform")
        where.member("bc_fallback")
            .fail(fmt::format("expected \"uniform\" or an action, got {}", quoted_json(fallback)));
    } else {
      options.fallback.fixed_action = json_int(fallback, where.member("bc_fallback"));
      if (options.fallback.fixed_action < 0)
        where.member("bc_fallback").fail("an action must be non-negative");
    }
  }
  if (value.contains("re_target")) {
    const auto where_target = where.member("re_target");
    try {
      options.target = parse_replay_target(json_string(value["re_target"], where_target));
    } catch (const InputError& e) {
      where_target.fail(e.what());
    }
  }
  if (value.contains("oracle"))
    options.oracle = parse_oracle(value["oracle"], where.member("oracle"));
  return options;
}

}  // namespace

InstanceSpec grid_instance(const SweepGrid& grid, const InstanceParameters& cell) {
  if (!grid.theta.empty())
    return build_family_instance(find_family(grid.instance), grid.theta, cell.n, cell.horizon);
  return make_instance(grid.instance,
                       {cell.n, cell.horizon, cell.states, cell.actions, grid.instance_seed});
}

SweepHeader read_sweep_header(const json& document, const JsonLocation& root) {
  SweepHeader header;
  header.name = json_string(json_required(document, "name", root), root.member("name"));
  if (document.contains("description"))
    header.description = json_string(document["description"], root.member("description"));
  header.seed = json_seed(json_required(document, "seed", root), root.member("seed"));
  header.trials = json_int(json_required(document, "trials", root), root.member("trials"));
  if (header.trials < 1)
    root.member("trials").fail(fmt::format("{} must be at least 1", header.trials));
  return header;
}

SweepConfig parse_sweep_config(const json& document, const std::string& source) {
  const JsonLocation root{source, ""};
  if (!document.is_object()) json_expected(root, "an object", document);
  json_reject_unknown(document,
                      {"name", "description", "seed", "trials", "estimators", "options",
                       "lp_solver", "delta", "grids"},
                      root);
  SweepConfig config;
  static_cast<SweepHeader&>(config) = read_sweep_header(document, root);
  const auto where_estimators = root.member("estimators");
  const auto& estimators = json_array(json_required(document, "estimators", root), where_estimators,
                                      "a list of estimator names");
  if (estimators.empty()) where_estimators.fail("expected at least one estimator");
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    try {
      config.estimators.push_back(parse_algorithm(json_string(estimators[i], where_estimators[i])));
    } catch (const InputError& e) {
      where_estimators[i].fail(e.what());
    }
  }
  json_reject_duplicates(estimators, where_estimators);
  if (document.contains("options"))
    config.options = parse_options(document["options"], root.member("options"));
  if (document.contains("lp_solver")) {
    config.lp_solver = json_string(document["lp_solver"], root.member("lp_solver"));
    constexpr std::array kSolvers{"auto", "clp", "staircase-ipm", "staircase-ipm-sparse"};
    if (std::find(kSolvers.begin(), kSolvers.end(), config.lp_solver) == kSolvers.end())
      root.member("lp_solver")
          .fail(fmt::format("'{}' is not auto, clp, staircase-ipm or staircase-ipm-sparse",
                            config.lp_solver));
  }
  if (document.contains("delta")) {
    config.delta = json_number(document["delta"], root.member("delta"));
    if (!(config.delta > 0.0 && config.delta < 1.0))
      root.member("delta").fail(fmt::format("{} is not in (0, 1)", config.delta));
  }
  const auto where_grids = root.member("grids");
  const auto& grids =
      json_array(json_required(document, "grids", root), where_grids, "a list of grids");
  if (grids.empty()) where_grids.fail("expected at least one grid");
  for (std::size_t i = 0; i < grids.size(); ++i)
    config.grids.push_back(parse_grid(grids[i], where_grids[i], config.seed, config.options));
  config.document = document;
  // Stamped even where the default is taken.
  config.document["lp_solver"] = config.lp_solver;
  config.document["delta"] = config.delta;
  return config;
}

std::filesystem::path resolve_preset(const std::string& preset_or_path,
                                     const std::filesystem::path& preset_dir) {
  const bool is_file =
      preset_or_path.ends_with(".json") || preset_or_path.find('/') != std::string::npos;
  const std::filesystem::path path =
      is_file ? std::filesystem::path(preset_or_path) : preset_dir / (preset_or_path + ".json");
  if (!is_file && !std::filesystem::exists(path)) {
    std::string known;
    for (const auto& name : preset_names(preset_dir)) known += (known.empty() ? "" : ", ") + name;
    throw InputError(fmt::format("unknown preset '{}' (known: {}; or give a path to a .json file)",
                                 preset_or_path, known));
  }
  return path;
}

SweepConfig load_sweep_config(const std::string& preset_or_path,
                              const std::filesystem::path& preset_dir) {
  const std::filesystem::path path = resolve_preset(preset_or_path, preset_dir);
  return parse_sweep_config(read_json_file(path), path.string());
}

std::vector<std::string> preset_names(const std::filesystem::path& preset_dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(preset_dir, error))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

LpSolverKind cell_lp_solver(const SweepConfig& config, const TabularMDP& mdp) {
  return lp_solver_kind(config.lp_solver, mdp);
}

std::vector<SweepCell> sweep_cells(const SweepConfig& config) {
  std::vector<SweepCell> cells;
  for (std::size_t g = 0; g < config.grids.size(); ++g)
    for (const auto& parameters : grid_cells(config.grids[g]))
      cells.push_back({static_cast<int>(g), parameters});
  return cells;
}

}  // namespace ilgap
