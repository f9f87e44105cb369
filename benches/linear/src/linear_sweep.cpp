// Linear sweeps: configuration, the trial loop and trials.csv (linear_sweep.hpp).
#include "ilgap/linear_sweep.hpp"

#include <chrono>
#include <ostream>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/linear_theory.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {
namespace {

std::vector<int> positive_list(const nlohmann::json& object, const char* key,
                               const JsonLocation& where, int minimum) {
  const JsonLocation at = where.member(key);
  const auto& array = json_array(json_required(object, key, where), at, "an array of integers");
  if (array.empty()) at.fail("is empty");
  std::vector<int> values;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const int v = json_int(array[i], at[i]);
    if (v < minimum) at[i].fail(fmt::format("{} is below the minimum {}", v, minimum));
    values.push_back(v);
  }
  return values;
}

MarginOracleOptions parse_epsilon(const nlohmann::json& value, const JsonLocation& where) {
  MarginOracleOptions o;
  if (value.is_string()) {
    const std::string rule = json_string(value, where);
    if (rule == "exact") return o;
    where.fail(fmt::format("expected \"exact\" or an object with a rule, got \"{}\"", rule));
  }
  json_object(value, where);
  json_reject_unknown(value, {"rule", "value", "delta", "c_min"}, where);
  const std::string rule = json_string(json_required(value, "rule", where), where.member("rule"));
  if (rule == "exact") {
    o.rule = EpsilonRule::exact;
  } else if (rule == "fixed") {
    o.rule = EpsilonRule::fixed;
    o.value = json_number(json_required(value, "value", where), where.member("value"));
    if (!(o.value >= 0.0)) where.member("value").fail(fmt::format("{} is negative", o.value));
  } else if (rule == "bound") {
    o.rule = EpsilonRule::bound;
    if (value.contains("delta")) o.delta = json_number(value["delta"], where.member("delta"));
    if (value.contains("c_min")) o.c_min = json_number(value["c_min"], where.member("c_min"));
    if (!(o.delta > 0.0 && o.delta < 1.0))
      where.member("delta").fail(fmt::format("{} is not in (0, 1)", o.delta));
    if (!(o.c_min > 0.0)) where.member("c_min").fail(fmt::format("{} is not positive", o.c_min));
  } else {
    where.member("rule").fail(
        fmt::format("expected \"exact\", \"fixed\" or \"bound\", got \"{}\"", rule));
  }
  return o;
}

std::string optional_number(const std::optional<double>& value) {
  return value ? fmt::format("{:.17g}", *value) : std::string();
}

}  // namespace

LinearSweepConfig parse_linear_sweep_config(const nlohmann::json& document,
                                            const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(document,
                      {"name", "description", "seed", "trials", "instance", "estimators",
                       "margin_floor", "grids"},
                      root);
  LinearSweepConfig c;
  c.document = document;
  c.name = json_string(json_required(document, "name", root), root.member("name"));
  if (document.contains("description"))
    c.description = json_string(document["description"], root.member("description"));
  const int seed = json_int(json_required(document, "seed", root), root.member("seed"));
  if (seed < 0) root.member("seed").fail(fmt::format("{} is negative", seed));
  c.seed = static_cast<std::uint64_t>(seed);
  c.trials = json_int(json_required(document, "trials", root), root.member("trials"));
  if (c.trials < 1) root.member("trials").fail(fmt::format("{} is below 1", c.trials));

  const auto& instance = json_required(document, "instance", root);
  const JsonLocation at_instance = root.member("instance");
  json_object(instance, at_instance);
  for (const char* key : {"dimension", "horizon"})
    if (instance.contains(key))
      at_instance.member(key).fail("comes from the grids, not the instance");
  c.instance = parse_linear_instance(instance, source + " (instance)");

  if (document.contains("estimators")) {
    const auto& e = document["estimators"];
    const JsonLocation at = root.member("estimators");
    json_object(e, at);
    json_reject_unknown(e, {"split", "epsilon", "solve_lp", "re_second_term"}, at);
    if (e.contains("split")) {
      c.options.split = json_number(e["split"], at.member("split"));
      if (!(c.options.split > 0.0 && c.options.split < 1.0))
        at.member("split").fail(fmt::format("{} is not in (0, 1)", c.options.split));
    }
    if (e.contains("epsilon")) c.options.oracle = parse_epsilon(e["epsilon"], at.member("epsilon"));
    if (e.contains("solve_lp")) {
      if (!e["solve_lp"].is_boolean()) json_expected(at.member("solve_lp"), "a boolean", e["solve_lp"]);
      c.options.solve_lp = e["solve_lp"].get<bool>();
    }
    if (e.contains("re_second_term")) {
      const std::string term = json_string(e["re_second_term"], at.member("re_second_term"));
      if (term != "d2" && term != "all")
        at.member("re_second_term").fail(fmt::format("expected \"d2\" or \"all\", got \"{}\"", term));
      c.options.second_term = term == "all" ? SecondTerm::all : SecondTerm::d2;
    }
  }
  if (document.contains("margin_floor")) {
    c.margin_floor = json_number(document["margin_floor"], root.member("margin_floor"));
    if (!(c.margin_floor > 0.0 && c.margin_floor < 1.0))
      root.member("margin_floor").fail(fmt::format("{} is not in (0, 1)", c.margin_floor));
  }
  const JsonLocation at_grids = root.member("grids");
  const auto& grids = json_array(json_required(document, "grids", root), at_grids, "an array");
  if (grids.empty()) at_grids.fail("is empty");
  for (std::size_t g = 0; g < grids.size(); ++g) {
    const JsonLocation at = at_grids[g];
    json_object(grids[g], at);
    json_reject_unknown(grids[g], {"dimensions", "horizons", "n"}, at);
    c.grids.push_back({positive_list(grids[g], "dimensions", at, 1),
                       positive_list(grids[g], "horizons", at, 1),
                       positive_list(grids[g], "n", at, 2)});
  }
  return c;
}

