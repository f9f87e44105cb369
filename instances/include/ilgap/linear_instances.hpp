#pragma once
// Seeded linear-expert instances (docs/linear.md), described by a small JSON
// object such as
//   { "family": "sphere", "states": 10000, "dimension": 8, "horizon": 16,
//     "dynamics": "absorbing", "expert": "per-step", "features": "shared",
//     "reward": "survival", "expert_failure": 0, "seed": 1 }
// Two actions; state s carries a direction u_s ∈ S^{d−1} and the features
// φ(s, 0) = u_s / 2, φ(s, 1) = −u_s / 2, so the feature difference at s is ±u_s
// and the expert plays 0 iff ⟨θ*_t, u_s⟩ ≥ 0. ρ is uniform on the S states.
//   sphere    u_s uniform on S^{d−1}: the differences φ̄ are uniform on the
//             hemisphere of every θ, so Assumption A:bd holds with
//             c_min = c_max = 1 (for the population; ρ is the empirical measure
//             of S draws from it).
//   subspace  u_s uniform on the unit sphere of span(e_1, …, e_k), k < d, and
//             θ* uniform on S^{d−1}: the density of φ̄ vanishes off a
//             k-dimensional subspace, so A:bd fails (c_min = 0) and the
//             components of θ* orthogonal to it are never identified.
// θ*_t is drawn uniformly on S^{d−1} per step ("per-step") or once ("shared").
// Rewards: "survival" ω* = (0, 1) (1 at good states, 0 at b; the default for
// absorbing dynamics) or "aligned" ω*_t = (θ*_t, 1/2), r = 1/2 + ⟨θ*_t, φ⟩
// (the default for redraw dynamics, where survival would give every policy
// the same value). "expert_failure" q (absorbing only, default 0): the
// expert's action too fails with probability q (linear_mdp.hpp).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ilgap/linear_mdp.hpp"

namespace ilgap {

struct LinearInstanceParameters {
  std::string family = "sphere";  // sphere | subspace
  int states = 1000, dimension = 4, horizon = 16;
  int subspace_dimension = 0;  // subspace: k (0: ⌈d/2⌉)
  LinearDynamics dynamics = LinearDynamics::absorbing;
  double expert_failure = 0.0;  // absorbing: Pr(b | the expert's action)
  bool shared_expert = false;
  bool shared_features = true;
  std::string reward;  // survival | aligned; empty: the dynamics' default
  std::uint64_t seed = 0;
};

// Throws InputError naming the parameter and its value.
LinearSpec linear_instance(const LinearInstanceParameters& p);

// `source` names the document in errors (field paths as json_fields.hpp).
LinearInstanceParameters parse_linear_instance(const nlohmann::json& document,
                                               const std::string& source);
nlohmann::json linear_instance_to_json(const LinearInstanceParameters& p);

// Assumption A:bd's constants for a family, where they are known.
struct BoundedDensity {
  bool holds = false;
  double c_min = 0.0, c_max = 0.0;
};
BoundedDensity bounded_density(const LinearInstanceParameters& p);

}  // namespace ilgap
