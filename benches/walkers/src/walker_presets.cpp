#include "ilgap/walker_presets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <optional>
#include <type_traits>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/walker_setup.hpp"

namespace ilgap {

namespace {

using nlohmann::json;
namespace w = walkers;

int at_least(const json& object, std::string_view key, const JsonLocation& where, int minimum) {
  const int v = json_int(json_required(object, key, where), where.member(key));
  if (v < minimum) where.member(key).fail(fmt::format("{} must be at least {}", v, minimum));
  return v;
}

double positive(const json& object, std::string_view key, const JsonLocation& where) {
  const double v = json_number(json_required(object, key, where), where.member(key));
  if (!(v > 0)) where.member(key).fail(fmt::format("{} must be positive", v));
  return v;
}

// Optional members keep `value` when absent.
template <std::integral Int>
void optional_int(const json& object, std::string_view key, const JsonLocation& where, int minimum,
                  Int& value) {
  if (object.contains(key)) value = at_least(object, key, where, minimum);
}
void optional_bool(const json& object, std::string_view key, const JsonLocation& where,
                   bool& value) {
  if (!object.contains(key)) return;
  const json& member = object[std::string(key)];
  if (!member.is_boolean()) json_expected(where.member(key), "true or false", member);
  value = member.get<bool>();
}
void optional_positive(const json& object, std::string_view key, const JsonLocation& where,
                       double& value) {
  if (object.contains(key)) value = positive(object, key, where);
}

// A list of names, each checked by `check` (which throws InputError).
template <typename Check>
std::vector<std::string> names_of(const json& object, std::string_view key,
                                  const JsonLocation& where, Check check) {
  const auto here = where.member(key);
  const auto& values = json_array(json_required(object, key, where), here, "a list of names");
  if (values.empty()) here.fail("expected at least one name");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < values.size(); ++i) {
    names.push_back(json_string(values[i], here[i]));
    try {
      check(names.back());
    } catch (const InputError& e) {
      here[i].fail(e.what());
    }
  }
  json_reject_duplicates(values, here);
  return names;
}

w::BcConfig parse_bc(const json& value, const JsonLocation& where) {
  json_object(value, where);
  json_reject_unknown(value, {"learner", "features", "n_fourier", "ridge", "mlp"}, where);
  w::BcConfig bc;
  if (value.contains("learner")) {
    try {
      bc.learner = parse_bc_learner(json_string(value["learner"], where.member("learner")));
    } catch (const InputError& e) {
      where.member("learner").fail(e.what());
    }
  }
  if (value.contains("mlp")) {
    const auto here = where.member("mlp");
    const json& mlp = value["mlp"];
    json_object(mlp, here);
    json_reject_unknown(mlp, {"width", "depth", "steps", "batch", "learning_rate"}, here);
    optional_int(mlp, "width", here, 1, bc.mlp.width);
    optional_int(mlp, "depth", here, 0, bc.mlp.depth);
    optional_int(mlp, "steps", here, 0, bc.mlp.steps);
    optional_int(mlp, "batch", here, 1, bc.mlp.batch);
    optional_positive(mlp, "learning_rate", here, bc.mlp.learning_rate);
  }
  try {
    bc.features = parse_bc_features(
        json_string(json_required(value, "features", where), where.member("features")));
  } catch (const InputError& e) {
    where.member("features").fail(e.what());
  }
  bc.n_fourier = at_least(value, "n_fourier", where, 1);
  bc.ridge = positive(value, "ridge", where);
  return bc;
}

// The SAC player's settings, every member optional (sac.hpp's defaults).
void parse_sac(const json& sac, const JsonLocation& where, w::GameConfig& g) {
  json_object(sac, where);
  json_reject_unknown(
      sac,
      {"width", "depth", "round_steps", "batch", "learning_rate", "train_freq", "gradient_steps",
       "gamma", "tau", "learning_starts", "buffer_size", "optimistic", "schedule"},
      where);
  w::SacConfig& c = g.sac;
  optional_int(sac, "width", where, 1, c.width);
  optional_int(sac, "depth", where, 1, c.depth);
  optional_int(sac, "round_steps", where, 1, g.sac_round_steps);
  optional_int(sac, "learning_starts", where, 0, c.learning_starts);
  optional_int(sac, "buffer_size", where, 1, c.buffer_size);
  optional_int(sac, "batch", where, 1, c.batch);
  optional_int(sac, "train_freq", where, 1, c.train_freq);
  optional_int(sac, "gradient_steps", where, 0, c.gradient_steps);
  optional_positive(sac, "learning_rate", where, c.learning_rate);
  optional_positive(sac, "tau", where, c.tau);
  if (c.tau > 1) where.member("tau").fail(fmt::format("{} exceeds 1", c.tau));
  if (sac.contains("gamma")) {
    c.gamma = json_number(sac["gamma"], where.member("gamma"));
    if (!(c.gamma >= 0 && c.gamma <= 1)) where.member("gamma").fail("must be in [0, 1]");
  }
  optional_bool(sac, "optimistic", where, c.optimistic);
  if (sac.contains("schedule")) {
    const std::string schedule = json_string(sac["schedule"], where.member("schedule"));
    if (schedule != "linear" && schedule != "constant")
      where.member("schedule").fail(
          fmt::format("unknown schedule \"{}\" (linear or constant)", schedule));
    c.linear_schedule = schedule == "linear";
  }
}

// Every member optional: absent ones keep GameConfig's defaults.
w::GameConfig parse_game(const json& value, const JsonLocation& where) {
  json_object(value, where);
  json_reject_unknown(
      value,
      {"start", "output", "policy_player", "sac", "discriminator", "mlp", "max_env_steps", "rounds",
       "ars_iterations", "directions", "top", "step_size", "noise", "discriminator_step",
       "optimistic", "n_features", "lengthscale", "rollouts"},
      where);
  w::GameConfig g;
  const auto named = [&](std::string_view key, auto set) {
    if (!value.contains(key)) return;
    try {
      set(json_string(value[std::string(key)], where.member(key)));
    } catch (const InputError& e) {
      where.member(key).fail(e.what());
    }
  };
  named("start", [&](const std::string& name) { g.start = w::parse_game_start(name); });
  named("output", [&](const std::string& name) { g.output = w::parse_game_output(name); });
  named("discriminator", [&](const std::string& name) { set_discriminator(g, name); });
  named("policy_player", [&](const std::string& name) { g.player = w::parse_policy_player(name); });
  if (value.contains("max_env_steps")) {
    const double steps = json_number(value["max_env_steps"], where.member("max_env_steps"));
    if (!(steps >= 0 && steps <= 1e12 && steps == std::floor(steps)))
      where.member("max_env_steps").fail("must be a whole number of steps (0: no budget)");
    g.max_env_steps = static_cast<long long>(steps);
  }
  if (value.contains("mlp")) {
    const auto here = where.member("mlp");
    const json& mlp = value["mlp"];
    json_object(mlp, here);
    json_reject_unknown(
        mlp,
        {"width", "depth", "steps", "batch", "learning_rate", "penalty_weight", "penalty_target"},
        here);
    optional_int(mlp, "width", here, 1, g.mlp.width);
    optional_int(mlp, "depth", here, 0, g.mlp.depth);
    optional_int(mlp, "steps", here, 0, g.mlp.steps);
    optional_int(mlp, "batch", here, 1, g.mlp.batch);
    optional_positive(mlp, "learning_rate", here, g.mlp.learning_rate);
    optional_positive(mlp, "penalty_weight", here, g.mlp.penalty_weight);
    optional_positive(mlp, "penalty_target", here, g.mlp.penalty_target);
  }
  if (value.contains("sac")) parse_sac(value["sac"], where.member("sac"), g);
  optional_int(value, "rounds", where, 0, g.rounds);
  optional_int(value, "ars_iterations", where, 1, g.ars_iterations);
  optional_int(value, "directions", where, 1, g.directions);
  optional_int(value, "top", where, 1, g.top);
  if (g.top > g.directions)
    where.member("top").fail(fmt::format("{} exceeds directions = {}", g.top, g.directions));
  optional_positive(value, "step_size", where, g.step_size);
  optional_positive(value, "noise", where, g.noise);
  optional_positive(value, "discriminator_step", where, g.discriminator_step);
  optional_bool(value, "optimistic", where, g.optimistic);
  optional_int(value, "n_features", where, 1, g.n_features);
  if (value.contains("lengthscale")) {
    g.lengthscale = json_number(value["lengthscale"], where.member("lengthscale"));
    if (g.lengthscale < 0)
      where.member("lengthscale").fail("must be non-negative (0: the default)");
  }
  optional_int(value, "rollouts", where, 1, g.rollouts);
  if (g.player == w::PolicyPlayer::sac && g.start != w::GameStart::scratch)
    where.member("policy_player")
        .fail("the SAC player starts from scratch: needs \"start\": \"scratch\"");
  return g;
}

json read_preset(const std::string& preset_or_path, const std::filesystem::path& preset_dir,
                 std::string& source) {
  const std::filesystem::path path = resolve_preset(preset_or_path, preset_dir);
  source = path.string();
  return read_json_file(path);
}

// The fields the walker and compass presets share: the grid of N and seeds,
// the learners' sizes and budgets, BC, the game, the games played and the
// oracles' calibration.
template <class Preset>
void parse_shared_fields(const json& document, const JsonLocation& root, Preset& p) {
  p.ns = json_int_list(json_required(document, "ns", root), root.member("ns"), 2,
                       " (need N >= 2 to split D into D1 and D2)");
  p.seeds = at_least(document, "seeds", root, 1);
  p.ensemble = at_least(document, "ensemble", root, 2);
  p.n_rep = at_least(document, "n_rep", root, 1);
  p.eval_episodes = at_least(document, "eval_episodes", root, 1);
  p.truth_episodes = at_least(document, "truth_episodes", root, 2);
  p.bc = parse_bc(json_required(document, "bc", root), root.member("bc"));
  p.game = parse_game(json_required(document, "game", root), root.member("game"));
  if (document.contains("games")) {
    p.games.clear();
    for (const auto& name :
         names_of(document, "games", root, [](const std::string& name) { parse_game_name(name); }))
      p.games.push_back(parse_game_name(name));
  }
  optional_int(document, "code_d1", root, 1, p.code_d1);
  if (document.contains("oracle_calibration")) {
    const auto here = root.member("oracle_calibration");
    const json& c = document["oracle_calibration"];
    json_object(c, here);
    json_reject_unknown(c, {"quantile", "beta_fraction"}, here);
    w::OracleCalibration rule;
    rule.quantile = positive(c, "quantile", here);
    if (rule.quantile >= 1)
      here.member("quantile").fail(fmt::format("{} must be below 1", rule.quantile));
    rule.beta_fraction = positive(c, "beta_fraction", here);
    p.calibration = rule;
  }
}

}  // namespace

