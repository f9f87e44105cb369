#include "ilgap/summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "ilgap/bound_check.hpp"
#include "ilgap/claims.hpp"
#include "ilgap/confidence_bounds.hpp"
#include "ilgap/expected_gap.hpp"
#include "ilgap/fit.hpp"
#include "ilgap/io.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/rng.hpp"
#include "trial.hpp"

namespace ilgap {
namespace {

using nlohmann::json;

enum class Metric { gap, worst_case_gap, estimation_error };
constexpr Metric kMetrics[] = {Metric::gap, Metric::worst_case_gap, Metric::estimation_error};

std::string metric_name(Metric m) {
  switch (m) {
    case Metric::gap:
      return "gap";
    case Metric::worst_case_gap:
      return "worst_case_gap";
    case Metric::estimation_error:
      return "estimation_error";
  }
  return "?";
}

std::optional<double> metric_value(const TrialRow& r, Metric m) {
  switch (m) {
    case Metric::gap:
      return r.gap;
    case Metric::worst_case_gap:
      return r.worst_case_gap;
    case Metric::estimation_error:
      return r.estimation_error;
  }
  return std::nullopt;
}

// What theory says about one (instance, estimator, metric): the instance's
// claim (instances/claims.hpp) and the rate it is judged against.
struct Claim {
  Rate rate;
  enum Kind { none, exponents, upper_bound } kind = none;
};

Claim claim_for(const std::string& instance, Algorithm estimator, Metric metric) {
  const Claim unclaimed{estimator_rate(estimator), Claim::none};
  if (metric == Metric::worst_case_gap) return unclaimed;
  const auto claim =
      ilgap::claim_for(instance, estimator,
                       metric == Metric::gap ? ClaimMetric::gap : ClaimMetric::estimation_error);
  if (!claim) return unclaimed;
  const Rate rate = claim->metric == ClaimMetric::estimation_error ? Rate::re_estimation
                                                                   : estimator_rate(estimator);
  return {rate, claim->kind == ClaimKind::exponents ? Claim::exponents : Claim::upper_bound};
}

struct Family {
  std::string instance;
  int states, actions;
  auto operator<=>(const Family&) const = default;
};

using CellKey = std::pair<int, int>;  // (horizon, n)

// rows grouped by family, estimator, cell; values in trial order.
using Grouped =
    std::map<Family, std::map<Algorithm, std::map<CellKey, std::vector<const TrialRow*>>>>;

Grouped group(const std::vector<TrialRow>& rows) {
  Grouped grouped;
  for (const auto& r : rows)
    grouped[{r.instance, r.states, r.actions}][r.estimator][{r.horizon, r.n}].push_back(&r);
  return grouped;
}

json interval_json(const Interval& i) { return json::array({i.lower, i.upper}); }

std::string ci_text(const json& ci) {
  return fmt::format("[{:.3f}, {:.3f}]", ci[0].get<double>(), ci[1].get<double>());
}

std::string exponent_verdict(const ExponentFit& fit, double alpha, double beta) {
  auto misses = [](double estimate, const Interval& ci, double theory) {
    return !(theory >= ci.lower && theory <= ci.upper) &&
           std::abs(estimate - theory) > kExponentTolerance;
  };
  std::vector<std::string> problems;
  if (misses(fit.alpha, fit.alpha_ci, alpha))
    problems.push_back(fmt::format("α misses by {:+.3f}", fit.alpha - alpha));
  if (fit.beta && misses(*fit.beta, *fit.beta_ci, beta))
    problems.push_back(fmt::format("β misses by {:+.3f}", *fit.beta - beta));
  if (problems.empty()) return "consistent";
  std::string text;
  for (const auto& p : problems) text += (text.empty() ? "" : "; ") + p;
  return "inconsistent: " + text;
}

json fit_json(const ExponentFit& fit) {
  json out = {{"alpha", fit.alpha},
              {"alpha_ci", interval_json(fit.alpha_ci)},
              {"constant", fit.constant},
              {"cells_used", fit.cells_used},
              {"bootstrap_replicates", fit.bootstrap_replicates}};
  out["beta"] = fit.beta ? json(*fit.beta) : json(nullptr);
  out["beta_ci"] = fit.beta_ci ? interval_json(*fit.beta_ci) : json(nullptr);
  // γ only where the cells span several S (state fits), so that the per-S
  // fits' entries keep their fields.
  if (fit.gamma) {
    out["gamma"] = *fit.gamma;
    out["gamma_ci"] = interval_json(*fit.gamma_ci);
  }
  return out;
}

std::uint64_t fit_seed(std::uint64_t base, const Family& f, Algorithm e, Metric m) {
  const std::uint64_t words[] = {fnv1a(f.instance), static_cast<std::uint64_t>(f.states),
                                 static_cast<std::uint64_t>(e), static_cast<std::uint64_t>(m)};
  return mix_seed(base, words);
}

json fit_entry(const SweepConfig& config, const Family& family, Algorithm estimator, Metric metric,
               const std::map<CellKey, std::vector<const TrialRow*>>& cells) {
  const Claim claim = claim_for(family.instance, estimator, metric);
  json entry = {{"instance", family.instance},   {"states", family.states},
                {"actions", family.actions},     {"estimator", to_string(estimator)},
                {"metric", metric_name(metric)}, {"rate", rate_label(claim.rate)}};
  std::vector<CellSamples> samples, ratios;
  std::vector<json> excluded;
  for (const auto& [key, trial_rows] : cells) {
    const auto [horizon, n] = key;
    // Saturation only matters where the fit is compared with a rate.
    if (claim.kind != Claim::none && rate_saturated(claim.rate, family.states, horizon, n)) {
      excluded.push_back({{"horizon", horizon}, {"n", n}});
      continue;
    }
    const double rate = rate_value(claim.rate, family.states, horizon, n);
    CellSamples cell{static_cast<double>(n), static_cast<double>(horizon), {}}, ratio = cell;
    for (const auto* r : trial_rows) {
      const double v = *metric_value(*r, metric);
      cell.values.push_back(v);
      ratio.values.push_back(v / rate);
    }
    samples.push_back(std::move(cell));
    ratios.push_back(std::move(ratio));
  }
  entry["saturated_cells_excluded"] = excluded;
  const auto seed = fit_seed(config.seed, family, estimator, metric);
  // The largest cell mean of metric / rate: the constant an upper bound needs.
  double worst = 0.0;
  int zero_cells = 0;
  for (const auto& c : ratios) {
    double mean = 0.0;
    for (const double v : c.values) mean += v / static_cast<double>(c.values.size());
    worst = std::max(worst, mean);
    zero_cells += mean == 0.0;
  }
  const FitOutcome outcome = fit_exponents(samples, kBootstrapReplicates, seed);
  const FitOutcome ratio_outcome = claim.kind == Claim::upper_bound && outcome.fit
                                       ? fit_exponents(ratios, kBootstrapReplicates, seed + 1)
                                       : FitOutcome{};
  const std::string& no_fit = outcome.fit ? ratio_outcome.no_fit_reason : outcome.no_fit_reason;
  if (no_fit.empty()) {
    const ExponentFit& fit = *outcome.fit;
    entry["fit"] = fit_json(fit);
    if (claim.kind == Claim::exponents) {
      entry["theory_alpha"] = rate_alpha(claim.rate);
      entry["theory_beta"] = rate_beta(claim.rate);
      entry["verdict"] = exponent_verdict(fit, rate_alpha(claim.rate), rate_beta(claim.rate));
    } else if (claim.kind == Claim::upper_bound) {
      // Bounded by c · rate means metric / rate does not grow with N or H.
      const ExponentFit& ratio = *ratio_outcome.fit;
      entry["ratio_fit"] = fit_json(ratio);
      entry["measured_constant"] = worst;
      const bool grows = ratio.alpha_ci.lower > kExponentTolerance ||
                         (ratio.beta_ci && ratio.beta_ci->lower > kExponentTolerance);
      // Whether the bound holds at its confidence is the confidence_bounds section's
      // verdict; the largest gap / rate only describes the constant the rate hides.
      entry["verdict"] =
          grows ? fmt::format("inconsistent: gap / rate grows (α {:+.3f}{})", ratio.alpha,
                              ratio.beta ? fmt::format(", β {:+.3f}", *ratio.beta) : "")
                : fmt::format("consistent: gap / rate does not grow (its cell means reach {:.3g})",
                              worst);
    }
  } else {
    entry["fit"] = nullptr;
    entry["fit_error"] = no_fit;
    const bool all_zero = std::all_of(samples.begin(), samples.end(), [](const CellSamples& c) {
      return std::all_of(c.values.begin(), c.values.end(), [](double v) { return v == 0.0; });
    });
    if (claim.kind == Claim::upper_bound) {
      entry["measured_constant"] = worst;
      entry["verdict"] = all_zero ? std::string("the gap is 0 in every cell")
                                  : fmt::format(
                                        "no exponent fit: the mean gap is 0 in {} of {} cells "
                                        "(gap / rate's cell means reach {:.3g})",
                                        zero_cells, ratios.size(), worst);
    } else if (claim.kind != Claim::none)
      entry["verdict"] = all_zero ? "no fit: the metric is 0 in every cell"
                                  : "no fit: too few cells with a positive mean";
    else
      entry["note"] = all_zero ? "0 in every cell" : "too few cells with a positive mean";
  }
  return entry;
}

json constants_entry(const Family& family, Algorithm estimator, Metric metric, Rate rate,
                     const std::map<CellKey, std::vector<const TrialRow*>>& cells) {
  json table = json::array();
  for (const auto& [key, trial_rows] : cells) {
    std::vector<double> values;
    for (const auto* r : trial_rows) values.push_back(*metric_value(*r, metric));
    const MeanEstimate m = mean_with_ci(values);
    const double r = rate_value(rate, family.states, key.first, key.second);
    table.push_back({{"horizon", key.first},
                     {"n", key.second},
                     {"mean", m.mean},
                     {"ci", interval_json(m.ci)},
                     {"rate", r},
                     {"constant", m.mean / r},
                     {"saturated", rate_saturated(rate, family.states, key.first, key.second)}});
  }
  return {{"instance", family.instance},       {"states", family.states},
          {"estimator", to_string(estimator)}, {"metric", metric_name(metric)},
          {"rate", rate_label(rate)},          {"cells", table}};
}

ClaimMetric claim_metric(Metric m) {
  switch (m) {
    case Metric::gap:
      return ClaimMetric::gap;
    case Metric::worst_case_gap:
      return ClaimMetric::worst_case_gap;
    case Metric::estimation_error:
      return ClaimMetric::estimation_error;
  }
  return ClaimMetric::gap;
}

// The rate a state fit is judged against: RE's estimation error has its own
// (S H^{3/2}/N), MM's is MM's H √(S/N); gaps follow the estimator.
Rate state_fit_rate(Algorithm estimator, Metric metric) {
  return metric == Metric::estimation_error && estimator == Algorithm::re
             ? Rate::re_estimation
             : estimator_rate(estimator);
}

// One (instance, A) whose rows span two or more S.
struct StateFamily {
  std::string instance;
  int actions;
  auto operator<=>(const StateFamily&) const = default;
};
struct StateCell {
  int states, horizon, n;
  const std::vector<const TrialRow*>* rows;
};

// The slope in log S that the finite-S law (S − offset)^γ has over `cells`, fitted
// with the same regressors as the data (the rate supplies the N and H parts).
double grid_gamma(const std::vector<CellSamples>& cells, double gamma, double offset, Rate rate) {
  std::vector<CellSamples> law;
  for (const auto& c : cells)
    law.push_back({c.n,
                   c.horizon,
                   {std::pow(c.dimension - offset, gamma) * rate_value(rate, 1.0, c.horizon, c.n)},
                   c.dimension});
  const auto outcome = fit_exponents(law, 0, 0);
  return outcome.fit && outcome.fit->gamma ? *outcome.fit->gamma : gamma;
}

json state_fit_entry(const SweepConfig& config, const StateFamily& family, Algorithm estimator,
                     Metric metric, const std::vector<StateCell>& cells) {
  const auto claim = state_claim_for(family.instance, estimator, claim_metric(metric));
  const Rate rate = state_fit_rate(estimator, metric);
  json entry = {{"instance", family.instance},
                {"actions", family.actions},
                {"estimator", to_string(estimator)},
                {"metric", metric_name(metric)},
                {"rate", rate_label(rate)}};
  std::vector<CellSamples> samples, ratios;
  json excluded = json::array(), table = json::array();
  for (const auto& cell : cells) {
    std::vector<double> values;
    for (const auto* r : *cell.rows) values.push_back(*metric_value(*r, metric));
    const MeanEstimate m = mean_with_ci(values);
    const bool saturated = claim && rate_saturated(rate, cell.states, cell.horizon, cell.n);
    table.push_back({{"states", cell.states},
                     {"horizon", cell.horizon},
                     {"n", cell.n},
                     {"mean", m.mean},
                     {"ci", interval_json(m.ci)},
                     {"saturated", saturated}});
    if (saturated) {
      excluded.push_back({{"states", cell.states}, {"horizon", cell.horizon}, {"n", cell.n}});
      continue;
    }
    const double r = rate_value(rate, cell.states, cell.horizon, cell.n);
    CellSamples sample{static_cast<double>(cell.n), static_cast<double>(cell.horizon), values,
                       static_cast<double>(cell.states)},
        ratio = sample;
    for (double& v : ratio.values) v /= r;
    samples.push_back(std::move(sample));
    ratios.push_back(std::move(ratio));
  }
  entry["cells"] = table;
  entry["saturated_cells_excluded"] = excluded;
  const std::uint64_t words[] = {fnv1a(family.instance), static_cast<std::uint64_t>(family.actions),
                                 static_cast<std::uint64_t>(estimator),
                                 static_cast<std::uint64_t>(metric), fnv1a("states")};
  const auto seed = mix_seed(config.seed, words);
  const FitOutcome outcome = fit_exponents(samples, kBootstrapReplicates, seed);
  if (!outcome.fit || !outcome.fit->gamma) {
    entry["fit"] = nullptr;
    entry["fit_error"] =
        outcome.fit ? "too few distinct S with a positive mean" : outcome.no_fit_reason;
    if (claim) entry["verdict"] = "no fit: " + entry["fit_error"].get<std::string>();
    return entry;
  }
  const ExponentFit& fit = *outcome.fit;
  entry["fit"] = fit_json(fit);
  if (!claim) return entry;
  entry["statement"] = std::string(claim->statement);
  entry["theory_gamma"] = json::array({claim->gamma_low, claim->gamma_high});
  const double low = grid_gamma(samples, claim->gamma_low, claim->offset, rate),
               high = grid_gamma(samples, claim->gamma_high, claim->offset, rate);
  entry["theory_gamma_grid"] = json::array({low, high});
  entry["offset"] = claim->offset;
  if (claim->kind == ClaimKind::exponents) {
    entry["theory_alpha"] = rate_alpha(rate);
    entry["theory_beta"] = rate_beta(rate);
    std::string verdict = exponent_verdict(fit, rate_alpha(rate), rate_beta(rate));
    // γ misses when its CI avoids the grid's range and the estimate is off it by > tolerance.
    const bool overlaps = fit.gamma_ci->upper >= low && fit.gamma_ci->lower <= high;
    const double off = *fit.gamma < low    ? *fit.gamma - low
                       : *fit.gamma > high ? *fit.gamma - high
                                           : 0;
    if (!overlaps && std::abs(off) > kExponentTolerance)
      verdict = (verdict == "consistent" ? "inconsistent: " : verdict + "; ") +
                fmt::format("γ misses by {:+.3f}", off);
    entry["verdict"] = verdict;
  } else {
    const FitOutcome ratio_outcome = fit_exponents(ratios, kBootstrapReplicates, seed + 1);
    if (!ratio_outcome.fit) {
      entry["verdict"] = "no fit of metric / rate: " + ratio_outcome.no_fit_reason;
      return entry;
    }
    const ExponentFit& ratio = *ratio_outcome.fit;
    entry["ratio_fit"] = fit_json(ratio);
    const bool grows = ratio.alpha_ci.lower > kExponentTolerance ||
                       (ratio.beta_ci && ratio.beta_ci->lower > kExponentTolerance) ||
                       (ratio.gamma_ci && ratio.gamma_ci->lower > kExponentTolerance);
    entry["verdict"] = grows ? std::string("inconsistent: metric / rate grows")
                             : std::string("consistent: metric / rate does not grow in N, H or S");
  }
  return entry;
}

json state_fits(const SweepConfig& config, const Grouped& grouped) {
  std::map<StateFamily, std::set<int>> states;
  for (const auto& [family, by_estimator] : grouped)
    states[{family.instance, family.actions}].insert(family.states);
  json out = json::array();
  for (const auto& [state_family, counts] : states) {
    if (counts.size() < 2) continue;
    std::map<Algorithm, std::vector<StateCell>> cells;
    for (const auto& [family, by_estimator] : grouped) {
      if (family.instance != state_family.instance || family.actions != state_family.actions)
        continue;
      for (const auto& [estimator, by_cell] : by_estimator)
        for (const auto& [key, rows] : by_cell)
          cells[estimator].push_back({family.states, key.first, key.second, &rows});
    }
    for (const auto& [estimator, estimator_cells] : cells)
      for (const Metric metric : kMetrics) {
        if (metric == Metric::estimation_error && estimator == Algorithm::bc) continue;
        out.push_back(state_fit_entry(config, state_family, estimator, metric, estimator_cells));
      }
  }
  return out;
}

std::string state_fits_markdown(const json& fits) {
  if (fits.empty()) return "";
  std::string md =
      "\n## Growth in S: log E[metric] = c + α log N + β log H + γ log S over the cells of "
      "every S\n\ntheory γ: the exponent the derivation gives as S → ∞; on this grid: the "
      "slope in log S of its finite-S law (S − offset)^γ over the same cells.\n\n"
      "| instance | estimator | metric | α [CI] | β [CI] | γ [CI] | theory γ | on this grid | "
      "verdict |\n|---|---|---|---|---|---|---|---|---|\n";
  const auto range = [](const json& r) {
    const double lo = r[0].get<double>(), hi = r[1].get<double>();
    return lo == hi ? fmt::format("{:.3g}", lo) : fmt::format("{:.3g} … {:.3g}", lo, hi);
  };
  for (const auto& f : fits) {
    const auto& fit = f["fit"];
    const auto value = [&](const char* key) {
      return fit.is_null() || fit[key].is_null()
                 ? std::string("-")
                 : fmt::format("{:.3f} {}", fit[key].get<double>(),
                               ci_text(fit[std::string(key) + "_ci"]));
    };
    md += fmt::format("| {} (A={}) | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                      f["instance"].get<std::string>(), f["actions"].get<int>(),
                      f["estimator"].get<std::string>(), f["metric"].get<std::string>(),
                      value("alpha"), value("beta"), value("gamma"),
                      f.contains("theory_gamma") ? range(f["theory_gamma"]) : "-",
                      f.contains("theory_gamma_grid") ? range(f["theory_gamma_grid"]) : "-",
                      f.value("verdict", std::string("-")));
  }
  return md;
}

// The theorems' bounds at confidence δ (confidence_bounds.hpp) that apply to an
// estimator: BC's, Theorem folklore's for MM, Theorem main's, RE-tabular's and
// its Bernstein form for RE.
// Learned oracles, the held-out choice and the code's target have no theorem.
std::vector<std::pair<std::string, double>> applicable_bounds(Algorithm estimator,
                                                              const ConfidenceBounds& b,
                                                              ReplayTarget target) {
  if (estimator == Algorithm::re && target != ReplayTarget::paper) return {};
  switch (estimator) {
    case Algorithm::bc:
      return {{"BC (Ross-Bagnell, union bound)", b.behaviour_cloning}};
    case Algorithm::mm:
      return {{"Theorem folklore (Han + McDiarmid)", b.folklore}};
    case Algorithm::re: {
      std::vector<std::pair<std::string, double>> out{{"Theorem main (c = 1)", b.theorem_main},
                                                      {"Theorem RE-tabular (c = 1)", b.re_tabular}};
      if (!std::isnan(b.re_bernstein))
        out.emplace_back("RE-tabular's proof (Bernstein)", b.re_bernstein);
      return out;
    }
    case Algorithm::re_exp:
    case Algorithm::re_rnd:
    case Algorithm::re_var:
    case Algorithm::re_max:
    case Algorithm::select:
      return {};
  }
  return {};
}

// Per cell and bound: the fraction of trials whose gap exceeds the bound, with
// Clopper–Pearson's interval, and the looseness gap / bound. The bounds are
// evaluated on each trial's dataset, sampled again from its seed.
json confidence_checks(const SweepConfig& config, const Grouped& grouped) {
  json out = json::array();
  for (const auto& cell : sweep_cells(config)) {
    const detail::CellContext context = detail::make_cell_context(config, cell);
    const Family family{context.mdp.name(), context.mdp.states(), context.mdp.actions()};
    const auto found = grouped.find(family);
    if (found == grouped.end()) continue;
    const CellKey key{context.mdp.horizon(), cell.parameters.n};
    // trial → its rows, for the trials that ran (a failed trial has none).
    std::map<int, std::vector<const TrialRow*>> trials;
    for (const auto& [estimator, cells] : found->second)
      if (const auto rows = cells.find(key); rows != cells.end())
        for (const auto* r : rows->second) trials[r->trial].push_back(r);
    std::map<std::pair<Algorithm, std::string>, std::pair<std::vector<double>, std::vector<double>>>
        pairs;  // (estimator, bound) → (gaps, bounds)
    for (const auto& [trial, rows] : trials) {
      const ConfidenceBounds b = confidence_bounds(
          context.mdp,
          detail::trial_dataset(context, detail::trial_stream_seed(config, context, trial)),
          config.options, config.delta);
      for (const auto* r : rows)
        for (const auto& [name, value] :
             applicable_bounds(r->estimator, b, config.options.target)) {
          auto& [gaps, bounds] = pairs[{r->estimator, name}];
          gaps.push_back(r->gap);
          bounds.push_back(value);
        }
    }
    for (const auto& [which, values] : pairs) {
      const BoundCheck c = check_bound(values.first, values.second, config.delta);
      out.push_back({{"instance", family.instance},
                     {"states", family.states},
                     {"actions", family.actions},
                     {"horizon", key.first},
                     {"n", key.second},
                     {"estimator", to_string(which.first)},
                     {"bound", which.second},
                     {"trials", c.trials},
                     {"violations", c.violations},
                     {"fraction", c.fraction},
                     {"ci", interval_json(c.ci)},
                     {"verdict", c.holds ? "holds" : "violated"},
                     {"median_bound", sample_quantile(values.second, 0.5)},
                     {"looseness_median", c.looseness_median},
                     {"looseness_p95", c.looseness_p95}});
    }
  }
  return out;
}

std::string confidence_markdown(const json& checks, double delta) {
  if (checks.empty()) return "";
  std::string md = fmt::format(
      "\n## The theorems' bounds at confidence δ = {} (docs/bounds.md, Bounds at confidence δ)"
      "\n\nPer cell: trials whose gap exceeds the bound, with Clopper–Pearson's 95% interval; "
      "`holds` when that interval reaches down to δ or below. Looseness: gap / bound, median "
      "and 95th percentile. (c = 1): the statement's ≲ read with constant 1.\n\n"
      "| instance | H | N | estimator | bound | median bound | exceed [95% CI] | verdict | "
      "gap/bound median, p95 |\n|---|---|---|---|---|---|---|---|---|\n",
      delta);
  for (const auto& c : checks)
    md += fmt::format(
        "| {} (S={}) | {} | {} | {} | {} | {:.4g} | {}/{} {} | {} | {:.3g}, {:.3g} |\n",
        c["instance"].get<std::string>(), c["states"].get<int>(), c["horizon"].get<int>(),
        c["n"].get<int>(), c["estimator"].get<std::string>(), c["bound"].get<std::string>(),
        c["median_bound"].get<double>(), c["violations"].get<int>(), c["trials"].get<int>(),
        ci_text(c["ci"]), c["verdict"].get<std::string>(), c["looseness_median"].get<double>(),
        c["looseness_p95"].get<double>());
  return md;
}

// One cell's gaps by trial, for pairing estimators within a trial.
std::map<int, double> gaps_by_trial(const std::vector<const TrialRow*>& rows) {
  std::map<int, double> gaps;
  for (const auto* r : rows) gaps[r->trial] = r->gap;
  return gaps;
}

// mean [CI] of f(trial) over the trials every map holds.
template <class F>
std::optional<MeanEstimate> paired(const std::vector<const std::map<int, double>*>& cells, F f) {
  std::vector<double> values;
  for (const auto& [trial, first] : *cells.front()) {
    (void)first;
    if (std::all_of(cells.begin(), cells.end(),
                    [t = trial](const auto* c) { return c->contains(t); }))
      values.push_back(f(trial));
  }
  if (values.empty()) return std::nullopt;
  return mean_with_ci(values);
}

json estimate_json(const std::optional<MeanEstimate>& m) {
  if (!m) return nullptr;
  return {{"mean", m->mean}, {"ci", interval_json(m->ci)}};
}

// Remark bothbad / Figure samp, on the mixture: RE's mean gap against the
// better of BC and MM chosen per trial by an oracle that knows the true gaps
// (min of the two), and, where the sweep runs `select`, chosen from the data
// by held-out validation; with paired differences RE − each.
json mixture_comparison(const Grouped& grouped) {
  json out = json::array();
  for (const auto& [family, by_estimator] : grouped) {
    if (family.instance != "mixture") continue;
    if (!by_estimator.contains(Algorithm::re) || !by_estimator.contains(Algorithm::bc) ||
        !by_estimator.contains(Algorithm::mm))
      continue;
    for (const auto& [key, re_rows] : by_estimator.at(Algorithm::re)) {
      const auto re = gaps_by_trial(re_rows);
      const auto bc = gaps_by_trial(by_estimator.at(Algorithm::bc).at(key));
      const auto mm = gaps_by_trial(by_estimator.at(Algorithm::mm).at(key));
      const auto one = [](const std::map<int, double>& g) {
        return paired({&g}, [&g](int t) { return g.at(t); });
      };
      const auto best = [&](int t) { return std::min(bc.at(t), mm.at(t)); };
      const auto oracle = paired({&bc, &mm}, best);
      const auto re_minus_oracle =
          paired({&re, &bc, &mm}, [&](int t) { return re.at(t) - best(t); });
      json cell = {{"horizon", key.first},
                   {"n", key.second},
                   {"bc", estimate_json(one(bc))},
                   {"mm", estimate_json(one(mm))},
                   {"re", estimate_json(one(re))},
                   {"oracle_choice", estimate_json(oracle)},
                   {"re_minus_oracle_choice", estimate_json(re_minus_oracle)}};
      std::string verdict = re_minus_oracle->ci.upper < 0.0   ? "RE < oracle choice"
                            : re_minus_oracle->ci.lower > 0.0 ? "RE > oracle choice"
                                                              : "RE ≈ oracle choice";
      if (const auto found = by_estimator.find(Algorithm::select); found != by_estimator.end())
        if (const auto rows = found->second.find(key); rows != found->second.end()) {
          const auto select = gaps_by_trial(rows->second);
          const auto re_minus_select =
              paired({&re, &select}, [&](int t) { return re.at(t) - select.at(t); });
          // select refits MM or BC on all of D; MM's row carries an estimation error.
          std::size_t picked_mm = 0;
          for (const auto* r : rows->second) picked_mm += r->estimation_error.has_value();
          cell["held_out_choice"] = estimate_json(one(select));
          cell["re_minus_held_out_choice"] = estimate_json(re_minus_select);
          cell["held_out_picked_mm"] =
              static_cast<double>(picked_mm) / static_cast<double>(rows->second.size());
          verdict += re_minus_select->ci.upper < 0.0   ? "; RE < held-out choice"
                     : re_minus_select->ci.lower > 0.0 ? "; RE > held-out choice"
                                                       : "; RE ≈ held-out choice";
        }
      cell["verdict"] = verdict;
      out.push_back(std::move(cell));
    }
  }
  return out;
}

// RE with each learned oracle against RE with the exact one, and against BC
// and MM: per cell, the mean gap and the paired differences (same data).
json learned_oracle_comparison(const Grouped& grouped) {
  json out = json::array();
  for (const auto& [family, by_estimator] : grouped) {
    json cells = json::array();
    for (const auto& [estimator, by_cell] : by_estimator) {
      if (!learned_oracle_of(estimator)) continue;
      for (const auto& [key, rows] : by_cell) {
        const auto learned = gaps_by_trial(rows);
        json cell = {
            {"estimator", to_string(estimator)},
            {"horizon", key.first},
            {"n", key.second},
            {"gap", estimate_json(paired({&learned}, [&](int t) { return learned.at(t); }))}};
        for (const auto other : {Algorithm::re, Algorithm::bc, Algorithm::mm}) {
          const auto found = by_estimator.find(other);
          if (found == by_estimator.end() || !found->second.contains(key)) continue;
          const auto base = gaps_by_trial(found->second.at(key));
          cell["minus_" + to_string(other)] = estimate_json(
              paired({&learned, &base}, [&](int t) { return learned.at(t) - base.at(t); }));
        }
        cells.push_back(std::move(cell));
      }
    }
    if (cells.empty()) continue;
    out.push_back({{"instance", family.instance},
                   {"states", family.states},
                   {"actions", family.actions},
                   {"cells", std::move(cells)}});
  }
  return out;
}

std::string estimate_text(const json& e) {
  if (e.is_null()) return "-";
  return fmt::format("{:.4g} {}", e["mean"].get<double>(), ci_text(e["ci"]));
}

std::string learned_oracles_markdown(const json& comparisons) {
  if (comparisons.empty()) return "";
  std::string md =
      "\n## Learned oracles: RE with M_EXP … M_MAX (tabular ensembles) against the exact oracle\n\n"
      "Mean gap [95% CI] and paired differences over the same trials (docs/oracles.md).\n";
  for (const auto& c : comparisons) {
    md += fmt::format(
        "\n{} (S={}, A={}):\n\n| estimator | H | N | gap | − RE | − BC | − MM |\n"
        "|---|---|---|---|---|---|---|\n",
        c["instance"].get<std::string>(), c["states"].get<int>(), c["actions"].get<int>());
    for (const auto& cell : c["cells"]) {
      const auto column = [&](const char* k) {
        return cell.contains(k) ? estimate_text(cell[k]) : std::string("-");
      };
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n",
                        cell["estimator"].get<std::string>(), cell["horizon"].get<int>(),
                        cell["n"].get<int>(), estimate_text(cell["gap"]), column("minus_re"),
                        column("minus_bc"), column("minus_mm"));
    }
  }
  return md;
}

// Each cell's mean gap beside the exact expectation of bounds/ (expected_gap.hpp)
// where one exists: z = (mean − exact) / (sd/√k), or for an exact range the
// distance to it in standard errors (0 inside); |z| > 4 is flagged. Where every
// trial has the same gap (sd = 0; e.g. all 0 where the exact mean is e^{−√N}
// small), the standard error comes from Var ≤ H E[gap], true for 0 ≤ gap ≤ H.
json exact_comparison(const SweepConfig& config, const Grouped& grouped) {
  constexpr double kFlag = 4.0;
  json out = json::array();
  for (const auto& [family, by_estimator] : grouped)
    for (const auto& [estimator, cells] : by_estimator) {
      json table = json::array();
      bool unique = true, bayes_risk = false;
      for (const auto& [key, trial_rows] : cells) {
        const ExpectedGapQuery query{family.instance, estimator,      key.second,    key.first,
                                     family.states,   family.actions, config.options};
        const auto exact = expected_gap(query);
        if (!exact) break;
        unique = exact->unique;
        bayes_risk = exact->bayes_risk;
        std::vector<double> values;
        for (const auto* r : trial_rows) values.push_back(r->gap);
        const MeanEstimate m = mean_with_ci(values);
        const double k = static_cast<double>(values.size());
        const bool constant = m.sd == 0.0;
        const double se = constant ? std::sqrt(key.first * std::max(exact->upper, m.mean) / k)
                                   : m.sd / std::sqrt(k);
        const double miss = m.mean < exact->lower   ? m.mean - exact->lower
                            : m.mean > exact->upper ? m.mean - exact->upper
                                                    : 0.0;
        const double z = se > 0.0 ? miss / se : 0.0;  // se = 0: mean = exact = 0
        table.push_back({{"horizon", key.first},
                         {"n", key.second},
                         {"mean", m.mean},
                         {"standard_error", se},
                         {"exact_lower", exact->lower},
                         {"exact_upper", exact->upper},
                         {"dropped_mass", exact->dropped_mass},
                         {"standard_error_from_bound", constant},
                         {"z", z},
                         {"flagged", std::abs(z) > kFlag}});
      }
      if (table.empty()) continue;
      out.push_back({{"instance", family.instance},
                     {"states", family.states},
                     {"actions", family.actions},
                     {"estimator", to_string(estimator)},
                     {"metric", "gap"},
                     {"unique", unique},
                     {"bayes_risk", bayes_risk},
                     {"cells", table}});
    }
  return out;
}

std::string exact_markdown(const json& comparisons) {
  if (comparisons.empty()) return "";
  std::string md =
      "\n## Exact expectations: mean gap against E[gap] over the data distribution "
      "(docs/bounds.md)\n\nz = (mean − exact)/standard error; for a range [E min, E max] over "
      "the LP's optimal set, the distance to it (0 inside); where every trial has the same gap "
      "(sd = 0) the standard error is √(H E[gap]/k), from Var ≤ H E[gap]. Flagged: |z| > 4.\n";
  for (const auto& c : comparisons) {
    md += fmt::format(
        "\n{} (S={}, A={}), {} gap{}{}:\n\n| H | N | mean ± se | exact | z | |\n"
        "|---|---|---|---|---|---|\n",
        c["instance"].get<std::string>(), c["states"].get<int>(), c["actions"].get<int>(),
        c["estimator"].get<std::string>(),
        c["unique"].get<bool>() ? "" : " (exact range over the optimal set)",
        c.value("bayes_risk", false) ? "; the exact value is also the Bayes risk of every offline "
                                       "learner under the instance's prior"
                                     : "");
    for (const auto& cell : c["cells"]) {
      const double lower = cell["exact_lower"].get<double>(),
                   upper = cell["exact_upper"].get<double>();
      md += fmt::format(
          "| {} | {} | {:.5g} ± {:.2g} | {} | {} | {} |\n", cell["horizon"].get<int>(),
          cell["n"].get<int>(), cell["mean"].get<double>(), cell["standard_error"].get<double>(),
          lower == upper ? fmt::format("{:.5g}", lower)
                         : fmt::format("[{:.5g}, {:.5g}]", lower, upper),
          fmt::format("{:+.2f}{}", cell["z"].get<double>(),
                      cell["standard_error_from_bound"].get<bool>() ? " (sd = 0)" : ""),
          cell["flagged"].get<bool>() ? "**flagged**" : "");
    }
  }
  return md;
}

}  // namespace

