#include "ilgap/walkers/compass_instance.hpp"

#include <numbers>

#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"

namespace ilgap::walkers {

namespace {

using nlohmann::json;

// Reads object[key] into target if present.
void read(const json& object, const char* key, const JsonLocation& where, double& target) {
  if (object.contains(key)) target = json_number(object.at(key), where.member(key));
}
void read(const json& object, const char* key, const JsonLocation& where, int& target) {
  if (object.contains(key)) target = json_int(object.at(key), where.member(key));
}

const json& section(const json& root, const char* key, const JsonLocation& where) {
  static const json empty = json::object();
  return root.contains(key) ? json_object(root.at(key), where.member(key)) : empty;
}

}  // namespace

CompassInstance compass_instance_from_json(const json& j, const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(j, root);
  json_reject_unknown(j,
                      {"format", "name", "description", "walker", "integration", "control",
                       "variants", "expert", "oracles"},
                      root);
  if (json_string(json_required(j, "format", root), root.member("format")) != "ilgap-compass-1")
    root.member("format").fail("expected \"ilgap-compass-1\"");
  CompassInstance c;
  {
    const auto where = root.member("walker");
    const json& w = section(j, "walker", root);
    json_reject_unknown(w, {"hip_mass", "leg_mass", "a", "b", "slope_degrees", "gravity"}, where);
    read(w, "hip_mass", where, c.params.hip_mass);
    read(w, "leg_mass", where, c.params.leg_mass);
    read(w, "a", where, c.params.a);
    read(w, "b", where, c.params.b);
    read(w, "gravity", where, c.params.gravity);
    if (w.contains("slope_degrees"))
      c.params.slope = json_number(w.at("slope_degrees"), where.member("slope_degrees")) *
                       std::numbers::pi / 180;
  }
  {
    const auto where = root.member("integration");
    const json& s = section(j, "integration", root);
    json_reject_unknown(s,
                        {"absolute_tolerance", "relative_tolerance", "strike_time_tolerance",
                         "min_interleg", "initial_step"},
                        where);
    read(s, "absolute_tolerance", where, c.integration.absolute_tolerance);
    read(s, "relative_tolerance", where, c.integration.relative_tolerance);
    read(s, "strike_time_tolerance", where, c.integration.strike_time_tolerance);
    read(s, "min_interleg", where, c.integration.min_interleg);
    read(s, "initial_step", where, c.integration.initial_step);
    for (const double v : {c.integration.absolute_tolerance, c.integration.relative_tolerance,
                           c.integration.strike_time_tolerance, c.integration.min_interleg,
                           c.integration.initial_step})
      if (!(v > 0 && v < 1)) where.fail("every setting must lie in (0, 1)");
  }
  {
    const auto where = root.member("control");
    const json& s = section(j, "control", root);
    json_reject_unknown(s,
                        {"control_period", "max_steps", "torque_limit", "ctrl_cost_weight",
                         "reset_noise", "min_hip_height", "max_step_time"},
                        where);
    read(s, "control_period", where, c.options.control_period);
    read(s, "max_steps", where, c.options.max_steps);
    read(s, "torque_limit", where, c.options.torque_limit);
    read(s, "ctrl_cost_weight", where, c.options.ctrl_cost_weight);
    read(s, "reset_noise", where, c.options.reset_noise);
    read(s, "min_hip_height", where, c.options.min_hip_height);
    read(s, "max_step_time", where, c.options.max_step_time);
  }
  {
    const auto where = root.member("variants");
    const json& s = section(j, "variants", root);
    json_reject_unknown(s, {"noisy_sigma", "shift_sigma"}, where);
    read(s, "noisy_sigma", where, c.noisy_sigma);
    read(s, "shift_sigma", where, c.shift_sigma);
    if (!(c.noisy_sigma >= 0) || !(c.shift_sigma >= 0)) where.fail("noise levels must be >= 0");
  }
  {
    const auto where = root.member("expert");
    const json& s = section(j, "expert", root);
    json_reject_unknown(s, {"kind", "kp", "kd"}, where);
    if (s.contains("kind") &&
        json_string(s.at("kind"), where.member("kind")) != "limit-cycle-tracking")
      where.member("kind").fail("expected \"limit-cycle-tracking\"");
    read(s, "kp", where, c.gains.kp);
    read(s, "kd", where, c.gains.kd);
  }
  {
    const auto where = root.member("oracles");
    const json& s = section(j, "oracles", root);
    json_reject_unknown(s, {"exp", "rnd", "var", "max"}, where);
    for (const OracleKind kind : kAllOracles) {
      const std::string name(oracle_name(kind));
      if (!s.contains(name)) continue;
      const auto at = where.member(name);
      const json& o = json_object(s.at(name), at);
      json_reject_unknown(o, {"mu", "beta"}, at);
      auto& target = c.oracles[static_cast<std::size_t>(kind)];
      read(o, "mu", at, target.mu);
      read(o, "beta", at, target.beta);
      if (!(target.beta > 0)) at.member("beta").fail("must be positive");
    }
  }
  try {
    validate(c.params);
    validate(c.options);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return c;
}

CompassInstance read_compass_instance(const std::filesystem::path& path) {
  return compass_instance_from_json(read_json_file(path), path.string());
}

std::filesystem::path default_compass_path() {
  return walker_data_dir() / "compass.json";
}

}  // namespace ilgap::walkers