WalkerPreset parse_walker_preset(const json& document, const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(document,
                      {"name",
                       "description",
                       "envs",
                       "variants",
                       "ns",
                       "seeds",
                       "horizon",
                       "ensemble",
                       "n_rep",
                       "eval_episodes",
                       "truth_episodes",
                       "bc",
                       "game",
                       "game_by_env",
                       "games",
                       "code_d1",
                       "oracle_calibration",
                       "cells",
                       "demonstrations",
                       "noise_form",
                       "noisy_experts"},
                      root);
  WalkerPreset p;
  p.envs = names_of(document, "envs", root, [](const std::string& name) { w::parse_task(name); });
  p.variants =
      names_of(document, "variants", root, [](const std::string& name) { check_variant(name); });
  p.horizon = at_least(document, "horizon", root, 1);
  parse_shared_fields(document, root, p);
  if (document.contains("game_by_env")) {
    // Each environment's members replace those of "game" (e.g. ARS's step size).
    const auto here = root.member("game_by_env");
    const json& by_env = document["game_by_env"];
    json_object(by_env, here);
    for (const auto& [env, members] : by_env.items()) {
      try {
        w::parse_task(env);
      } catch (const InputError& e) {
        here.member(env).fail(e.what());
      }
      json_object(members, here.member(env));
      json merged = document["game"];
      merged.update(members);
      p.env_games[env] = parse_game(merged, here.member(env));
    }
  }
  const auto choice = [&](std::string_view key, std::string_view no, std::string_view yes) {
    if (!document.contains(key)) return false;
    const std::string name = json_string(document[std::string(key)], root.member(key));
    if (name != no && name != yes)
      root.member(key).fail(fmt::format("unknown value '{}' ({}, {})", name, no, yes));
    return name == yes;
  };
  p.fixed_demonstrations = choice("demonstrations", "fresh", "fixed");
  p.scalar_noise = choice("noise_form", "per_dimension", "scalar");
  if (document.contains("noisy_experts")) {
    const auto here = root.member("noisy_experts");
    const json& experts = document["noisy_experts"];
    json_object(experts, here);
    for (const auto& [env, file] : experts.items()) {
      if (std::find(p.envs.begin(), p.envs.end(), env) == p.envs.end())
        here.member(env).fail("not one of the preset's envs");
      p.noisy_experts[env] = json_string(file, here.member(env));
    }
  }
  if (document.contains("cells")) {
    const auto here = root.member("cells");
    const auto& cells = json_array(document["cells"], here, "a list of cells");
    if (cells.empty()) here.fail("expected at least one cell");
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto at = here[i];
      json_object(cells[i], at);
      json_reject_unknown(cells[i], {"env", "variant", "ns", "seeds"}, at);
      WalkerCellSpec c;
      c.env = json_string(json_required(cells[i], "env", at), at.member("env"));
      c.variant = json_string(json_required(cells[i], "variant", at), at.member("variant"));
      if (std::find(p.envs.begin(), p.envs.end(), c.env) == p.envs.end())
        at.member("env").fail("not one of the preset's envs");
      if (std::find(p.variants.begin(), p.variants.end(), c.variant) == p.variants.end())
        at.member("variant").fail("not one of the preset's variants");
      c.ns = cells[i].contains("ns") ? json_int_list(cells[i]["ns"], at.member("ns"), 2,
                                                     " (need N >= 2 to split D into D1 and D2)")
                                     : p.ns;
      c.seeds = p.seeds;
      optional_int(cells[i], "seeds", at, 1, c.seeds);
      for (const auto& other : p.cells)
        if (other.env == c.env && other.variant == c.variant) at.fail("a repeated cell");
      p.cells.push_back(c);
    }
  }
  return p;
}