json summarise(const SweepConfig& config, const std::vector<TrialRow>& rows) {
  const Grouped grouped = group(rows);
  json fits = json::array(), constants = json::array();
  for (const auto& [family, by_estimator] : grouped)
    for (const auto& [estimator, cells] : by_estimator)
      for (const Metric metric : kMetrics) {
        if (metric == Metric::estimation_error && estimator == Algorithm::bc) continue;
        fits.push_back(fit_entry(config, family, estimator, metric, cells));
        const Claim claim = claim_for(family.instance, estimator, metric);
        if (claim.kind != Claim::none)
          constants.push_back(constants_entry(family, estimator, metric, claim.rate, cells));
      }
  json summary = {{"ilgap_version", ILGAP_VERSION},
                  {"config", config.document},
                  {"seed", config.seed},
                  {"trials_per_cell", config.trials},
                  {"rows", rows.size()},
                  {"fits", fits},
                  {"constants", constants},
                  {"mixture_comparison", mixture_comparison(grouped)},
                  {"learned_oracles", learned_oracle_comparison(grouped)},
                  {"exact_expectations", exact_comparison(config, grouped)}};
  // The solver every cell's MM and RE ran with (the size rule's choice under "auto").
  json solvers = json::array();
  for (const auto& cell : sweep_cells(config)) {
    const auto mdp = build_mdp(
        grid_instance(config.grids[static_cast<std::size_t>(cell.grid)], cell.parameters));
    solvers.push_back({{"instance", mdp.name()},
                       {"states", mdp.states()},
                       {"actions", mdp.actions()},
                       {"horizon", mdp.horizon()},
                       {"n", cell.parameters.n},
                       {"solver", to_string(cell_lp_solver(config, mdp))}});
  }
  summary["lp_solver"] = {{"setting", config.lp_solver}, {"cells", solvers}};
  summary["delta"] = config.delta;
  summary["confidence_bounds"] = confidence_checks(config, grouped);
  // Only grids that sweep S have state fits; the other summaries keep their fields.
  if (json by_states = state_fits(config, grouped); !by_states.empty())
    summary["state_fits"] = std::move(by_states);
  return summary;
}

