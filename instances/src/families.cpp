// The built-in instance families of `ilgap search` (docs/search.md): each maps
// θ to one of the shapes of shapes.hpp, and contains a named instance at its
// reference point.

#include "ilgap/families.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ilgap/errors.hpp"
#include "parameters.hpp"
#include "shapes.hpp"

namespace ilgap {
namespace {

// Rare mass κ/(κ + N^γ): ≈ κ·N^(−γ) for large N, and below 1 for every N ≥ 1.
double rare_mass(double kappa, double gamma, int n) {
  return kappa / (kappa + std::pow(static_cast<double>(n), gamma));
}

InstanceSpec build_two_state(std::span<const double> theta, int n, int horizon) {
  detail::TwoStateShape shape;
  shape.minority = 1.0 / std::pow(static_cast<double>(n), theta[0]);
  shape.mix = theta[1];
  shape.stay = theta[2];
  shape.persist = theta[3];
  shape.minority_reward = theta[4];
  return detail::two_state_instance("two-state", shape, horizon);
}

InstanceSpec build_rare_state(std::span<const double> theta, int n, int horizon) {
  detail::RareStateShape shape;
  // ρ(rare) = 1/(N^γ + 1): bc-lower-bound's 1/(N + 1) at γ = 1.
  shape.rare_mass = rare_mass(1.0, theta[0], n);
  shape.to_bad = theta[1];
  shape.escape = theta[2];
  return detail::rare_state_instance("rare-state", shape, horizon);
}

InstanceSpec build_leaver(std::span<const double> theta, int n, int horizon) {
  detail::LeaverShape shape;
  shape.rare_mass = rare_mass(theta[1], theta[0], n);
  shape.split = theta[2];
  shape.deviate = theta[3];
  shape.stick = theta[4];
  return detail::leaver_instance("leaver", shape, horizon);
}

using Builder = InstanceSpec (*)(std::span<const double>, int, int);

struct Entry {
  InstanceFamily family;
  Builder build;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list{
      {{"two-state",
        "mm-lower-bound",
        "Theorem tvlb's two states: rho(1) = N^-gamma; the expert's step-0 move mixes, action 1 "
        "at state 1 keeps it; states persist afterwards; reward 1 at state 0 from t = 1",
        2,
        2,
        4,
        {{"gamma", 0.0, 1.0, 0.5, "rho(1) = N^-gamma"},
         {"mix", 0.0, 1.0, 0.5, "P_0(1 | s, a) for (s, a) != (1, 1)"},
         {"stay", 0.0, 1.0, 1.0, "P_0(1 | 1, 1)"},
         {"persist", 0.5, 1.0, 1.0, "P_t(s | s, a) for t >= 1"},
         {"minority_reward", 0.0, 1.0, 0.0, "r_t(1, a) for t >= 1"}}},
       build_two_state},
      {{"rare-state",
        "bc-lower-bound",
        "Theorem bclb's shape with S = 4 and good action 0: two rare states of mass "
        "1/(N^gamma + 1), a common one, a bad one; the wrong action goes to the bad state",
        4,
        2,
        1,
        {{"gamma", 0.5, 2.0, 1.0, "rho(rare) = 1/(N^gamma + 1)"},
         {"to_bad", 0.0, 1.0, 1.0, "P(bad | good state, action 1)"},
         {"escape", 0.0, 1.0, 0.0, "P(leave | bad)"}}},
       build_rare_state},
      {{"leaver",
        "re-lower-bound",
        "docs/re-lower-bound.md: a common state, a rare state of mass kappa/(kappa + N^gamma) "
        "whose expert action splits between a rewarding and a bad sink",
        4,
        2,
        3,
        {{"gamma", 0.5, 2.0, 1.0, "rho(rare) = kappa/(kappa + N^gamma)"},
         {"kappa", 0.25, 8.0, 2.0, "rho(rare) = kappa/(kappa + N^gamma)"},
         {"split", 0.0, 1.0, 0.5, "P(bad sink | rare, action 0)"},
         {"deviate", 0.0, 1.0, 1.0, "P(bad sink | rare, action 1)"},
         {"stick", 0.5, 1.0, 1.0, "P(stay | sink)"}}},
       build_leaver},
  };
  return list;
}

const Entry& find_entry(const std::string& name) {
  for (const auto& entry : entries())
    if (entry.family.name == name) return entry;
  std::vector<std::string> names;
  for (const auto& entry : entries()) names.push_back(entry.family.name);
  throw InputError(fmt::format("family: name = \"{}\" is unknown; known families: {}", name,
                               fmt::join(names, ", ")));
}

void check_point(const InstanceFamily& family, std::span<const double> theta) {
  if (theta.size() != family.parameters.size())
    throw InputError(fmt::format("{}: expected {} parameters, got {}", family.name,
                                 family.parameters.size(), theta.size()));
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const auto& p = family.parameters[i];
    if (!(theta[i] >= p.lower && theta[i] <= p.upper))
      throw InputError(fmt::format("{}: {} = {} is not in [{}, {}]", family.name, p.name, theta[i],
                                   p.lower, p.upper));
  }
}

}  // namespace

const std::vector<InstanceFamily>& instance_families() {
  static const std::vector<InstanceFamily> families = [] {
    std::vector<InstanceFamily> out;
    for (const auto& entry : entries()) out.push_back(entry.family);
    return out;
  }();
  return families;
}

const InstanceFamily& find_family(const std::string& name) { return find_entry(name).family; }

std::vector<double> reference_point(const InstanceFamily& family) {
  std::vector<double> theta;
  for (const auto& p : family.parameters) theta.push_back(p.reference);
  return theta;
}

std::vector<double> family_point(const InstanceFamily& family,
                                 const std::map<std::string, double>& values) {
  std::set<std::string> known;
  std::vector<double> theta;
  for (const auto& p : family.parameters) {
    known.insert(p.name);
    const auto it = values.find(p.name);
    if (it == values.end())
      throw InputError(fmt::format("{}: parameter {} is missing", family.name, p.name));
    theta.push_back(it->second);
  }
  for (const auto& [name, value] : values)
    if (!known.contains(name))
      throw InputError(fmt::format("{}: {} = {} is not a parameter of the family (known: {})",
                                   family.name, name, value, fmt::join(known, ", ")));
  check_point(family, theta);
  return theta;
}

std::map<std::string, double> named_point(const InstanceFamily& family,
                                          std::span<const double> theta) {
  check_point(family, theta);
  std::map<std::string, double> values;
  for (std::size_t i = 0; i < theta.size(); ++i) values[family.parameters[i].name] = theta[i];
  return values;
}

InstanceSpec build_family_instance(const InstanceFamily& family, std::span<const double> theta,
                                   int n, int horizon) {
  check_point(family, theta);
  detail::require_at_least(family.name, "n", n, 1);
  detail::require_at_least(family.name, "horizon", horizon, family.min_horizon);
  InstanceSpec spec = find_entry(family.name).build(theta, n, horizon);
  spec.parameters = named_point(family, theta);
  spec.parameters["n"] = n;
  spec.parameters["horizon"] = horizon;
  return spec;
}

}  // namespace ilgap