CompassPreset parse_compass_preset(const json& document, const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(document,
                      {"name", "description", "ns", "seeds", "variant", "ensemble", "n_rep",
                       "eval_episodes", "truth_episodes", "bootstrap", "split", "bc", "game",
                       "games", "code_d1", "oracle_calibration"},
                      root);
  CompassPreset p;
  p.variant = json_string(json_required(document, "variant", root), root.member("variant"));
  try {
    check_variant(p.variant);
  } catch (const InputError& e) {
    root.member("variant").fail(e.what());
  }
  p.bootstrap = at_least(document, "bootstrap", root, 1);
  p.split = positive(document, "split", root);
  if (p.split >= 1) root.member("split").fail(fmt::format("{} must be below 1", p.split));
  parse_shared_fields(document, root, p);
  return p;
}

WalkerPreset load_walker_preset(const std::string& preset_or_path,
                                const std::filesystem::path& preset_dir) {
  std::string source;
  const json document = read_preset(preset_or_path, preset_dir, source);
  return parse_walker_preset(document, source);
}

CompassPreset load_compass_preset(const std::string& preset_or_path,
                                  const std::filesystem::path& preset_dir) {
  std::string source;
  const json document = read_preset(preset_or_path, preset_dir, source);
  return parse_compass_preset(document, source);
}

