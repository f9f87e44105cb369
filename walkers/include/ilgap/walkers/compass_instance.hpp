#pragma once
// The compass walker's instance file (instances/walkers/compass.json): the
// walker's parameters, the integration and control settings, the variants'
// noise levels, the expert's gains and the membership oracles' (mu, beta).
// Every field is optional (default: the struct defaults); unknown fields and
// out-of-range values are input errors naming the file and the field.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ilgap/walkers/compass_env.hpp"
#include "ilgap/walkers/compass_expert.hpp"
#include "ilgap/walkers/oracles.hpp"

namespace ilgap::walkers {

struct CompassInstance {
  CompassParams params;
  CompassIntegration integration;
  CompassOptions options;    // the standard variant
  double noisy_sigma = 0.5;  // action noise of the noisy variant
  double shift_sigma = 0.1;  // initial-velocity shift of the shifted variant (rad/s)
  TrackingGains gains;
  std::array<OracleParams, 4> oracles{{{0.1, 0.05}, {0.1, 0.05}, {0.01, 0.005}, {0.1, 0.05}}};
};

CompassInstance compass_instance_from_json(const nlohmann::json& j, const std::string& source);
CompassInstance read_compass_instance(const std::filesystem::path& path);
// walker_data_dir()/compass.json (instances/walkers in the source tree).
std::filesystem::path default_compass_path();

}  // namespace ilgap::walkers
