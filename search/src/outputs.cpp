// The files `ilgap search` writes (docs/search.md).

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "ilgap/io.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/search.hpp"
#include "ilgap/sweep_config.hpp"

namespace ilgap {
namespace {

using nlohmann::json;

json point_json(const InstanceFamily& family, const PointValue& value) {
  return {{"theta", named_point(family, value.theta)},
          {"mean_gap", value.mean_gap},
          {"normalised_gap", value.normalised_gap},
          {"standard_error", value.standard_error}};
}

// Sorted distinct values of `values`, each at least `minimum`.
std::vector<int> ladder(std::initializer_list<int> values, int minimum) {
  std::set<int> distinct;
  for (const int v : values) distinct.insert(std::max(v, minimum));
  return {distinct.begin(), distinct.end()};
}

}  // namespace

json search_sweep_config(const SearchProblem& problem, const PointValue& best) {
  const int n = problem.n, h = problem.horizon;
  const json grid = {{"family", problem.family.name},
                     {"theta", named_point(problem.family, best.theta)},
                     {"horizons", ladder({h / 2, h, 2 * h}, problem.family.min_horizon)},
                     {"n", ladder({n / 4, n / 2, n, 2 * n, 4 * n}, 2)}};
  return {
      {"name", fmt::format("search-{}-{}", problem.family.name, to_string(problem.estimator))},
      {"description",
       fmt::format("The hardest {} point ilgap search found for {} at N = {}, H = {} "
                   "(normalised gap {:.6g}); cell (N, H) with this seed repeats its trials.",
                   problem.family.name, to_string(problem.estimator), n, h, best.normalised_gap)},
      {"seed", problem.seed},
      {"trials", problem.trials},
      {"estimators", {"bc", "mm", "re"}},
      {"options",
       {{"split", 0.5}, {"replay", "exact"}, {"re_second_term", "d2"}, {"bc_fallback", "uniform"}}},
      {"grids", json::array({grid})}};
}

json search_report(const SearchProblem& problem, const SearchSettings& settings,
                   const SearchResult& result) {
  const auto& family = problem.family;
  json parameters = json::array();
  for (const auto& p : family.parameters)
    parameters.push_back({{"name", p.name},
                          {"lower", p.lower},
                          {"upper", p.upper},
                          {"reference", p.reference},
                          {"meaning", p.meaning}});
  json history = json::array();
  for (const auto& value : result.history) history.push_back(point_json(family, value));
  const Rate rate = estimator_rate(problem.estimator);
  return {{"version", ILGAP_VERSION},
          {"family", family.name},
          {"reference_instance", family.reference_instance},
          {"estimator", to_string(problem.estimator)},
          {"n", problem.n},
          {"horizon", problem.horizon},
          {"trials", problem.trials},
          {"seed", problem.seed},
          {"method", to_string(settings.method)},
          {"evaluations", settings.evaluations},
          {"tolerance", settings.tolerance},
          {"rate", rate_label(rate)},
          {"rate_value", rate_value(rate, family.states, problem.horizon, problem.n)},
          {"parameters", parameters},
          {"start", point_json(family, result.start)},
          {"best", point_json(family, result.best)},
          {"reference", point_json(family, result.reference)},
          {"history", history}};
}

void write_search_outputs(const std::filesystem::path& dir, const SearchProblem& problem,
                          const SearchSettings& settings, const SearchResult& result) {
  InstanceSpec spec =
      build_family_instance(problem.family, result.best.theta, problem.n, problem.horizon);
  spec.parameters["search_seed"] = static_cast<double>(problem.seed);
  const TabularMDP mdp = build_mdp(spec);
  const json sweep = search_sweep_config(problem, result.best);
  // The configuration must be one `ilgap sweep` accepts before anything is written.
  parse_sweep_config(sweep, (dir / "sweep.json").string());
  std::filesystem::create_directories(dir);
  write_instance(mdp, dir / "instance.json");
  write_file_atomically(dir / "sweep.json", sweep.dump(2) + "\n");
  write_file_atomically(dir / "search.json",
                        search_report(problem, settings, result).dump(2) + "\n");
}

}  // namespace ilgap