std::string summary_markdown(const json& s) {
  std::string md = fmt::format(
      "# Sweep `{}`\n\nilgap {} · seed {} · {} trials per cell · {} rows. Exponents are fitted "
      "by least squares of log E[metric] = c + α log N + β log H over the cells whose theory "
      "rate is not saturated; 95% CIs from {} bootstrap replicates over trials within cells.\n\n",
      s["config"]["name"].get<std::string>(), s["ilgap_version"].get<std::string>(),
      s["seed"].get<std::uint64_t>(), s["trials_per_cell"].get<int>(), s["rows"].get<std::size_t>(),
      kBootstrapReplicates);
  md +=
      "| instance | estimator | metric | α [CI] | theory α | β [CI] | theory β | constant c | "
      "verdict |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : s["fits"]) {
    const auto& fit = f["fit"];
    const bool has_fit = !fit.is_null();
    const std::string alpha =
        has_fit ? fmt::format("{:.3f} {}", fit["alpha"].get<double>(), ci_text(fit["alpha_ci"]))
                : "-";
    const std::string beta =
        has_fit && !fit["beta"].is_null()
            ? fmt::format("{:.3f} {}", fit["beta"].get<double>(), ci_text(fit["beta_ci"]))
            : "-";
    auto theory = [&](const char* key) {
      return f.contains(key) ? fmt::format("{:g}", f[key].get<double>()) : std::string("-");
    };
    md += fmt::format("| {} (S={}) | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                      f["instance"].get<std::string>(), f["states"].get<int>(),
                      f["estimator"].get<std::string>(), f["metric"].get<std::string>(), alpha,
                      theory("theory_alpha"), beta, theory("theory_beta"),
                      has_fit ? fmt::format("{:.3g}", fit["constant"].get<double>()) : "-",
                      f.contains("verdict") ? f["verdict"].get<std::string>()
                      : f.contains("note")  ? fmt::format("({})", f["note"].get<std::string>())
                                            : "-");
  }
  md += "\nSaturated cells (left out of the fits):";
  bool any = false;
  for (const auto& f : s["fits"])
    if (!f["saturated_cells_excluded"].empty()) {
      any = true;
      md += fmt::format("\n- {} {} {} (rate {}):", f["instance"].get<std::string>(),
                        f["estimator"].get<std::string>(), f["metric"].get<std::string>(),
                        f["rate"].get<std::string>());
      for (const auto& c : f["saturated_cells_excluded"])
        md += fmt::format(" (H={}, N={})", c["horizon"].get<int>(), c["n"].get<int>());
    }
  md += any ? "\n" : " none.\n";

  md += "\n## Constants: mean metric / theory rate per cell (flat means the rate holds)\n";
  for (const auto& c : s["constants"]) {
    md += fmt::format(
        "\n{} (S={}), {} {} / ({}):\n\n| H | N | mean [95% CI] | constant |\n|---|---|---|---|\n",
        c["instance"].get<std::string>(), c["states"].get<int>(), c["estimator"].get<std::string>(),
        c["metric"].get<std::string>(), c["rate"].get<std::string>());
    for (const auto& cell : c["cells"])
      md += fmt::format("| {} | {} | {:.4g} {} | {:.4f}{} |\n", cell["horizon"].get<int>(),
                        cell["n"].get<int>(), cell["mean"].get<double>(), ci_text(cell["ci"]),
                        cell["constant"].get<double>(),
                        cell["saturated"].get<bool>() ? " (saturated)" : "");
  }
  if (!s["mixture_comparison"].empty()) {
    md +=
        "\n## Mixture (Remark bothbad, Figure samp): mean gap [95% CI]\n\nThe oracle choice is "
        "min(BC, MM) per trial (it knows the true gaps); the held-out choice is `select`, BC or MM "
        "fitted on D1 and kept by Σ_t TV to D2's empirical occupancy, refitted on D.\n\n"
        "| H | N | BC | MM | oracle choice | held-out choice (MM picked) | RE | RE − oracle choice "
        "| RE − held-out choice | verdict |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& m : s["mixture_comparison"]) {
      const bool held_out = m.contains("held_out_choice");
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        m["horizon"].get<int>(), m["n"].get<int>(), estimate_text(m["bc"]),
                        estimate_text(m["mm"]), estimate_text(m["oracle_choice"]),
                        held_out ? fmt::format("{} ({:.0f}%)", estimate_text(m["held_out_choice"]),
                                               100.0 * m["held_out_picked_mm"].get<double>())
                                 : std::string("-"),
                        estimate_text(m["re"]), estimate_text(m["re_minus_oracle_choice"]),
                        held_out ? estimate_text(m["re_minus_held_out_choice"]) : std::string("-"),
                        m["verdict"].get<std::string>());
    }
  }
  md += learned_oracles_markdown(s.value("learned_oracles", json::array()));
  md += exact_markdown(s["exact_expectations"]);
  if (s.contains("confidence_bounds"))
    md += confidence_markdown(s["confidence_bounds"], s["delta"].get<double>());
  if (s.contains("state_fits")) md += state_fits_markdown(s["state_fits"]);
  return md;
}

void write_summaries(const SweepConfig& config, const std::filesystem::path& dir,
                     const std::vector<TrialRow>& rows) {
  const json summary = summarise(config, rows);
  write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  write_file_atomically(dir / "summary.md", summary_markdown(summary));
}

}  // namespace ilgap
