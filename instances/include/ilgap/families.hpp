#pragma once
// Parameterised instance families: small MDPs (S ≤ 4, A = 2) whose transition,
// reward and initial-distribution entries are a handful of real parameters θ,
// with the rare states' initial mass allowed to scale as N^(−γ). A family
// builds one instance per (θ, N, H); `ilgap search` maximises an estimator's
// gap over θ, and sweep grids name a family point to measure its rates.
// Each family contains one of the paper's instances (or re-lower-bound) at a
// documented point (docs/search.md).

#include <map>
#include <span>
#include <string>
#include <vector>

#include "ilgap/mdp.hpp"

namespace ilgap {

struct FamilyParameter {
  std::string name;
  double lower = 0.0, upper = 1.0;
  double reference = 0.0;  // the point at which the family is its named instance
  std::string meaning;
};

struct InstanceFamily {
  std::string name;
  std::string reference_instance;  // the named instance at θ = reference
  std::string summary;
  int states = 0, actions = 0;
  int min_horizon = 1;
  std::vector<FamilyParameter> parameters;
};

// The built-in families, in a stable order.
const std::vector<InstanceFamily>& instance_families();
// The family called `name`; throws InputError listing the known names.
const InstanceFamily& find_family(const std::string& name);

// θ at the family's reference point (its named instance).
std::vector<double> reference_point(const InstanceFamily& family);
// θ from named values: every parameter must be given, in its range; unknown
// names are rejected. Throws InputError "<family>: <parameter> = <value> ...".
std::vector<double> family_point(const InstanceFamily& family,
                                 const std::map<std::string, double>& values);
// The named values of θ (the inverse of family_point).
std::map<std::string, double> named_point(const InstanceFamily& family,
                                          std::span<const double> theta);

// The instance of the family at θ, tuned to N trajectories, horizon H. The
// spec's name is the family's; its parameters record θ, n and horizon.
// Throws InputError for θ outside the box, N < 1 or H below the minimum.
InstanceSpec build_family_instance(const InstanceFamily& family, std::span<const double> theta,
                                   int n, int horizon);

}  // namespace ilgap
