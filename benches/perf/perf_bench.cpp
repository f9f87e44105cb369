// Performance micro- and macro-benchmarks (Google Benchmark). Every figure the
// performance page quotes is one of these, measured in the same run as its
// baseline: warm vs cold TV-matching solves, CLP's algorithms on the scale
// instance and the growth grid, exact occupancy evaluation against a memory
// copy, and trajectory sampling. Run through benches/perf/run.sh.
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "ilgap/dataset.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/lp.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {
namespace {

// Successors per (s, a) of the random instances below (dense rows would make
// the H = 1000, S = 100 LP 40 million nonzeros; see docs/performance.md).
constexpr int kSuccessors = 5;
constexpr int kDatasetSize = 100;

TabularMDP random_mdp(int horizon, int states, int actions, int successors = kSuccessors,
                      std::uint64_t seed = 8) {
  InstanceParameters p;
  p.horizon = horizon;
  p.states = states;
  p.actions = actions;
  p.seed = seed;
  return build_mdp(random_instance(p, successors));
}

// Empirical targets of `count` independent expert datasets of kDatasetSize.
std::vector<Occupancy> targets(const TabularMDP& mdp, int count) {
  std::vector<Occupancy> out;
  for (int k = 0; k < count; ++k) {
    Rng rng(trial_seed(8, mdp.name(), kDatasetSize, mdp.horizon(), k));
    out.push_back(empirical_occupancy(mdp, sample_dataset(mdp, kDatasetSize, rng)));
  }
  return out;
}

Policy uniform_policy(const TabularMDP& mdp) {
  return Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
}

// ---- target 2: warm re-solve vs cold solve, H = 200, S = 50, A = 4
// (ILGAP_PERF_WARM_H overrides H for a shorter run).
int warm_horizon() {
  const char* text = std::getenv("ILGAP_PERF_WARM_H");
  return text ? std::atoi(text) : 200;
}
struct WarmCase {
  TabularMDP mdp = random_mdp(warm_horizon(), 50, 4);
  std::vector<Occupancy> taus = targets(mdp, 8);
  Policy fallback = uniform_policy(mdp);
};
const WarmCase& warm_case() {
  static const WarmCase c;
  return c;
}

void report_lp(benchmark::State& state, double lp_seconds, double iterations, double solves) {
  state.counters["lp_seconds"] = benchmark::Counter(lp_seconds / solves);
  state.counters["lp_iterations"] = benchmark::Counter(iterations / solves);
}

// Solves the case's targets in turn; `keep_model` reuses one LP (warm starts
// from the previous target's basis) instead of building a fresh one per solve
// (cold). Arguments: the LP form, the algorithm of the cold solves (for the
// kept model, of its first solve, which is untimed) and the warm simplex.
void solve_targets(benchmark::State& state, bool keep_model) {
  const auto& c = warm_case();
  const auto form = static_cast<TvMatchingForm>(state.range(0));
  const auto algorithm = static_cast<LpAlgorithm>(state.range(1));
  const auto warm = static_cast<WarmAlgorithm>(state.range(2));
  TvMatchingLp kept(c.mdp, algorithm, form, warm);
  if (keep_model) (void)kept.solve(c.taus.back(), c.fallback);
  double lp_seconds = 0, iterations = 0, solves = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    // Cold: a fresh model per solve, as a sweep trial builds one.
    std::optional<TvMatchingLp> fresh;
    if (!keep_model) fresh.emplace(c.mdp, algorithm, form);
    auto& lp = keep_model ? kept : *fresh;
    const auto solution = lp.solve(c.taus[k++ % c.taus.size()], c.fallback);
    lp_seconds += solution.lp_seconds;
    iterations += solution.lp_iterations;
    solves += 1;
    benchmark::DoNotOptimize(solution.objective);
  }
  report_lp(state, lp_seconds, iterations, solves);
  state.counters["H"] = c.mdp.horizon();
  std::string label = to_string(form);
  label.append(keep_model ? "/warm " : "/")
      .append(keep_model ? to_string(warm) : to_string(algorithm));
  state.SetLabel(label);
}