std::vector<LinearTrialRow> run_linear_sweep(const LinearSweepConfig& config,
                                             const std::filesystem::path& out_dir,
                                             std::ostream* log) {
  std::vector<LinearTrialRow> rows;
  for (const auto& grid : config.grids)
    for (const int d : grid.dimensions)
      for (const int H : grid.horizons) {
        LinearInstanceParameters p = config.instance;
        p.dimension = d;
        p.horizon = H;
        const LinearMDP mdp = build_linear_mdp(linear_instance(p));
        const Occupancy expert = linear_occupancy(mdp, linear_expert_policy(mdp));
        std::optional<LinearMatchingLp> lp;
        if (config.options.solve_lp) lp.emplace(mdp);
        const std::string identity = fmt::format("{}-d{}", mdp.name(), d);
        const auto cell_start = std::chrono::steady_clock::now();
        for (const int n : grid.n)
          for (int trial = 0; trial < config.trials; ++trial) {
            const auto start = std::chrono::steady_clock::now();
            LinearTrialRow row;
            row.dimension = d;
            row.horizon = H;
            row.n = n;
            row.trial = trial;
            row.seed = trial_seed(config.seed, identity, n, H, trial);
            Rng rng(row.seed);
            const Dataset data = sample_linear_dataset(mdp, n, rng);
            row.outcome = run_linear_estimators(mdp, expert, data, config.options,
                                                lp ? &*lp : nullptr);
            std::vector<double> margins, weights;
            for (int s = 0; s < mdp.good_states(); ++s) {
              margins.push_back(linear_margin(mdp, 0, s, row.outcome.bc_d1.at(0).theta));
              weights.push_back(mdp.initial()(s));
            }
            row.weak_margin_mu = measured_weak_margin(margins, weights, config.margin_floor);
            row.outcome.bc_d1 = {};  // not needed past this point
            row.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            rows.push_back(std::move(row));
          }
        if (log)
          *log << fmt::format("linear sweep {}: d = {}, H = {} done in {:.1f} s\n", config.name,
                              d, H,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                            cell_start)
                                  .count())
               << std::flush;
      }
  std::filesystem::create_directories(out_dir);
  const nlohmann::json summary = summarise_linear_sweep(config, rows);
  write_file_atomically(out_dir / "trials.csv", linear_trials_csv(rows));
  write_file_atomically(out_dir / "summary.json", summary.dump(2) + "\n");
  write_file_atomically(out_dir / "summary.md", linear_summary_markdown(summary));
  return rows;
}

std::string linear_trials_csv(const std::vector<LinearTrialRow>& rows) {
  std::string out =
      "dimension,horizon,n,trial,seed,bc_gap,bc_parameter_error,bc_angle,bc_disagreement,"
      "re_estimation_error,re_gap,re_objective,re_unmasked,re_epsilon,re_parameter_error,"
      "re_agreement_violations,mm_estimation_error,mm_gap,mm_objective,weak_margin_mu,seconds,"
      "re_estimation_error_l2,mm_estimation_error_l2\n";
  for (const auto& r : rows) {
    const auto& o = r.outcome;
    out += fmt::format(
        "{},{},{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.17g},{},{},{:.17g},{:.3f},{:.17g},{:.17g}\n",
        r.dimension, r.horizon, r.n, r.trial, r.seed, o.bc_gap, o.bc_parameter_error, o.bc_angle,
        o.bc_disagreement, o.re_estimation_error, optional_number(o.re_gap),
        optional_number(o.re_objective), o.re_unmasked, o.re_epsilon, o.re_parameter_error,
        o.re_agreement_violations, o.mm_estimation_error, optional_number(o.mm_gap),
        optional_number(o.mm_objective), r.weak_margin_mu, r.seconds, o.re_estimation_error_l2,
        o.mm_estimation_error_l2);
  }
  return out;
}

}  // namespace ilgap
