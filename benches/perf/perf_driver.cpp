// Whole-command timing drivers (run under /usr/bin/time -v by
// benches/perf/run.sh):
//   lp          one cold TV-matching solve (MM target), by a CLP algorithm or the
//               staircase IPM, of an instance and dataset written by `ilgap
//               instance` / `ilgap sample`, the same files the SciPy baseline
//               solves;
//   no-regret   the approximate solver's bounds against iterations, beside the
//               LP optimum when --lp is given;
//   large       the approximate solver where no LP fits: a stationary random
//               instance with H·S·A cells (H = 10^4, S = 1000 by default);
//   growth      cold solves (any of lp's solvers) of random instances over H at
//               fixed S and over S at fixed H, and the exponents of CPU time in H and S fitted by
//               log t = c + α log S + β log H (stats/fit.hpp).
// Each prints one JSON object on stdout.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <map>
#include <tuple>

#include <sys/resource.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ilgap/dataset.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/fit.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"
#include "ilgap/no_regret.hpp"
#include "ilgap/staircase_ipm.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

LpAlgorithm parse_lp_algorithm(const std::string& name) {
  for (const auto a :
       {LpAlgorithm::automatic, LpAlgorithm::dual, LpAlgorithm::primal, LpAlgorithm::barrier})
    if (to_string(a) == name) return a;
  throw InputError(fmt::format("unknown LP algorithm '{}'", name));
}

TvMatchingForm parse_form(const std::string& name) {
  for (const auto f : {TvMatchingForm::cover_rows, TvMatchingForm::capped_split})
    if (to_string(f) == name) return f;
  throw InputError(fmt::format("unknown LP form '{}' (cover-rows, capped-split)", name));
}

// A cold solve by one of CLP's algorithms on one LP form, or by the staircase
// IPM (which has its own form and ignores `form`).
struct SolverChoice {
  std::string algorithm = "automatic", form = "cover-rows", kernels;
  int correctors = 0;
  // staircase-ipm: dense or sparse normal equations, and the sparse path's
  // ordering (amd, metis, nesdis) and factorisation (supernodal, simplicial).
  std::string normal = "dense", ordering = "amd", factorisation = "supernodal";
};

StaircaseIpmOptions staircase_options(const SolverChoice& choice) {
  StaircaseIpmOptions o{.correctors = choice.correctors, .kernels = choice.kernels};
  if (choice.normal == "sparse")
    o.normal_equations = NormalEquations::sparse;
  else if (choice.normal != "dense")
    throw InputError(fmt::format("unknown normal equations '{}' (dense, sparse)", choice.normal));
  if (choice.ordering == "metis")
    o.ordering = SparseOrdering::metis;
  else if (choice.ordering == "nesdis")
    o.ordering = SparseOrdering::nested_dissection;
  else if (choice.ordering != "amd")
    throw InputError(fmt::format("unknown ordering '{}' (amd, metis, nesdis)", choice.ordering));
  if (choice.factorisation == "simplicial")
    o.factorisation = SparseFactorisation::simplicial;
  else if (choice.factorisation != "supernodal")
    throw InputError(
        fmt::format("unknown factorisation '{}' (supernodal, simplicial)", choice.factorisation));
  return o;
}

// Solves on a fresh model; `extra` receives the IPM's bounds and kernels.
TvMatchingSolution solve_cold(const TabularMDP& mdp, const Occupancy& target,
                              const Policy& fallback, const SolverChoice& choice,
                              nlohmann::json& extra) {
  if (choice.algorithm == "staircase-ipm") {
    const StaircaseIpmSolution ipm =
        solve_tv_matching_staircase(mdp, target, fallback, staircase_options(choice));
    extra = {{"lower_bound", ipm.lower_bound},
             {"relative_gap", ipm.relative_gap},
             {"regularised_blocks", ipm.regularised_blocks},
             {"factor_nonzeros", ipm.factor_nonzeros},
             {"normal", choice.normal},
             {"kernels", ipm.kernels}};
    if (choice.normal == "sparse")
      extra.update({{"ordering", choice.ordering}, {"factorisation", choice.factorisation}});
    return ipm.solution;
  }
  TvMatchingLp model(mdp, parse_lp_algorithm(choice.algorithm), parse_form(choice.form));
  return model.solve(target, fallback);
}