// Both forms, cold by CLP's default and by barrier (the fastest cold solve).
void cold_arguments(benchmark::internal::Benchmark* b) {
  for (const auto form : {TvMatchingForm::cover_rows, TvMatchingForm::capped_split})
    for (const auto algorithm : {LpAlgorithm::automatic, LpAlgorithm::barrier})
      b->Args({static_cast<long>(form), static_cast<long>(algorithm), 0});
}
void BM_TvMatchingCold(benchmark::State& state) { solve_targets(state, false); }
BENCHMARK(BM_TvMatchingCold)->Apply(cold_arguments)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One model kept across solves: only bounds change (and, capped split, the u
// columns of cells new to the support are added). Its first solve is by
// barrier, which only shortens the untimed setup at H = 200. Both forms, both
// warm simplexes.
void warm_arguments(benchmark::internal::Benchmark* b) {
  for (const auto form : {TvMatchingForm::cover_rows, TvMatchingForm::capped_split})
    for (const auto warm : {WarmAlgorithm::dual, WarmAlgorithm::primal})
      b->Args({static_cast<long>(form), static_cast<long>(LpAlgorithm::barrier),
               static_cast<long>(warm)});
}
void BM_TvMatchingWarm(benchmark::State& state) { solve_targets(state, true); }
BENCHMARK(BM_TvMatchingWarm)->Apply(warm_arguments)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// ---- target 3: CLP's algorithms on the TV-matching LP (cold solves).
void solve_cold_with(benchmark::State& state, const TabularMDP& mdp, LpAlgorithm algorithm,
                     TvMatchingForm form) {
  const auto taus = targets(mdp, 1);
  const Policy fallback = uniform_policy(mdp);
  double lp_seconds = 0, iterations = 0, solves = 0, residual = 0;
  for (auto _ : state) {
    TvMatchingLp lp(mdp, algorithm, form);
    const auto solution = lp.solve(taus[0], fallback);
    lp_seconds += solution.lp_seconds;
    iterations += solution.lp_iterations;
    residual = std::max(residual, solution.certificate_residual);
    solves += 1;
    benchmark::DoNotOptimize(solution.objective);
  }
  report_lp(state, lp_seconds, iterations, solves);
  state.counters["H"] = mdp.horizon();
  state.counters["S"] = mdp.states();
  state.counters["A"] = mdp.actions();
  state.counters["certificate"] = residual;
  state.SetLabel(to_string(algorithm) + "/" + to_string(form));
}

// Arguments: algorithm, form, H, S, A.
void BM_TvMatchingSolver(benchmark::State& state) {
  const TabularMDP mdp =
      random_mdp(static_cast<int>(state.range(2)), static_cast<int>(state.range(3)),
                 static_cast<int>(state.range(4)));
  solve_cold_with(state, mdp, static_cast<LpAlgorithm>(state.range(0)),
                  static_cast<TvMatchingForm>(state.range(1)));
}
void solver_arguments(benchmark::internal::Benchmark* b) {
  for (const auto form : {TvMatchingForm::cover_rows, TvMatchingForm::capped_split})
    for (const auto algorithm :
         {LpAlgorithm::automatic, LpAlgorithm::dual, LpAlgorithm::primal, LpAlgorithm::barrier})
      b->Args({static_cast<long>(algorithm), static_cast<long>(form), 50, 50, 4});
}
BENCHMARK(BM_TvMatchingSolver)
    ->Apply(solver_arguments)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The scale instance, H = 1000, S = 100, A = 4, on the capped split (the cover
// rows' simplex does not finish in minutes). Argument: algorithm.
void BM_TvMatchingScale(benchmark::State& state) {
  const TabularMDP mdp = random_mdp(1000, 100, 4);
  solve_cold_with(state, mdp, static_cast<LpAlgorithm>(state.range(0)),
                  TvMatchingForm::capped_split);
}
BENCHMARK(BM_TvMatchingScale)
    ->Arg(static_cast<long>(LpAlgorithm::barrier))
    ->Arg(static_cast<long>(LpAlgorithm::dual))
    ->Arg(static_cast<long>(LpAlgorithm::primal))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Growth in H (S = 50) and in S (H = 200): capped split, barrier.
void BM_TvMatchingGrowth(benchmark::State& state) {
  const TabularMDP mdp =
      random_mdp(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 4);
  solve_cold_with(state, mdp, LpAlgorithm::barrier, TvMatchingForm::capped_split);
}
BENCHMARK(BM_TvMatchingGrowth)
    ->Args({100, 50})
    ->Args({200, 50})
    ->Args({400, 50})
    ->Args({800, 50})
    ->Args({200, 25})
    ->Args({200, 100})
    ->Args({200, 200})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// ---- target 5: the floor. Exact occupancy evaluation streams every P_t once;
// the bytes it must touch are the kernels (CSR), the policy and the output.
// Argument 0: H = 100, S = 200 (27 MB: the copy runs at cache speed);
// 1: S = 4000 (0.55 GB) and 2: S = 8000 (1.1 GB), far beyond the caches,
// where the copy is bounded by memory bandwidth, the floor the target names.
// At S = 4000 the scattered d_{t+1} (32 KB) stays in the 48 KB L1 data
// cache; at S = 8000 (64 KB) it does not.
struct FloorCase {
  TabularMDP mdp;
  Policy policy;
  double bytes = 0.0;
  explicit FloorCase(int states)
      : mdp(random_mdp(100, states, 4, 20)), policy(uniform_policy(mdp)) {
    double kernel_bytes = 0.0;
    for (int t = 0; t + 1 < mdp.horizon(); ++t)
      kernel_bytes += static_cast<double>(
          mdp.transitions(t).nonzeros() * sizeof(Successor) +
          (static_cast<std::size_t>(mdp.states() * mdp.actions()) + 1) * sizeof(std::size_t));
    bytes = kernel_bytes + 2.0 * step_matrices_bytes(mdp.horizon(), mdp.states(), mdp.actions());
  }
};
const FloorCase& floor_case(std::int64_t which) {
  if (which == 0) {
    static const FloorCase in_cache(200);
    return in_cache;
  }
  if (which == 1) {
    static const FloorCase state_in_l1(4000);
    return state_in_l1;
  }
  static const FloorCase state_beyond_l1(8000);
  return state_beyond_l1;
}

void BM_Occupancy(benchmark::State& state) {
  const auto& c = floor_case(state.range(0));
  for (auto _ : state) {
    Occupancy d = occupancy(c.mdp, c.policy);
    benchmark::DoNotOptimize(d.at(0).data());
  }
  state.counters["bytes_per_second"] = benchmark::Counter(
      c.bytes * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes"] = c.bytes;
}
BENCHMARK(BM_Occupancy)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// A plain copy of as many bytes (half read, half written).
void BM_MemoryCopy(benchmark::State& state) {
  const auto& c = floor_case(state.range(0));
  const auto doubles = static_cast<std::size_t>(c.bytes / 2.0 / sizeof(double));
  std::vector<double> source(doubles, 1.0), destination(doubles, 0.0);
  for (auto _ : state) {
    std::memcpy(destination.data(), source.data(), doubles * sizeof(double));
    benchmark::ClobberMemory();
    benchmark::DoNotOptimize(destination.data());
  }
  state.counters["bytes_per_second"] = benchmark::Counter(
      2.0 * static_cast<double>(doubles * sizeof(double)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MemoryCopy)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Trajectory sampling: expert steps per second. Arguments: instance (0
// mm-lower-bound H = 32, 1 random H = 100, S = 200, A = 4), N.
void BM_SampleDataset(benchmark::State& state) {
  InstanceParameters p;
  p.horizon = 32;
  p.n = 6400;
  const TabularMDP mdp = state.range(0) == 0 ? build_mdp(mm_lower_bound(p)) : floor_case(0).mdp;
  const int n = static_cast<int>(state.range(1));
  Rng rng(8);
  for (auto _ : state) {
    Dataset data = sample_dataset(mdp, n, rng);
    benchmark::DoNotOptimize(data);
  }
  state.counters["steps_per_second"] = benchmark::Counter(
      static_cast<double>(n) * mdp.horizon() * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SampleDataset)
    ->Args({0, 6400})
    ->Args({1, 1000})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace
}  // namespace ilgap

BENCHMARK_MAIN();
