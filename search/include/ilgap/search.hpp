#pragma once
// Worst-case instance search (docs/search.md): maximise an estimator's Monte
// Carlo mean imitation gap, divided by its rate at (N, H), over the points θ
// of an instance family, with NLopt's derivative-free optimisers (LN_SBPLX
// locally, GN_ISRES globally). Every evaluation uses the same datasets' random
// streams (common random numbers: trial k draws from the sweep's stream of the
// cell, trial_seed(seed, "<family>/S=<S>/A=<A>", N, H, k)), so the objective
// is a deterministic, piecewise smooth function of θ, and a sweep of the found
// point at the same cell and seed reproduces its trials.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/estimators.hpp"
#include "ilgap/families.hpp"

namespace ilgap {

struct SearchProblem {
  InstanceFamily family;
  Algorithm estimator = Algorithm::mm;
  int n = 100, horizon = 10;
  int trials = 32;
  std::uint64_t seed = 1;
  int threads = 1;  // the value does not depend on it
};

// One evaluated point.
struct PointValue {
  std::vector<double> theta;
  double mean_gap = 0.0;
  double normalised_gap = 0.0;  // mean_gap / rate (the objective)
  double standard_error = 0.0;  // of normalised_gap, over the trials
};

// The objective at θ: the mean over `trials` datasets of J(π^E) − J(π̂), with
// the default estimator options (split ½, N_rep = ∞, D2, uniform BC fallback),
// divided by the estimator's rate min(H, …) at (S, H, N). Throws InputError for
// θ outside the family's box, SolverError if an LP fails.
PointValue evaluate_point(const SearchProblem& problem, std::span<const double> theta);

enum class SearchMethod {
  local,   // LN_SBPLX from the start point
  global,  // GN_ISRES over the box (¾ of the evaluations), then LN_SBPLX from its best
};
std::string to_string(SearchMethod method);
SearchMethod parse_search_method(const std::string& name);  // throws InputError

struct SearchSettings {
  SearchMethod method = SearchMethod::local;
  int evaluations = 200;      // objective evaluations in all
  std::vector<double> start;  // empty: the centre of the box
  double tolerance = 1e-4;    // relative tolerance on θ (the local optimiser's stop)
};

struct SearchResult {
  PointValue start, best;
  PointValue reference;             // the family's named instance, same streams
  std::vector<PointValue> history;  // every evaluation, in order
};

// Called after every evaluation with its 1-based index.
using SearchProgress =
    std::function<void(int evaluation, const PointValue& current, const PointValue& best)>;

SearchResult search_worst_case(const SearchProblem& problem, const SearchSettings& settings,
                               const SearchProgress& progress = {});

// The files of `ilgap search --out DIR` (docs/search.md): instance.json (the
// best point as an instance, loadable by `ilgap solve`), sweep.json (a sweep
// configuration around the searched cell) and search.json (settings, seed,
// the best, start and reference points, every evaluation).
nlohmann::json search_sweep_config(const SearchProblem& problem, const PointValue& best);
nlohmann::json search_report(const SearchProblem& problem, const SearchSettings& settings,
                             const SearchResult& result);
void write_search_outputs(const std::filesystem::path& dir, const SearchProblem& problem,
                          const SearchSettings& settings, const SearchResult& result);

}  // namespace ilgap
