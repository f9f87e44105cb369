// ilgap bounds: the paper's theory evaluated exactly (bounds/ilgap/theory.hpp,
// rates.hpp): rate functions, expected missing mass, the expected L1 error of an
// empirical distribution, Lemma 7's probability and Theorem main's terms. Each
// sub-subcommand prints an aligned table, or one JSON object with --json.
#include <cmath>
#include <iostream>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ilgap/enumerated_gap.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/expected_gap.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/theory.hpp"
#include "validators.hpp"

namespace ilgap::cli {
namespace {

void print(const nlohmann::json& out) { std::cout << out.dump(2) << '\n'; }

// ---- rates -----------------------------------------------------------------

struct RatesOptions {
  double states = 0, horizon = 0, n = 0, delta = 0.05;
  bool json = false;
};

void run_rates(const RatesOptions& o) {
  nlohmann::json out = {{"states", o.states}, {"horizon", o.horizon}, {"n", o.n}};
  nlohmann::json rates = nlohmann::json::object();
  for (const auto rate : {Rate::bc, Rate::mm, Rate::re, Rate::re_estimation})
    rates[to_string(rate)] = {{"label", rate_label(rate)},
                              {"value", rate_value(rate, o.states, o.horizon, o.n)},
                              {"saturated", rate_saturated(rate, o.states, o.horizon, o.n)},
                              {"alpha", rate_alpha(rate)},
                              {"beta", rate_beta(rate)}};
  out["rates"] = rates;
  out["delta"] = o.delta;
  out["re_tabular_bound"] = re_tabular_bound(o.states, o.horizon, o.n, o.delta);
  if (o.json) return print(out);
  std::cout << fmt::format("S = {}, H = {}, N = {} (rates without constants)\n", o.states,
                           o.horizon, o.n);
  std::cout << fmt::format("{:<15}{:<12}{:>14}{:>11}{:>8}{:>7}\n", "rate", "fast term", "value",
                           "saturated", "alpha", "beta");
  for (const auto& [name, r] : rates.items())
    std::cout << fmt::format("{:<15}{:<12}{:>14.6g}{:>11}{:>8}{:>7}\n", name,
                             r["label"].get<std::string>(), r["value"].get<double>(),
                             r["saturated"].get<bool>() ? "yes" : "no", r["alpha"].get<double>(),
                             r["beta"].get<double>());
  std::cout << fmt::format(
      "Theorem RE-tabular: min(S H^1.5/N, H sqrt(S/N)) log(S H/delta) = "
      "{:.6g} (delta = {})\n",
      out["re_tabular_bound"].get<double>(), o.delta);
}

// ---- missing-mass ----------------------------------------------------------

struct MissingMassOptions {
  std::string instance;
  int n = 0;
  bool json = false;
};

void run_missing_mass(const MissingMassOptions& o) {
  const TabularMDP mdp = read_instance(o.instance);
  const MissingMassReport report = missing_mass_report(mdp, o.n);
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t t = 0; t < report.expected.size(); ++t)
    steps.push_back({{"t", t},
                     {"support", report.support[t]},
                     {"expected_missing_mass", report.expected[t]},
                     {"bound", report.bound[t]}});
  const double total = report.total, bound_total = report.bound_total;
  nlohmann::json out = {{"instance", mdp.name()},    {"n", o.n},          {"states", mdp.states()},
                        {"horizon", mdp.horizon()},  {"per_step", steps}, {"total", total},
                        {"bound_total", bound_total}};
  if (o.json) return print(out);
  std::cout << fmt::format(
      "{}: expected missing mass of the expert's state marginal d^E_t, n = {} samples\n",
      mdp.name(), o.n);
  std::cout << fmt::format("{:>5}{:>9}{:>16}{:>16}\n", "t", "support", "E[missing]",
                           "support/(e n)");
  for (const auto& step : steps)
    std::cout << fmt::format(
        "{:>5}{:>9}{:>16.6g}{:>16.6g}\n", step["t"].get<int>(), step["support"].get<long>(),
        step["expected_missing_mass"].get<double>(), step["bound"].get<double>());
  std::cout << fmt::format("{:>5}{:>9}{:>16.6g}{:>16.6g}  (H S/(e n))\n", "sum", "", total,
                           bound_total);
}

// ---- l1-error --------------------------------------------------------------

struct L1ErrorOptions {
  int states = 0, n = 0;
  std::vector<double> probabilities;
  bool json = false;
};

void run_l1_error(const L1ErrorOptions& o) {
  const bool uniform = o.probabilities.empty();
  if (uniform && o.states < 1) throw InputError("l1-error: give --states or --probs");
  const int states = uniform ? o.states : static_cast<int>(o.probabilities.size());
  const double expected =
      uniform ? expected_l1_error_uniform(states, o.n)
              : expected_l1_error(
                    Eigen::Map<const Eigen::VectorXd>(
                        o.probabilities.data(), static_cast<Eigen::Index>(o.probabilities.size())),
                    o.n);
  nlohmann::json out = {{"states", states},
                        {"n", o.n},
                        {"distribution", uniform ? "uniform" : "given"},
                        {"expected_l1_error", expected},
                        {"expected_tv", expected / 2.0},
                        {"han_bound", han_l1_bound(states, o.n)}};
  out["uniform_asymptote"] =
      uniform ? nlohmann::json(uniform_l1_asymptote(states, o.n)) : nlohmann::json(nullptr);
  if (o.json) return print(out);
  std::cout << fmt::format("E||p_n - p||_1 for n = {} samples from a {} distribution on {} atoms\n",
                           o.n, uniform ? "uniform" : "given", states);
  const auto row = [](const char* name, double value) {
    std::cout << fmt::format("{:<34}{:>14.8g}\n", name, value);
  };
  row("expected L1 error (exact)", expected);
  row("expected TV = L1/2", expected / 2.0);
  row("Han et al. bound sqrt((S-1)/n)", han_l1_bound(states, o.n));
  if (uniform) row("asymptote sqrt(2(S-1)/(pi n))", uniform_l1_asymptote(states, o.n));
}

// ---- lemma7 ----------------------------------------------------------------

struct Lemma7Options {
  int n = 0, monte_carlo = 0, horizon = 4;
  double delta_multiplier = 2.0;
  std::uint64_t seed = 0;
  bool json = false;
};

void run_lemma7(const Lemma7Options& o) {
  const Lemma7Probabilities exact = lemma7_probabilities(o.n, o.delta_multiplier);
  std::optional<Lemma7Estimate> estimate;
  if (o.monte_carlo > 0) {
    InstanceParameters parameters;
    parameters.n = o.n;
    parameters.horizon = o.horizon;
    const TabularMDP mdp = build_mdp(mm_lower_bound(parameters));
    Rng rng(trial_seed(o.seed, mdp.name(), o.n, o.horizon, 0));
    estimate = lemma7_monte_carlo(mdp, o.n, o.monte_carlo, rng, o.delta_multiplier);
  }
  struct Row {
    const char* name;
    double exact;
    EventFrequency Lemma7Estimate::*sampled;
  };
  const Row rows[] = {{"E1", exact.e1, &Lemma7Estimate::e1},
                      {"E2", exact.e2, &Lemma7Estimate::e2},
                      {"E3", exact.e3, &Lemma7Estimate::e3},
                      {"E2&E3", exact.e2_e3, &Lemma7Estimate::e2_e3},
                      {"E1&E2&E3", exact.e1_e2_e3, &Lemma7Estimate::e1_e2_e3}};
  nlohmann::json out = {{"n", o.n},
                        {"delta_multiplier", o.delta_multiplier},
                        {"e2_max_count", exact.e2_max_count},
                        {"e3_max_count", exact.e3_max_count}};
  nlohmann::json events = nlohmann::json::object();
  for (const auto& row : rows) {
    events[row.name]["exact"] = row.exact;
    if (estimate) {
      events[row.name]["monte_carlo"] = ((*estimate).*row.sampled).probability;
      events[row.name]["standard_error"] = ((*estimate).*row.sampled).standard_error;
    }
  }
  out["events"] = events;
  if (estimate)
    out["monte_carlo"] = {{"datasets", o.monte_carlo}, {"seed", o.seed}, {"horizon", o.horizon}};
  if (o.json) return print(out);
  std::cout << fmt::format(
      "Lemma 7 on mm-lower-bound, N = {}: X = #(s_0 = 1) ~ Bin(N, 1/sqrt(N)), Y = #(s_1 = 0) ~ "
      "Bin(N, 1/2)\nE2: X <= {} (X^2 <= N); E3: Y <= {} (Y/N <= 1/2 - {}/sqrt(N))\n",
      o.n, exact.e2_max_count, exact.e3_max_count, o.delta_multiplier);
  std::cout << fmt::format("{:<10}{:>16}", "event", "exact");
  if (estimate) std::cout << fmt::format("{:>16}{:>14}", "monte carlo", "std error");
  std::cout << '\n';
  for (const auto& row : rows) {
    std::cout << fmt::format("{:<10}{:>16.8g}", row.name, row.exact);
    if (estimate)
      std::cout << fmt::format("{:>16.8g}{:>14.3g}", ((*estimate).*row.sampled).probability,
                               ((*estimate).*row.sampled).standard_error);
    std::cout << '\n';
  }
  if (estimate)
    std::cout << fmt::format("({} datasets, H = {}, seed {})\n", o.monte_carlo, o.horizon, o.seed);
}

// ---- theorem-main ----------------------------------------------------------

struct TheoremMainOptions {
  std::string instance, data;
  double split = 0.5, delta = 0.05;
  std::optional<double> log_fmax;
  int replay_rollouts = 0;
  bool json = false;
};

void run_theorem_main(const TheoremMainOptions& o) {
  const TabularMDP mdp = read_instance(o.instance);
  const Dataset data = read_dataset(o.data, mdp);
  const TheoremMainReport report =
      theorem_main_report(mdp, data, o.split, o.replay_rollouts, o.log_fmax, o.delta);
  const int n1 = report.d1_size;
  const TheoremMainParameters& parameters = report.parameters;
  const TheoremMainTerms& terms = report.terms;
  const double re_bound = report.re_tabular_bound;
  const double missing = report.expected_missing_mass_d1;
  nlohmann::json out = {
      {"instance", mdp.name()},
      {"n", data.size()},
      {"d1", n1},
      {"replay_rollouts",
       o.replay_rollouts == 0 ? nlohmann::json("infinity") : nlohmann::json(o.replay_rollouts)},
      {"log_fmax", parameters.log_fmax},
      {"delta", o.delta},
      {"log_factor", terms.log_factor},
      {"L1", terms.l1},
      {"L2", terms.l2},
      {"L3", terms.l3},
      {"tail", terms.tail},
      {"total", terms.total()},
      {"non_membership", terms.non_membership},
      {"expected_missing_mass_d1", missing},
      {"re_tabular_bound", re_bound}};
  if (o.json) return print(out);
  std::cout << fmt::format(
      "{}: H = {}, S = {}, N = {}, |D1| = {}, N_rep = {}, log F_max = {}, delta = {}\n", mdp.name(),
      mdp.horizon(), mdp.states(), data.size(), n1,
      o.replay_rollouts == 0 ? std::string("inf") : std::to_string(o.replay_rollouts),
      parameters.log_fmax, o.delta);
  const auto row = [](const std::string& name, double value) {
    std::cout << fmt::format("{:<54}{:>14.6g}\n", name, value);
  };
  row("L1 = H sum_t E_E[M TV(pi^E_t, pi^BC_t)]", terms.l1);
  row("L2 = H^1.5 sqrt(log(F H/delta)/N sum_t E_E[1-M]/H)", terms.l2);
  row("L3 = H sqrt(log/N_rep) + H log/N_rep", terms.l3);
  row("log(F_max H/delta)/N", terms.tail);
  row("Theorem main: L1 + L2 + L3 + log/N", terms.total());
  row("sum_t E_E[1 - M(s_t,t)] (this D1)", terms.non_membership);
  row("E over D1 of the same (missing mass, |D1|)", missing);
  row("Theorem RE-tabular bound", re_bound);
}

// ---- expected-gap ------------------------------------------------------------

struct ExpectedGapOptions {
  std::string instance, estimator;
  int n = 0, horizon = 0, states = 0, actions = 0;
  bool json = false, enumerate = false;
};

// The instance is built once so that it validates the parameters and resolves
// its default S and A; bounds/ does the rest: a closed-form reduction where
// one exists, else (or with --enumerate) the sum over datasets up to order.
void run_expected_gap(const ExpectedGapOptions& o) {
  InstanceParameters parameters;
  parameters.n = o.n;
  parameters.horizon = o.horizon;
  parameters.states = o.states;
  parameters.actions = o.actions;
  const InstanceSpec spec = make_instance(o.instance, parameters);
  const ExpectedGapQuery query{
      o.instance, parse_algorithm(o.estimator), o.n, o.horizon, spec.states, spec.actions, {}};
  auto exact = o.enumerate ? std::nullopt : expected_gap(query);
  const bool enumerated = !exact;
  if (enumerated)
    exact = enumerated_expected_gap(build_mdp(spec), query.estimator, o.n, query.options);
  const nlohmann::json out = {{"instance", o.instance},
                              {"estimator", o.estimator},
                              {"n", o.n},
                              {"horizon", o.horizon},
                              {"states", spec.states},
                              {"actions", spec.actions},
                              {"lower", exact->lower},
                              {"upper", exact->upper},
                              {"unique", exact->unique},
                              {"bayes_risk", exact->bayes_risk},
                              {"dropped_mass", exact->dropped_mass},
                              {"method", enumerated ? "enumeration" : "closed form"},
                              {"reduction", exact->reduction}};
  if (o.json) return print(out);
  std::cout << fmt::format("{} on {}, N = {}, H = {}, S = {}, A = {}\n", o.estimator, o.instance,
                           o.n, o.horizon, spec.states, spec.actions);
  if (exact->unique)
    std::cout << fmt::format("E[gap] = {:.12g}{}\n", exact->lower,
                             exact->bayes_risk ? " (also the Bayes risk of every offline learner "
                                                 "under the instance's prior)"
                                               : "");
  else
    std::cout << fmt::format(
        "E[gap] over the optimal set: [{:.12g}, {:.12g}] (E[min gap], E[max gap]; "
        "ilgap's LP vertex lies in between)\n",
        exact->lower, exact->upper);
  std::cout << fmt::format(
      "{}: {}\ndropped mass: {:g} (the gap is within H of 0, so the "
      "dropped datasets move E[gap] by at most H times this)\n",
      enumerated ? "enumeration" : "reduction", exact->reduction, exact->dropped_mass);
}

}  // namespace