namespace {

// The command-line lists obey the rules of the preset lists they replace.
void check_override_lists(const PresetOverrides& o) {
  for (std::size_t i = 0; i < o.ns.size(); ++i)
    if (o.ns[i] < 2)
      throw InputError(
          fmt::format("--ns: N = {} (need N >= 2 to split D into D1 and D2)", o.ns[i]));
  json_reject_duplicates(json(o.ns), {"--ns", ""});
  json_reject_duplicates(json(o.envs), {"--envs", ""});
  json_reject_duplicates(json(o.variants), {"--variants", ""});
}

}  // namespace

namespace {

void apply_game_overrides(w::GameConfig& g, const PresetOverrides& o) {
  if (o.rounds) g.rounds = *o.rounds;
  if (o.rollouts) g.rollouts = *o.rollouts;
  if (o.ars_iterations) g.ars_iterations = *o.ars_iterations;
  if (o.step_size) g.step_size = *o.step_size;
  if (o.start) g.start = w::parse_game_start(*o.start);
  if (o.output) g.output = w::parse_game_output(*o.output);
  if (o.discriminator) set_discriminator(g, *o.discriminator);
  if (o.policy_player) g.player = w::parse_policy_player(*o.policy_player);
  if (g.player == w::PolicyPlayer::sac && g.start != w::GameStart::scratch)
    throw InputError("--policy-player sac: the SAC player starts from scratch (--start scratch)");
}

}  // namespace

