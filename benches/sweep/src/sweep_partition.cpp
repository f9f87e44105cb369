#include "ilgap/sweep_partition.hpp"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <queue>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

// The cost model's constants, in nanoseconds of one core: a least-squares fit
// (relative errors) to the CPU time per trial of each of the `paper` preset's
// 51 cells, measured on one thread (docs/sweeps.md, "Load balance"); the fit
// is within a factor 1.4 of every cell, whose costs span a factor 34. Only
// the ratios matter.
constexpr std::uint64_t kTrialOverhead = 165'000;  // contexts, allocation, the rows
constexpr std::uint64_t kPerStep = 8;              // one sampled or counted (s, a) step
constexpr std::uint64_t kPerPassEntry = 90;        // one entry of an exact forward pass
constexpr std::uint64_t kLpSetup = 200'000;        // building and starting one LP
constexpr std::uint64_t kLpPerVariable = 1'600;    // linear part of CLP's time
constexpr std::uint64_t kLpPerVariableSquared = 5;

int parse_int(const std::string& text, const std::string& option, const std::string& whole) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw InputError(
        fmt::format("{}: '{}' is not of the form i/K with integers 0 <= i < K", option, whole));
  return value;
}

}  // namespace

Shard parse_shard(const std::string& text, const std::string& option) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError(
        fmt::format("{}: '{}' is not of the form i/K with integers 0 <= i < K", option, text));
  const Shard shard{parse_int(text.substr(0, slash), option, text),
                    parse_int(text.substr(slash + 1), option, text)};
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw InputError(
        fmt::format("{}: '{}' needs 0 <= i < K (shards are numbered from 0)", option, text));
  return shard;
}

std::string to_string(const Shard& shard) { return fmt::format("{}/{}", shard.index, shard.count); }

std::string shard_directory_name(const Shard& shard) {
  return fmt::format("shard-{}-of-{}", shard.index, shard.count);
}

std::uint64_t predicted_trial_cost(const SweepConfig& config, int states, int actions, int horizon,
                                   int n) {
  const auto s = static_cast<std::uint64_t>(states), a = static_cast<std::uint64_t>(actions),
             h = static_cast<std::uint64_t>(horizon), steps = static_cast<std::uint64_t>(n) * h;
  const std::uint64_t variables = s * a * h, pass = s * s * a * h;
  const auto estimators = static_cast<std::uint64_t>(config.estimators.size());
  std::uint64_t cost =
      kTrialOverhead + kPerStep * steps * (1 + estimators) + kPerPassEntry * pass * 2 * estimators;
  for (const auto algorithm : config.estimators) {
    if (algorithm == Algorithm::bc) continue;
    cost += kLpSetup + kLpPerVariable * variables + kLpPerVariableSquared * variables * variables;
    if (is_replay(algorithm))
      cost += kPerPassEntry * pass +
              kPerStep * h * static_cast<std::uint64_t>(config.options.replay_rollouts);
  }
  return cost;
}

double SweepPartition::predicted_imbalance() const {
  if (load.empty()) return 0.0;
  const double total =
      static_cast<double>(std::accumulate(load.begin(), load.end(), std::uint64_t{0}));
  if (total == 0.0) return 0.0;
  const double largest = static_cast<double>(*std::max_element(load.begin(), load.end()));
  return largest / (total / static_cast<double>(load.size())) - 1.0;
}

SweepPartition partition_tasks(const std::vector<std::uint64_t>& cost, int shards) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return cost[x] > cost[y]; });
  SweepPartition partition;
  partition.owner.assign(order.size(), 0);
  partition.load.assign(static_cast<std::size_t>(shards), 0);
  // Min-heap of (load, shard): the least loaded shard, the lowest index among equals.
  using Entry = std::pair<std::uint64_t, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> least;
  for (int k = 0; k < shards; ++k) least.push({0, k});
  for (const std::size_t task : order) {
    auto [load, shard] = least.top();
    least.pop();
    partition.owner[task] = shard;
    load += cost[task];
    partition.load[static_cast<std::size_t>(shard)] = load;
    least.push({load, shard});
  }
  return partition;
}

std::vector<std::size_t> shard_task_indices(const SweepPartition& partition, const Shard& shard) {
  std::vector<std::size_t> tasks;
  for (std::size_t i = 0; i < partition.owner.size(); ++i)
    if (partition.owner[i] == shard.index) tasks.push_back(i);
  return tasks;
}

SweepPartition partition_sweep(const SweepConfig& config, int shards) {
  std::vector<std::uint64_t> cost;
  for (const auto& cell : sweep_cells(config)) {
    const auto spec = grid_instance(config.grids[static_cast<std::size_t>(cell.grid)], cell.parameters);
    cost.insert(cost.end(), static_cast<std::size_t>(config.trials),
                predicted_trial_cost(config, spec.states, spec.actions, spec.horizon,
                                     cell.parameters.n));
  }
  return partition_tasks(cost, shards);
}

}  // namespace ilgap