nlohmann::json history_json(const NoRegretSolution& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : s.history)
    rows.push_back({{"iteration", p.iteration},
                    {"upper", p.upper},
                    {"lower", p.lower},
                    {"seconds", p.seconds}});
  return rows;
}

// A random instance whose kernel, reward and expert are one table used at
// every step, so an instance of any horizon costs S·A·successors entries.
TabularMDP stationary_random(int horizon, int states, int actions, int successors,
                             std::uint64_t seed) {
  InstanceParameters p;
  p.horizon = 2;
  p.states = states;
  p.actions = actions;
  p.seed = seed;
  InstanceSpec spec = random_instance(p, successors);
  spec.name = "stationary-random";
  spec.horizon = horizon;
  spec.rewards.resize(1);
  spec.expert.resize(1);
  return build_mdp(spec);
}

// A random instance (seed 8, `successors` per (s, a)); with window W > 0 each
// successor s' is moved to s + (s' mod (2W + 1)) − W on the ring of S states
// (merging those that meet), so that transitions are local, as in chains and
// grids, instead of an expander.
TabularMDP growth_instance(int horizon, int states, int actions, int successors, int window) {
  InstanceParameters p;
  p.horizon = horizon;
  p.states = states;
  p.actions = actions;
  p.seed = 8;
  InstanceSpec spec = random_instance(p, successors);
  if (window > 0) {
    spec.name = "ring-random";
    for (auto& list : spec.transitions) {
      std::map<std::tuple<int, int, int>, double> merged;
      for (const auto& e : list)
        merged[{e.state, e.action,
                (e.state + e.next_state % (2 * window + 1) - window + states) % states}] +=
            e.probability;
      list.clear();
      for (const auto& [key, probability] : merged)
        list.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), probability});
    }
    spec.parameters["window"] = window;
  }
  return build_mdp(spec);
}

// CPU seconds of this (single-threaded) process: the machine is shared, so
// wall times measure the load more than the solver.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The process's peak resident set so far, in MB.
double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Solves `repeats` targets (independent datasets of `n`) per grid point on
// fresh models; one CellSamples per point with n = S and horizon = H.
nlohmann::json growth(const std::vector<std::pair<int, int>>& points, int actions, int successors,
                      int window, int n, int repeats, const SolverChoice& choice) {
  nlohmann::json rows = nlohmann::json::array();
  std::vector<CellSamples> cells;
  for (const auto& [horizon, states] : points) {
    const TabularMDP mdp = growth_instance(horizon, states, actions, successors, window);
    CellSamples cell{static_cast<double>(states), static_cast<double>(horizon), {}};
    for (int k = 0; k < repeats; ++k) {
      Rng rng(trial_seed(8, mdp.name(), n, horizon, k));
      const Dataset d = sample_dataset(mdp, n, rng);
      const Occupancy target = empirical_occupancy(mdp, d);
      const Policy fallback = behavioural_cloning(mdp, d, {});
      const double start = cpu_seconds();
      nlohmann::json row;
      const auto s = solve_cold(mdp, target, fallback, choice, row);
      const double cpu = cpu_seconds() - start;
      cell.values.push_back(cpu);
      row.update({{"H", horizon},
                  {"S", states},
                  {"A", actions},
                  {"repeat", k},
                  {"cpu_seconds", cpu},
                  {"lp_seconds", s.lp_seconds},
                  {"lp_iterations", s.lp_iterations},
                  {"certificate_residual", s.certificate_residual},
                  {"peak_rss_mb", peak_rss_mb()}});
      rows.push_back(std::move(row));
    }
    cells.push_back(std::move(cell));
  }
  const FitOutcome outcome = fit_exponents(cells, 1000, 8);
  nlohmann::json out = {
      {"algorithm", choice.algorithm}, {"form", choice.form}, {"normal", choice.normal},
      {"successors", successors},      {"window", window},    {"solves", rows}};
  if (!outcome.fit) {
    out["exponent_S"] = nullptr;
    out["no_fit"] = outcome.no_fit_reason;
    return out;
  }
  const ExponentFit& fit = *outcome.fit;
  out["exponent_S"] = fit.alpha;
  out["exponent_S_ci"] = {fit.alpha_ci.lower, fit.alpha_ci.upper};
  if (fit.beta) {
    out["exponent_H"] = *fit.beta;
    out["exponent_H_ci"] = {fit.beta_ci->lower, fit.beta_ci->upper};
  }
  return out;
}

}  // namespace
}  // namespace ilgap