void add_bounds_command(CLI::App& app) {
  auto* bounds = app.add_subcommand(
      "bounds",
      "Evaluate the paper's theory exactly: rate functions, missing mass, the L1 error of an "
      "empirical distribution, Lemma 7's probability, Theorem main's terms (docs/bounds.md)");
  bounds->require_subcommand(1);

  auto rates = std::make_shared<RatesOptions>();
  auto* rates_command = bounds->add_subcommand(
      "rates",
      "The BC, MM and RE rates (no constants) at S, H, N, whether each saturates, and "
      "Theorem RE-tabular's bound");
  rates_command->add_option("--states,-S", rates->states, "Number of states S")
      ->required()
      ->check(positive_integer);
  rates_command->add_option("--horizon,-H", rates->horizon, "Horizon H")
      ->required()
      ->check(positive_integer);
  rates_command->add_option("--n", rates->n, "Number of expert trajectories N")
      ->required()
      ->check(positive_integer);
  rates_command->add_option("--delta", rates->delta, "Failure probability in log(S H/delta)")
      ->default_val(0.05)
      ->check(fraction);
  rates_command->add_flag("--json", rates->json, "Print one JSON object");
  rates_command->callback([rates] { run_rates(*rates); });

  auto missing = std::make_shared<MissingMassOptions>();
  auto* missing_command = bounds->add_subcommand(
      "missing-mass",
      "Exact expected missing mass sum_s d^E_t(s)(1 - d^E_t(s))^n of the expert's state "
      "marginal per step, beside the bound S/(e n)");
  missing_command->add_option("--instance,-i", missing->instance, "Instance JSON file")->required();
  missing_command->add_option("--n", missing->n, "Number of samples n (e.g. |D1|)")
      ->required()
      ->check(integer_in(0, std::int64_t{1} << 53));
  missing_command->add_flag("--json", missing->json, "Print one JSON object");
  missing_command->callback([missing] { run_missing_mass(*missing); });

  auto l1 = std::make_shared<L1ErrorOptions>();
  auto* l1_command = bounds->add_subcommand(
      "l1-error",
      "Exact E||p_n - p||_1 of the empirical distribution of n samples (de Moivre's binomial "
      "mean absolute deviation), beside sqrt((S-1)/n) and the uniform asymptote");
  auto* states_option =
      l1_command->add_option("--states,-S", l1->states, "Uniform distribution on S atoms")
          ->check(positive_integer);
  l1_command->add_option("--probs", l1->probabilities, "Comma-separated probabilities p1,p2,...")
      ->delimiter(',')
      ->excludes(states_option);
  l1_command->add_option("--n", l1->n, "Number of samples n")->required()->check(positive_integer);
  l1_command->add_flag("--json", l1->json, "Print one JSON object");
  l1_command->callback([l1] { run_l1_error(*l1); });

  auto lemma7 = std::make_shared<Lemma7Options>();
  auto* lemma7_command = bounds->add_subcommand(
      "lemma7",
      "Exact Pr(E1), Pr(E2), Pr(E3), Pr(E2 & E3), Pr(E1 & E2 & E3) of Lemma 7 on mm-lower-bound, "
      "optionally beside a Monte Carlo estimate on sampled datasets");
  lemma7_command->add_option("--n", lemma7->n, "Number of expert trajectories N")
      ->required()
      ->check(positive_integer);
  lemma7_command
      ->add_option("--delta-multiplier", lemma7->delta_multiplier,
                   "c in E3's delta >= c/sqrt(N) (the paper: 2)")
      ->default_val(2.0)
      ->check(non_negative);
  lemma7_command
      ->add_option("--monte-carlo", lemma7->monte_carlo,
                   "Also sample this many datasets of mm-lower-bound (0: exact only)")
      ->default_val(0)
      ->check(integer_in(0, 1000000000));
  lemma7_command
      ->add_option("--seed", lemma7->seed,
                   "Base seed; the stream is trial_seed(seed, mm-lower-bound, N, H, 0)")
      ->default_val(0)
      ->check(seed);
  lemma7_command->add_option("--horizon,-H", lemma7->horizon, "Horizon of the sampled instance")
      ->default_val(4)
      ->check(CLI::Range(4, 1 << 20));
  lemma7_command->add_flag("--json", lemma7->json, "Print one JSON object");
  lemma7_command->callback([lemma7] { run_lemma7(*lemma7); });

  auto main_terms = std::make_shared<TheoremMainOptions>();
  auto* main_command = bounds->add_subcommand(
      "theorem-main",
      "Theorem main's L1, L2, L3 computed exactly for the tabular oracle and BC trained on D1 "
      "(the first floor(split*N) trajectories), beside Theorem RE-tabular's bound");
  main_command->add_option("--instance,-i", main_terms->instance, "Instance JSON file")->required();
  main_command->add_option("--data,-d", main_terms->data, "Dataset CSV file")->required();
  main_command
      ->add_option("--split", main_terms->split, "|D1| = floor(split*N) clamped to [1, N-1]")
      ->default_val(0.5)
      ->check(fraction);
  main_command->add_option("--delta", main_terms->delta, "Failure probability delta")
      ->default_val(0.05)
      ->check(fraction);
  main_command
      ->add_option(
          "--log-fmax", main_terms->log_fmax,
          "log F_max (default: S, the tabular class's effective F_max ~ e^S, Appendix RE-tabular)")
      ->check(non_negative);
  main_command
      ->add_option("--n-rep", main_terms->replay_rollouts,
                   "N_rep for Theorem main-general's L3 (0: infinity)")
      ->default_val(0)
      ->check(integer_in(0, 1000000000));
  main_command->add_flag("--json", main_terms->json, "Print one JSON object");
  main_command->callback([main_terms] { run_theorem_main(*main_terms); });
  auto expected = std::make_shared<ExpectedGapOptions>();
  auto* expected_command = bounds->add_subcommand(
      "expected-gap",
      "The exact E[gap] of an estimator on a lower-bound instance over the data "
      "distribution, or its range over the LP's optimal set: a closed-form reduction where one "
      "exists, else a sum over the datasets up to order on small instances (docs/bounds.md)");
  expected_command->add_option("--instance,-i", expected->instance, "Instance name")->required();
  expected_command->add_option("--estimator,-e", expected->estimator, "bc, mm or re")->required();
  expected_command->add_option("--n", expected->n, "Number of expert trajectories N")
      ->required()
      ->check(positive_integer);
  expected_command->add_option("--horizon,-H", expected->horizon, "Horizon H")
      ->required()
      ->check(positive_integer);
  expected_command
      ->add_option("--states,-S", expected->states, "Number of states (0: the instance's default)")
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  expected_command
      ->add_option("--actions,-A", expected->actions,
                   "Number of actions (0: the instance's default)")
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  expected_command->add_flag("--enumerate", expected->enumerate,
                             "Sum over the datasets even where a closed form exists (a check)");
  expected_command->add_flag("--json", expected->json, "Print one JSON object");
  expected_command->callback([expected] { run_expected_gap(*expected); });
}

}  // namespace ilgap::cli
