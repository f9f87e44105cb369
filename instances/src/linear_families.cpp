// The sphere and subspace families of linear-expert instances
// (linear_instances.hpp).
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/linear_instances.hpp"
#include "ilgap/mdp.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {
namespace {

[[noreturn]] void reject(const std::string& family, const char* parameter, long long value,
                         const std::string& requirement) {
  throw InputError(fmt::format("linear-{}: {} = {} {}", family, parameter, value, requirement));
}

// A standard normal by Box-Muller from uniform01 (portable across standard
// libraries, unlike std::normal_distribution).
double standard_normal(Rng& rng) {
  const double u = 1.0 - uniform01(rng);  // (0, 1]
  const double v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

// Uniform on the unit sphere of the first `k` coordinates of R^d.
Eigen::VectorXd uniform_direction(Rng& rng, int d, int k) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d);
  double norm = 0.0;
  while (!(norm > 1e-12)) {
    for (int j = 0; j < k; ++j) x(j) = standard_normal(rng);
    norm = x.norm();
  }
  return x / norm;
}

}  // namespace

LinearSpec linear_instance(const LinearInstanceParameters& p) {
  const std::string& f = p.family;
  if (f != "sphere" && f != "subspace")
    throw InputError(
        fmt::format("linear instance: family = \"{}\" is unknown (known: sphere, "
                    "subspace)",
                    f));
  if (p.states < 1) reject(f, "states", p.states, "must be at least 1");
  if (p.dimension < 1) reject(f, "dimension", p.dimension, "must be at least 1");
  if (p.horizon < 1) reject(f, "horizon", p.horizon, "must be at least 1");
  if (static_cast<double>(p.states) * p.dimension * (p.shared_features ? 1 : p.horizon) > 5e7)
    reject(f, "states", p.states, "gives more than 5e7 feature entries");
  // The per-step tables every linear run keeps: an occupancy (two actions)
  // and a feature row per state.
  require_memory_fits(fmt::format("linear instance: horizon x states x (2 + dimension) = {} x {} x "
                                  "{}",
                                  p.horizon, p.states, 2 + p.dimension),
                      8.0 * p.horizon * p.states * (2.0 + p.dimension), " of per-step tables");
  int k = p.dimension;
  if (f == "subspace") {
    if (p.dimension < 2) reject(f, "dimension", p.dimension, "must be at least 2 for a subspace");
    k = p.subspace_dimension == 0 ? (p.dimension + 1) / 2 : p.subspace_dimension;
    if (k < 1 || k >= p.dimension)
      reject(f, "subspace_dimension", k,
             fmt::format("must be in [1, dimension - 1 = {}]", p.dimension - 1));
  }
  std::string reward = p.reward;
  if (reward.empty()) reward = p.dynamics == LinearDynamics::absorbing ? "survival" : "aligned";
  if (reward != "survival" && reward != "aligned")
    throw InputError(
        fmt::format("linear-{}: reward = \"{}\" is unknown (known: survival, "
                    "aligned)",
                    f, reward));

  const int H = p.horizon, S = p.states, d = p.dimension, A = 2;
  LinearSpec spec;
  spec.name = "linear-" + f;
  spec.horizon = H;
  spec.states = S;
  spec.actions = A;
  spec.dimension = d;
  spec.dynamics = p.dynamics;
  spec.expert_failure = p.expert_failure;
  spec.initial = Eigen::VectorXd::Constant(S, 1.0 / S);
  Rng rng(p.seed);
  for (int t = 0; t < (p.shared_features ? 1 : H); ++t) {
    Eigen::MatrixXd& phi = spec.features.emplace_back(S * A, d);
    for (int s = 0; s < S; ++s) {
      const Eigen::VectorXd u = uniform_direction(rng, d, k);
      phi.row(s * A) = 0.5 * u.transpose();
      phi.row(s * A + 1) = -0.5 * u.transpose();
    }
  }
  for (int t = 0; t < (p.shared_expert ? 1 : H); ++t) {
    spec.expert_parameters.push_back(uniform_direction(rng, d, d));
    Eigen::VectorXd omega = Eigen::VectorXd::Zero(d + 1);
    if (reward == "survival") {
      omega(d) = 1.0;
    } else {
      omega.head(d) = spec.expert_parameters.back();
      omega(d) = 0.5;
    }
    spec.reward_weights.push_back(omega);
  }
  spec.parameters = {{"states", S},
                     {"dimension", d},
                     {"horizon", H},
                     {"subspace_dimension", f == "subspace" ? k : 0},
                     {"seed", static_cast<double>(p.seed)}};
  if (p.expert_failure > 0.0) spec.parameters["expert_failure"] = p.expert_failure;
  return spec;
}

LinearInstanceParameters parse_linear_instance(const nlohmann::json& document,
                                               const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(document,
                      {"family", "states", "dimension", "horizon", "subspace_dimension", "dynamics",
                       "expert", "features", "reward", "expert_failure", "seed"},
                      root);
  LinearInstanceParameters p;
  const auto text = [&](const char* key, std::string& out) {
    if (document.contains(key)) out = json_string(document[key], root.member(key));
  };
  const auto integer = [&](const char* key, int& out) {
    if (document.contains(key)) out = json_int(document[key], root.member(key));
  };
  const auto choice = [&](const char* key, const char* first, const char* second) {
    std::string value = first;
    text(key, value);
    if (value != first && value != second)
      root.member(key).fail(
          fmt::format("expected \"{}\" or \"{}\", got \"{}\"", first, second, value));
    return value == first;
  };
  text("family", p.family);
  integer("states", p.states);
  integer("dimension", p.dimension);
  integer("horizon", p.horizon);
  integer("subspace_dimension", p.subspace_dimension);
  p.dynamics = choice("dynamics", "absorbing", "redraw") ? LinearDynamics::absorbing
                                                         : LinearDynamics::redraw;
  p.shared_expert = !choice("expert", "per-step", "shared");
  p.shared_features = choice("features", "shared", "per-step");
  text("reward", p.reward);
  if (document.contains("expert_failure")) {
    const JsonLocation at = root.member("expert_failure");
    p.expert_failure = json_number(document["expert_failure"], at);
    if (!(p.expert_failure >= 0.0 && p.expert_failure < 1.0))
      at.fail(fmt::format("{} is not in [0, 1)", p.expert_failure));
    if (p.expert_failure > 0.0 && p.dynamics != LinearDynamics::absorbing)
      at.fail("needs \"dynamics\": \"absorbing\"");
  }
  if (document.contains("seed")) {
    p.seed = json_seed(document["seed"], root.member("seed"));
  }
  linear_instance(p);  // validates the combination
  return p;
}

nlohmann::json linear_instance_to_json(const LinearInstanceParameters& p) {
  nlohmann::json j{{"family", p.family},
                   {"states", p.states},
                   {"dimension", p.dimension},
                   {"horizon", p.horizon},
                   {"dynamics", to_string(p.dynamics)},
                   {"expert", p.shared_expert ? "shared" : "per-step"},
                   {"features", p.shared_features ? "shared" : "per-step"},
                   {"seed", p.seed}};
  if (p.family == "subspace") j["subspace_dimension"] = p.subspace_dimension;
  if (!p.reward.empty()) j["reward"] = p.reward;
  if (p.expert_failure > 0.0) j["expert_failure"] = p.expert_failure;
  return j;
}

BoundedDensity bounded_density(const LinearInstanceParameters& p) {
  if (p.family == "sphere") return {true, 1.0, 1.0};
  return {false, 0.0, kInfinity};
}

}  // namespace ilgap