void apply_overrides(WalkerPreset& p, const PresetOverrides& o) {
  check_override_lists(o);
  if (!o.envs.empty()) p.envs = o.envs;
  if (!o.variants.empty()) p.variants = o.variants;
  if (!o.ns.empty()) p.ns = o.ns;
  if (o.seeds) p.seeds = *o.seeds;
  for (const auto& env : o.envs) w::parse_task(env);
  for (const auto& variant : o.variants) check_variant(variant);
  // Listed cells keep those of the chosen envs and variants, with the overridden ns and seeds.
  std::vector<WalkerCellSpec> kept;
  for (WalkerCellSpec c : p.cells) {
    if (std::find(p.envs.begin(), p.envs.end(), c.env) == p.envs.end() ||
        std::find(p.variants.begin(), p.variants.end(), c.variant) == p.variants.end())
      continue;
    if (!o.ns.empty()) c.ns = o.ns;
    if (o.seeds) c.seeds = *o.seeds;
    kept.push_back(c);
  }
  if (!p.cells.empty() && kept.empty())
    throw InputError("--envs/--variants: none of the preset's cells is left");
  p.cells = kept;
  apply_game_overrides(p.game, o);
  if (o.bc_learner) p.bc.learner = parse_bc_learner(*o.bc_learner);
  if (o.bc_steps) p.bc.mlp.steps = *o.bc_steps;
  if (o.demonstrations) p.fixed_demonstrations = *o.demonstrations == "fixed";
  if (o.noise_form) p.scalar_noise = *o.noise_form == "scalar";
  for (auto& [env, game] : p.env_games) apply_game_overrides(game, o);
  if (o.re_target) {
    // Every RE game plays against that target (duplicates dropped, order kept).
    const w::ReplayTarget target = w::parse_replay_target(*o.re_target);
    std::vector<GameSpec> games;
    for (GameSpec g : p.games) {
      if (g.replay) g.target = target;
      if (std::none_of(games.begin(), games.end(),
                       [&](const GameSpec& h) { return game_name(h) == game_name(g); }))
        games.push_back(g);
    }
    p.games = games;
  }
}

namespace {

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

// Every field of the overrides, by name (const or not).
template <class Overrides, class Visit>
void each_override(Overrides& o, const Visit& visit) {
  visit("envs", o.envs);
  visit("variants", o.variants);
  visit("ns", o.ns);
  visit("seeds", o.seeds);
  visit("rounds", o.rounds);
  visit("rollouts", o.rollouts);
  visit("ars_iterations", o.ars_iterations);
  visit("step_size", o.step_size);
  visit("variant", o.variant);
  visit("bc_features", o.bc_features);
  visit("start", o.start);
  visit("output", o.output);
  visit("re_target", o.re_target);
  visit("bc_learner", o.bc_learner);
  visit("bc_steps", o.bc_steps);
  visit("discriminator", o.discriminator);
  visit("policy_player", o.policy_player);
  visit("demonstrations", o.demonstrations);
  visit("noise_form", o.noise_form);
}

}  // namespace

json overrides_json(const PresetOverrides& overrides) {
  json document = json::object();
  each_override(overrides, [&](const char* key, const auto& value) {
    if constexpr (is_optional<std::decay_t<decltype(value)>>::value) {
      if (value) document[key] = *value;
    } else if (!value.empty()) {
      document[key] = value;
    }
  });
  return document;
}

