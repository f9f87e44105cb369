#pragma once
// Internal to the instances library: parameter checks with uniform error
// messages, and the portable random draws the seeded instances use.
//
// Every rejection reads "<instance>: <parameter> = <value> <requirement>", so
// a message always names the parameter and the value that was refused.

#include <string>
#include <string_view>
#include <vector>

#include "ilgap/mdp.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::detail {

// Throws InputError "<instance>: <parameter> = <value> <requirement>".
[[noreturn]] void reject(std::string_view instance, std::string_view parameter, long long value,
                         std::string_view requirement);

// `given`, or `fallback` when `given` is 0 (InstanceParameters' "default");
// negative values are rejected.
int resolve(std::string_view instance, std::string_view parameter, int given, int fallback);

// Rejects `value` < `minimum`.
void require_at_least(std::string_view instance, std::string_view parameter, int value,
                      int minimum);

// Rejects `given` unless it is 0 (default) or `required`.
void require_default_or(std::string_view instance, std::string_view parameter, int given,
                        int required);

// Uniform index in {0, ..., count − 1} from one draw: min(count − 1, ⌊u·count⌋)
// with u = uniform01(rng). Portable, unlike std::uniform_int_distribution.
int uniform_index(Rng& rng, int count);

// `count` distinct indices of {0, ..., population − 1} in the order drawn, by a
// partial Fisher–Yates shuffle driven by uniform_index.
std::vector<int> distinct_indices(Rng& rng, int population, int count);

// A Dirichlet(1, ..., 1) vector of length `count` as normalised exponential
// draws −log(u) with u uniform on (0, 1) (portable, unlike
// std::gamma_distribution). Entries are > 0 and sum to 1 within 1e-12.
std::vector<double> dirichlet_one(Rng& rng, int count);

// An empty spec with its name and dimensions set, after require_tables_fit:
// huge dimensions are refused (with the size) before anything is allocated.
InstanceSpec new_spec(std::string_view instance, int horizon, int states, int actions);

// The step count of a kernel list for horizon H: H − 1 (none when H = 1).
inline int transition_steps(int horizon) { return horizon - 1; }

// Sets `spec.transitions` to one list shared by all H − 1 steps (no list at
// all when H = 1, where there is no transition).
void set_shared_transitions(InstanceSpec& spec, std::vector<TransitionEntry> list);

}  // namespace ilgap::detail