int main(int argc, char** argv) {
  using namespace ilgap;
  CLI::App app("ilgap performance drivers");
  app.require_subcommand(1);

  std::string instance, data;
  SolverChoice choice;
  const auto add_solver_options = [&choice](CLI::App* c) {
    c->add_option("--algorithm", choice.algorithm,
                  "automatic, dual, primal, barrier or staircase-ipm (staircase_ipm.hpp)");
    c->add_option("--form", choice.form, "cover-rows or capped-split (tv_matching.hpp)");
    c->add_option("--kernels", choice.kernels,
                  "staircase-ipm: baseline, avx2 or avx512 (default: the widest)");
    c->add_option("--correctors", choice.correctors,
                  "staircase-ipm: Gondzio correctors per iteration");
    c->add_option("--normal", choice.normal, "staircase-ipm: dense or sparse normal equations");
    c->add_option("--ordering", choice.ordering, "staircase-ipm sparse: amd, metis or nesdis");
    c->add_option("--factorisation", choice.factorisation,
                  "staircase-ipm sparse: supernodal or simplicial");
  };
  auto* lp = app.add_subcommand("lp", "One cold MM solve of an instance and dataset");
  lp->add_option("--instance,-i", instance)->required();
  lp->add_option("--data,-d", data)->required();
  add_solver_options(lp);

  int horizon = 50, states = 20, actions = 4, successors = 5, iterations = 2000, every = 50,
      n = 100;
  double step = 1.0;
  bool with_lp = false;
  auto* nr = app.add_subcommand("no-regret", "Approximate solver's bounds against iterations");
  auto* large = app.add_subcommand("large", "Approximate solver on a stationary instance");
  for (auto* c : {nr, large}) {
    c->add_option("-H", horizon);
    c->add_option("-S", states);
    c->add_option("-A", actions);
    c->add_option("--successors", successors);
    c->add_option("--n", n, "expert trajectories of the target");
    c->add_option("--iterations", iterations);
    c->add_option("--every", every, "record the bounds every so many iterations");
    c->add_option("--step", step, "Hedge step: eta_k = step / sqrt(k)");
  }
  for (auto* c : {nr, large}) {
    c->add_flag("--lp", with_lp, "also solve exactly, by --algorithm, for the optimum");
    add_solver_options(c);
  }

  std::vector<int> horizons{100, 200, 400, 800}, state_counts{25, 50, 100, 200};
  int fixed_states = 50, fixed_horizon = 200, repeats = 3;
  auto* gr = app.add_subcommand("growth", "Solve time over H and S, with fitted exponents");
  gr->add_option("--horizons", horizons, "H at S = --fixed-S");
  gr->add_option("--states", state_counts, "S at H = --fixed-H");
  gr->add_option("--fixed-S", fixed_states);
  gr->add_option("--fixed-H", fixed_horizon);
  gr->add_option("-A", actions);
  gr->add_option("--successors", successors, "successors per (s, a); 0: all states");
  int window = 0;
  gr->add_option("--window", window,
                 "successors within this distance on a ring of states (0: any)");
  gr->add_option("--n", n, "expert trajectories per target");
  gr->add_option("--repeats", repeats, "targets per grid point");
  add_solver_options(gr);
  CLI11_PARSE(app, argc, argv);

  try {
    nlohmann::json out;
    if (gr->parsed()) {
      std::vector<std::pair<int, int>> points;
      for (const int h : horizons) points.emplace_back(h, fixed_states);
      for (const int s : state_counts)
        if (s != fixed_states ||
            std::find(horizons.begin(), horizons.end(), fixed_horizon) == horizons.end())
          points.emplace_back(fixed_horizon, s);
      out = growth(points, actions, successors, window, n, repeats, choice);
    } else if (lp->parsed()) {
      const auto start = std::chrono::steady_clock::now();
      const TabularMDP mdp = read_instance(instance);
      const Dataset d = read_dataset(data, mdp);
      const double read_seconds = seconds_since(start);
      const Occupancy target = empirical_occupancy(mdp, d);
      const Policy fallback = behavioural_cloning(mdp, d, {});
      const auto solve_start = std::chrono::steady_clock::now();
      const double solve_cpu_start = cpu_seconds();
      nlohmann::json extra = nlohmann::json::object();
      const TvMatchingSolution s = solve_cold(mdp, target, fallback, choice, extra);
      out = {{"H", mdp.horizon()},
             {"S", mdp.states()},
             {"A", mdp.actions()},
             {"algorithm", choice.algorithm},
             {"form", choice.form},
             {"read_seconds", read_seconds},
             {"solve_seconds", seconds_since(solve_start)},
             {"solve_cpu_seconds", cpu_seconds() - solve_cpu_start},
             {"lp_seconds", s.lp_seconds},
             {"lp_iterations", s.lp_iterations},
             {"objective", s.objective},
             {"lp_objective", s.lp_objective},
             {"certificate_residual", s.certificate_residual},
             {"peak_rss_mb", peak_rss_mb()}};
      out.update(extra);
    } else {
      const auto start = std::chrono::steady_clock::now();
      InstanceParameters p;
      p.horizon = horizon;
      p.states = states;
      p.actions = actions;
      p.seed = 8;
      const TabularMDP mdp = nr->parsed()
                                 ? build_mdp(random_instance(p, successors))
                                 : stationary_random(horizon, states, actions, successors, 8);
      Rng rng(trial_seed(8, mdp.name(), n, horizon, 0));
      const Dataset d = sample_dataset(mdp, n, rng);
      const Occupancy target = empirical_occupancy(mdp, d);
      const Policy fallback = behavioural_cloning(mdp, d, {});
      const double setup_seconds = seconds_since(start);
      NoRegretOptions options;
      options.iterations = iterations;
      options.report_every = every;
      options.step = step;
      const auto solve_start = std::chrono::steady_clock::now();
      const NoRegretSolution s = solve_tv_matching_no_regret(mdp, target, fallback, options);
      out = {{"H", horizon},
             {"S", states},
             {"A", actions},
             {"successors", successors},
             {"n", n},
             {"cells", static_cast<double>(horizon) * states * actions},
             {"table_bytes", step_matrices_bytes(horizon, states, actions)},
             {"setup_seconds", setup_seconds},
             {"solve_seconds", seconds_since(solve_start)},
             {"iterations", iterations},
             {"step", step},
             {"objective", s.objective},
             {"lower_bound", s.lower_bound},
             {"history", history_json(s)}};
      if (with_lp) {
        const double exact_start = cpu_seconds();
        nlohmann::json extra = nlohmann::json::object();
        const auto exact = solve_cold(mdp, target, fallback, choice, extra);
        out["lp_cpu_seconds"] = cpu_seconds() - exact_start;
        out["lp_objective"] = exact.objective;
        out["lp_seconds"] = exact.lp_seconds;
        out["lp_iterations"] = exact.lp_iterations;
        out["lp_algorithm"] = choice.algorithm;
        out["lp"] = extra;
      }
    }
    std::cout << out.dump(1) << '\n';
  } catch (const std::exception& e) {
    std::cerr << "perf_driver: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