PresetOverrides parse_overrides_json(const json& document, const std::string& source) {
  PresetOverrides overrides;
  try {
    each_override(overrides, [&](const char* key, auto& value) {
      using T = std::decay_t<decltype(value)>;
      if (!document.contains(key)) return;
      if constexpr (is_optional<T>::value)
        value = document.at(key).get<typename T::value_type>();
      else
        document.at(key).get_to(value);
    });
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: overrides: {}", source, e.what()));
  }
  return overrides;
}

std::vector<WalkerCellSpec> WalkerPreset::grid() const {
  if (!cells.empty()) return cells;
  std::vector<WalkerCellSpec> all;
  for (const auto& env : envs)
    for (const auto& variant : variants) all.push_back({env, variant, ns, seeds});
  return all;
}

const w::GameConfig& WalkerPreset::game_for(const std::string& env) const {
  const auto it = env_games.find(env);
  return it == env_games.end() ? game : it->second;
}

void apply_overrides(CompassPreset& p, const PresetOverrides& o) {
  check_override_lists(o);
  if (!o.ns.empty()) p.ns = o.ns;
  if (o.seeds) p.seeds = *o.seeds;
  apply_game_overrides(p.game, o);
  if (o.variant) p.variant = *o.variant;
  if (o.bc_features) p.bc.features = parse_bc_features(*o.bc_features);
  if (o.bc_learner) p.bc.learner = parse_bc_learner(*o.bc_learner);
  if (o.bc_steps) p.bc.mlp.steps = *o.bc_steps;
}

json game_config_json(const w::GameConfig& g) {
  json j = {{"rounds", g.rounds},
            {"ars_iterations", g.ars_iterations},
            {"directions", g.directions},
            {"top", g.top},
            {"step_size", g.step_size},
            {"noise", g.noise},
            {"discriminator_step", g.discriminator_step},
            {"optimistic", g.optimistic},
            {"n_features", g.n_features},
            {"rollouts", g.rollouts}};
  // Recorded only where not the BC-start presets' defaults, so that their
  // runs' files still match and resume.
  if (g.start != w::GameStart::bc || g.output != w::GameOutput::automatic ||
      g.features != w::FeatureKind::bounded_fourier) {
    j["start"] = w::game_start_name(g.start);
    j["output"] = w::game_output_name(g.output);
    j["discriminator"] = g.features == w::FeatureKind::bounded_fourier ? "fourier" : "saturated";
    j["lengthscale"] = g.lengthscale;
    j["max_env_steps"] = g.max_env_steps;
  }
  if (g.player == w::PolicyPlayer::sac) {
    const w::SacConfig& c = g.sac;
    j["policy_player"] = "sac";
    j["sac"] = {{"width", c.width},
                {"depth", c.depth},
                {"round_steps", g.sac_round_steps},
                {"batch", c.batch},
                {"learning_rate", c.learning_rate},
                {"train_freq", c.train_freq},
                {"gradient_steps", c.gradient_steps},
                {"gamma", c.gamma},
                {"tau", c.tau},
                {"learning_starts", c.learning_starts},
                {"buffer_size", c.buffer_size},
                {"optimistic", c.optimistic},
                {"schedule", c.linear_schedule ? "linear" : "constant"}};
  }
  if (g.discriminator == w::DiscriminatorKind::mlp) {
    j["discriminator"] = "mlp";
    j["mlp"] = {{"width", g.mlp.width},
                {"depth", g.mlp.depth},
                {"steps", g.mlp.steps},
                {"batch", g.mlp.batch},
                {"learning_rate", g.mlp.learning_rate},
                {"penalty_weight", g.mlp.penalty_weight},
                {"penalty_target", g.mlp.penalty_target}};
  }
  return j;
}

void set_discriminator(w::GameConfig& game, std::string_view name) {
  if (name == "fourier" || name == "saturated" || name == "mlp") {
    game.discriminator = name == "mlp" ? w::DiscriminatorKind::mlp : w::DiscriminatorKind::ball;
    game.features =
        name == "saturated" ? w::FeatureKind::saturated_fourier : w::FeatureKind::bounded_fourier;
    return;
  }
  throw InputError("unknown discriminator '" + std::string(name) + "' (fourier, saturated, mlp)");
}

}  // namespace ilgap
