#include "parameters.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "ilgap/errors.hpp"

namespace ilgap::detail {

void reject(std::string_view instance, std::string_view parameter, long long value,
            std::string_view requirement) {
  throw InputError(fmt::format("{}: {} = {} {}", instance, parameter, value, requirement));
}

int resolve(std::string_view instance, std::string_view parameter, int given, int fallback) {
  if (given < 0) reject(instance, parameter, given, "is negative (0 selects the default)");
  return given == 0 ? fallback : given;
}

void require_at_least(std::string_view instance, std::string_view parameter, int value,
                      int minimum) {
  if (value < minimum)
    reject(instance, parameter, value, fmt::format("must be at least {}", minimum));
}

void require_default_or(std::string_view instance, std::string_view parameter, int given,
                        int required) {
  if (given != 0 && given != required)
    reject(instance, parameter, given,
           fmt::format("is not supported: the instance has exactly {} (0 selects it)", required));
}

int uniform_index(Rng& rng, int count) {
  return std::min(count - 1, static_cast<int>(uniform01(rng) * static_cast<double>(count)));
}

std::vector<int> distinct_indices(Rng& rng, int population, int count) {
  std::vector<int> pool(static_cast<std::size_t>(population));
  std::iota(pool.begin(), pool.end(), 0);
  for (int i = 0; i < count; ++i) {
    const int j = i + uniform_index(rng, population - i);
    std::swap(pool[static_cast<std::size_t>(i)], pool[static_cast<std::size_t>(j)]);
  }
  pool.resize(static_cast<std::size_t>(count));
  return pool;
}

std::vector<double> dirichlet_one(Rng& rng, int count) {
  std::vector<double> weights(static_cast<std::size_t>(count));
  if (weights.empty()) return weights;
  double total = 0.0;
  for (auto& w : weights) {
    // u + 2^-54 lies in (0, 1), so −log is finite and strictly positive.
    w = -std::log(uniform01(rng) + 0x1.0p-54);
    total += w;
  }
  double head = 0.0;
  for (auto& w : weights) {
    w /= total;
    head += w;
  }
  // Renormalise through the last entry when that keeps it non-negative, so
  // that the row sums to 1 up to one rounding.
  const double last = weights.back();
  const double replacement = 1.0 - (head - last);
  if (replacement >= 0.0) weights.back() = replacement;
  return weights;
}

InstanceSpec new_spec(std::string_view instance, int horizon, int states, int actions) {
  try {
    require_tables_fit(horizon, states, actions);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", instance, e.what()));
  }
  InstanceSpec spec;
  spec.name = std::string(instance);
  spec.horizon = horizon;
  spec.states = states;
  spec.actions = actions;
  return spec;
}

void set_shared_transitions(InstanceSpec& spec, std::vector<TransitionEntry> list) {
  spec.transitions.clear();
  if (transition_steps(spec.horizon) > 0) spec.transitions.push_back(std::move(list));
}

}  // namespace ilgap::detail
