// ilgap search FAMILY --estimator E --n N -H H --out DIR: worst-case instance
// search over a parameterised family with NLopt (docs/search.md).
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/search.hpp"
#include "validators.hpp"

namespace ilgap::cli {
namespace {

std::string family_help() {
  std::string text = "Family:";
  for (const auto& family : instance_families()) {
    std::vector<std::string> names;
    for (const auto& p : family.parameters)
      names.push_back(fmt::format("{} in [{}, {}]", p.name, p.lower, p.upper));
    text += fmt::format("\n  {} (S = {}, A = {}; contains {}): {}\n    {}", family.name,
                        family.states, family.actions, family.reference_instance, family.summary,
                        fmt::join(names, ", "));
  }
  return text;
}

// "gamma=0.3,mix=0.5" (every parameter of the family) → θ.
std::vector<double> parse_start(const InstanceFamily& family,
                                const std::vector<std::string>& items) {
  std::map<std::string, double> values;
  for (const auto& item : items) {
    const auto equals = item.find('=');
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item.substr(equals + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (equals == std::string::npos || used == 0 || used != item.size() - equals - 1)
      throw InputError(fmt::format("--start: '{}' is not NAME=NUMBER", item));
    values[item.substr(0, equals)] = value;
  }
  try {
    return family_point(family, values);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--start: {}", e.what()));
  }
}

std::string point_text(const InstanceFamily& family, const PointValue& value) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < value.theta.size(); ++i)
    parts.push_back(fmt::format("{}={:.4g}", family.parameters[i].name, value.theta[i]));
  return fmt::format("{}", fmt::join(parts, " "));
}

}  // namespace

void add_search_command(CLI::App& app) {
  struct Options {
    std::string family, estimator = "mm", method = "local", out;
    std::vector<std::string> start;
    SearchProblem problem;
    SearchSettings settings;
    int seed = 1;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "search",
      "Worst-case instance search: maximise an estimator's mean gap / rate at (N, H) over an "
      "instance family (NLopt; common random numbers); writes instance.json, sweep.json and "
      "search.json");
  command->footer(family_help());
  command->add_option("family", o->family, "Instance family (listed below)")->required();
  command
      ->add_option("--estimator,-e", o->estimator, "Estimator whose gap is maximised: bc, mm, re")
      ->default_val("mm");
  command->add_option("--n", o->problem.n, "Number of expert trajectories N")
      ->default_val(100)
      ->check(CLI::Range(2, 1000000));
  command->add_option("--horizon,-H", o->problem.horizon, "Horizon H")
      ->default_val(10)
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--trials", o->problem.trials,
                   "Datasets per evaluation (the same streams at every point)")
      ->default_val(32)
      ->check(CLI::Range(1, 1000000));
  command->add_option("--seed", o->seed, "Base seed of the datasets' streams (and of GN_ISRES)")
      ->default_val(1)
      ->check(CLI::Range(0, 2147483647));
  command
      ->add_option("--method", o->method,
                   "local: LN_SBPLX from --start; global: GN_ISRES over the box, then LN_SBPLX")
      ->default_val("local");
  command->add_option("--evaluations", o->settings.evaluations, "Objective evaluations in all")
      ->default_val(200)
      ->check(CLI::Range(1, 1000000));
  command
      ->add_option("--start", o->start,
                   "Start point NAME=VALUE for every parameter (default: the box's centre)")
      ->delimiter(',');
  command->add_option("--tolerance", o->settings.tolerance, "Relative tolerance on θ (LN_SBPLX)")
      ->default_val(1e-4)
      ->check(positive);
  command
      ->add_option("--threads,-j", o->problem.threads,
                   "Worker threads per evaluation (results do not depend on it)")
      ->default_val(1)
      ->check(thread_count);
  command->add_option("--out,-o", o->out, "Output directory")->required();
  command->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  command->callback([o] {
    auto& problem = o->problem;
    problem.family = find_family(o->family);
    problem.estimator = parse_algorithm(o->estimator);
    problem.seed = static_cast<std::uint64_t>(o->seed);
    if (problem.horizon < problem.family.min_horizon)
      throw InputError(fmt::format("--horizon: {} is below {}'s minimum {}", problem.horizon,
                                   problem.family.name, problem.family.min_horizon));
    o->settings.method = parse_search_method(o->method);
    if (!o->start.empty()) o->settings.start = parse_start(problem.family, o->start);
    const auto& family = problem.family;
    SearchProgress progress;
    if (!o->quiet)
      progress = [&family, total = o->settings.evaluations](int k, const PointValue& current,
                                                            const PointValue& best) {
        std::cerr << fmt::format("[{:>4}/{}] gap/rate {:.5g} ± {:.2g} at {}   best {:.5g}\n", k,
                                 total, current.normalised_gap, current.standard_error,
                                 point_text(family, current), best.normalised_gap);
      };
    const SearchResult result = search_worst_case(problem, o->settings, progress);
    write_search_outputs(o->out, problem, o->settings, result);
    std::cout << fmt::format(
        "ilgap search {} ({}, N = {}, H = {}, {} trials, seed {}, {} evaluations)\n"
        "  best:      gap/rate {:.6g} ± {:.2g} (mean gap {:.6g}) at {}\n"
        "  start:     gap/rate {:.6g} at {}\n"
        "  {}: gap/rate {:.6g} ± {:.2g} at {}\n"
        "  wrote {}/instance.json, sweep.json, search.json\n",
        family.name, to_string(problem.estimator), problem.n, problem.horizon, problem.trials,
        problem.seed, result.history.size(), result.best.normalised_gap, result.best.standard_error,
        result.best.mean_gap, point_text(family, result.best), result.start.normalised_gap,
        point_text(family, result.start), family.reference_instance,
        result.reference.normalised_gap, result.reference.standard_error,
        point_text(family, result.reference), o->out);
  });
}

}  // namespace ilgap::cli
