// ilgap solve: runs BC, MM and RE on one instance and dataset and reports the
// exact gaps, as a table or as one JSON object keyed by algorithm.
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/io.hpp"
#include "ilgap/solve.hpp"
#include "validators.hpp"

namespace ilgap::cli {
namespace {

struct SolveOptions {
  std::string instance, data;
  SolveSettings settings;
  bool json = false;
};

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const Estimate& e) {
  return {{"gap", e.gap},
          {"worst_case_gap", e.worst_case_gap},
          {"estimation_error", optional_json(e.estimation_error)},
          {"objective", optional_json(e.objective)},
          {"lp_seconds", optional_json(e.lp_seconds)},
          {"certificate_residual", optional_json(e.certificate_residual)}};
}

std::string cell(const std::optional<double>& value, const char* format) {
  return value ? fmt::format(fmt::runtime(format), *value) : std::string("-");
}

void print_table(const TabularMDP& mdp, const Dataset& data, const ExpertReference& expert,
                 const std::vector<Estimate>& estimates) {
  std::cout << fmt::format("{}: H = {}, S = {}, A = {}, N = {}, J(expert) = {:.6g}\n", mdp.name(),
                           mdp.horizon(), mdp.states(), mdp.actions(), data.size(), expert.value);
  std::cout << fmt::format("{:<5}{:>14}{:>16}{:>18}{:>14}{:>12}{:>14}\n", "algo", "gap",
                           "worst-case gap", "estimation error", "objective", "LP s",
                           "certificate");
  for (const auto& e : estimates)
    std::cout << fmt::format("{:<5}{:>14.6g}{:>16.6g}{:>18}{:>14}{:>12}{:>14}\n",
                             to_string(e.algorithm), e.gap, e.worst_case_gap,
                             cell(e.estimation_error, "{:.6g}"), cell(e.objective, "{:.6g}"),
                             cell(e.lp_seconds, "{:.2e}"), cell(e.certificate_residual, "{:.1e}"));
}

void run(const SolveOptions& o) {
  const TabularMDP mdp = read_instance(o.instance);
  const Dataset data = read_dataset(o.data, mdp);
  const ExpertReference expert = expert_reference(mdp);
  const std::vector<Estimate> estimates = solve_estimators(mdp, expert, data, o.settings);
  const LpSolverKind kind = lp_solver_kind(o.settings.lp_solver, mdp);
  if (!o.json) {
    if (o.settings.lp_solver == "auto")
      std::cout << fmt::format("LP solver (auto): {}\n", to_string(kind));
    return print_table(mdp, data, expert, estimates);
  }
  nlohmann::json out = nlohmann::json::object();
  for (const auto& e : estimates) {
    out[to_string(e.algorithm)] = to_json(e);
    if (e.objective) out[to_string(e.algorithm)]["lp_solver"] = to_string(kind);
  }
  std::cout << out.dump(2) << '\n';
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto o = std::make_shared<SolveOptions>();
  auto* command = app.add_subcommand(
      "solve", "Run BC, MM and RE on an instance and dataset; report exact gaps");
  command->add_option("--instance,-i", o->instance, "Instance JSON file")->required();
  command->add_option("--data,-d", o->data, "Dataset CSV file")->required();
  command->add_option("--algos", o->settings.algorithms, "Comma-separated estimators: bc, mm, re")
      ->delimiter(',')
      ->default_str("bc,mm,re");
  command->add_option("--split", o->settings.split, "RE: |D1| = floor(split*N) clamped to [1, N-1]")
      ->default_val(0.5);
  command
      ->add_option("--replay", o->settings.replay,
                   "RE: 'exact' (N_rep = infinity, closed form) or a number of BC rollouts")
      ->default_val("exact");
  command->add_option("--replay-seed", o->settings.replay_seed, "RE: seed of the BC rollouts")
      ->default_val(0)
      ->check(seed);
  command
      ->add_option("--re-second-term", o->settings.second_term,
                   "RE: empirical term over 'd2' (Algorithm 1) or 'all' of D")
      ->default_val("d2");
  command
      ->add_option("--bc-fallback", o->settings.fallback,
                   "BC at unseen (s, t): 'uniform' or a fixed action")
      ->default_val("uniform");
  command
      ->add_option("--lp-solver", o->settings.lp_solver,
                   "MM/RE: 'clp' (an exact vertex, CLP), 'staircase-ipm' (interior point on "
                   "the time staircase with dense S x S blocks, certified by bounds; for large H "
                   "and S), 'staircase-ipm-sparse' (the same with sparse normal equations, "
                   "CHOLMOD; for local transitions) or 'auto' (by size and fill, "
                   "docs/performance.md)")
      ->check(CLI::IsMember({"clp", "staircase-ipm", "staircase-ipm-sparse", "auto"}))
      ->default_val("clp");
  command->add_flag("--json", o->json, "Print one JSON object keyed by algorithm");
  command->callback([o] { run(*o); });
}

}  // namespace ilgap::cli
