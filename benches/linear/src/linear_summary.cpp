// summary.json / summary.md of a linear sweep: exponents in N, H and d with
// bootstrap CIs beside the theory, and the weak-margin μ beside the lemma.
#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "ilgap/fit.hpp"
#include "ilgap/linear_sweep.hpp"
#include "ilgap/linear_theory.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {
namespace {

using json = nlohmann::json;

constexpr int kReplicates = 1000;
// As the tabular sweeps (summary.hpp): a theory exponent inside the 95% CI or
// within this distance of the estimate agrees with it.
constexpr double kTolerance = 0.1;

enum class Kind { rate, bound, none };

struct Metric {
  std::string name;
  std::function<std::optional<double>(const LinearTrialRow&)> value;
  Kind kind;
  std::optional<double> alpha, beta, gamma;  // theory exponents of N, H, d
  std::string theory;
};

std::vector<Metric> metrics(const LinearSweepConfig& config) {
  const bool absorbing = config.instance.dynamics == LinearDynamics::absorbing;
  const bool shared = config.instance.shared_expert;
  const bool exact = config.options.oracle.rule == EpsilonRule::exact;
  const auto field = [](double LinearOutcome::*member) {
    return [member](const LinearTrialRow& r) -> std::optional<double> { return r.outcome.*member; };
  };
  std::vector<Metric> list;
  if (absorbing)
    list.push_back({"bc_gap", field(&LinearOutcome::bc_gap), Kind::rate, -1.0, shared ? 1.0 : 2.0,
                    1.0, shared ? "d·H/N (one θ*, N·H pooled examples)" : "d·H²/N"});
  else
    list.push_back({"bc_gap",
                    field(&LinearOutcome::bc_gap),
                    Kind::none,
                    {},
                    {},
                    {},
                    "no compounding under redraw dynamics"});
  if (absorbing)
    list.push_back({"bc_worst_case_gap", field(&LinearOutcome::bc_worst_case_gap), Kind::rate, -1.0,
                    shared ? 1.0 : 2.0, 1.0,
                    shared ? "sup over ‖ω‖∞ ≤ 1: d·H/N" : "sup over ‖ω‖∞ ≤ 1: d·H²/N"});
  list.push_back({"bc_disagreement", field(&LinearOutcome::bc_disagreement), Kind::rate, -1.0,
                  shared ? -1.0 : 0.0, 1.0, shared ? "d/(N·H)" : "d/N (eq. generr)"});
  list.push_back({"bc_parameter_error", field(&LinearOutcome::bc_parameter_error), Kind::bound,
                  -1.0, shared ? -1.0 : 0.0, 1.0, "Lemma Etheta: (π/c_min)·d·log N/N"});
  list.push_back({"re_unmasked", field(&LinearOutcome::re_unmasked),
                  exact ? Kind::rate : Kind::none, -1.0, 0.0, 1.5,
                  "E[1 − M] ≈ μ·2Lε with μ ∝ √d, ε ∝ d/N"});
  list.push_back({"re_estimation_error", field(&LinearOutcome::re_estimation_error), Kind::bound,
                  -1.0, 1.5, 1.25, "Theorem linear: H^{3/2}·d^{5/4}/N"});
  list.push_back({"re_estimation_error_l2", field(&LinearOutcome::re_estimation_error_l2),
                  Kind::bound, -1.0, 1.5, 1.25,
                  "Theorem linear (its class ‖ω‖₂ ≤ 1): H^{3/2}·d^{5/4}/N"});
  list.push_back({"re_gap", [](const LinearTrialRow& r) { return r.outcome.re_gap; }, Kind::bound,
                  -1.0, 1.5, 1.25, "Theorem linear: H^{3/2}·d^{5/4}/N"});
  list.push_back({"re_worst_case_gap",
                  [](const LinearTrialRow& r) { return r.outcome.re_worst_case_gap; }, Kind::bound,
                  -1.0, 1.5, 1.25, "sup over ‖ω‖∞ ≤ 1; Theorem linear: H^{3/2}·d^{5/4}/N"});
  list.push_back({"mm_estimation_error",
                  field(&LinearOutcome::mm_estimation_error),
                  Kind::rate,
                  -0.5,
                  1.0,
                  {},
                  "H/√N per moment"});
  list.push_back({"mm_estimation_error_l2",
                  field(&LinearOutcome::mm_estimation_error_l2),
                  Kind::rate,
                  -0.5,
                  1.0,
                  {},
                  "H/√N"});
  list.push_back({"mm_gap",
                  [](const LinearTrialRow& r) { return r.outcome.mm_gap; },
                  Kind::bound,
                  -0.5,
                  1.0,
                  {},
                  "H/√N (Theorem folklore)"});
  list.push_back({"mm_worst_case_gap",
                  [](const LinearTrialRow& r) { return r.outcome.mm_worst_case_gap; },
                  Kind::bound,
                  -0.5,
                  1.0,
                  {},
                  "sup over ‖ω‖∞ ≤ 1: H/√N (Theorem folklore)"});
  return list;
}

json interval(const Interval& i) { return json::array({i.lower, i.upper}); }

// One exponent against its theory value.
std::string judge(Kind kind, double estimate, const Interval& ci, double theory) {
  const bool agrees =
      (theory >= ci.lower && theory <= ci.upper) || std::abs(estimate - theory) <= kTolerance;
  if (agrees) return kind == Kind::bound ? "attains the bound" : "consistent";
  if (kind == Kind::rate) return fmt::format("inconsistent ({:+.2f})", estimate - theory);
  return estimate < theory ? fmt::format("below the bound ({:+.2f})", estimate - theory)
                           : fmt::format("exceeds the bound ({:+.2f})", estimate - theory);
}

std::tuple<int, int, int> cell_key(const LinearTrialRow& r) {
  return {r.dimension, r.horizon, r.n};
}

// What RE's margin oracle read, for the reader of a summary.
std::string margin_oracle_description(const MarginOracleOptions& o) {
  switch (o.rule) {
    case EpsilonRule::bound:
      return fmt::format("ε_t from Lemma Etheta at δ = {:g}, c_min = {:g} (no θ*)", o.delta,
                         o.c_min);
    case EpsilonRule::held_out:
      return "ε_t calibrated on the held-out D2: the largest margin of a held-out error / 2L "
             "(no θ*)";
    case EpsilonRule::exact:
      return "ε_t = ‖θ̂_t − θ*_t‖₂ (reads θ*: a baseline no learner has)";
    case EpsilonRule::fixed:
      return fmt::format("ε_t = {:g} (fixed)", o.value);
  }
  return {};
}

}  // namespace

json summarise_linear_sweep(const LinearSweepConfig& config,
                            const std::vector<LinearTrialRow>& rows) {
  json summary = {{"name", config.name},   {"version", ILGAP_VERSION},
                  {"seed", config.seed},   {"configuration", config.document},
                  {"fits", json::array()}, {"weak_margin", json::array()},
                  {"margin_oracle", margin_oracle_description(config.options.oracle)}};
  std::map<std::tuple<int, int, int>, std::vector<const LinearTrialRow*>> cells;
  for (const auto& r : rows) cells[cell_key(r)].push_back(&r);

  std::uint64_t salt = 0;
  for (const auto& metric : metrics(config)) {
    std::vector<CellSamples> samples;
    for (const auto& [key, trial_rows] : cells) {
      CellSamples c;
      c.dimension = std::get<0>(key);
      c.horizon = std::get<1>(key);
      c.n = std::get<2>(key);
      for (const auto* r : trial_rows)
        if (const auto v = metric.value(*r)) c.values.push_back(*v);
      if (!c.values.empty()) samples.push_back(std::move(c));
    }
    json entry = {{"metric", metric.name},
                  {"theory", metric.theory},
                  {"kind", metric.kind == Kind::rate    ? "rate"
                           : metric.kind == Kind::bound ? "upper bound"
                                                        : "none"}};
    entry["theory_exponents"] = {{"alpha", metric.alpha ? json(*metric.alpha) : json(nullptr)},
                                 {"beta", metric.beta ? json(*metric.beta) : json(nullptr)},
                                 {"gamma", metric.gamma ? json(*metric.gamma) : json(nullptr)}};
    if (samples.empty()) {  // e.g. gaps with "solve_lp": false
      entry["fit"] = nullptr;
      entry["note"] = "not measured";
      summary["fits"].push_back(entry);
      continue;
    }
    const std::uint64_t words[] = {fnv1a(metric.name), salt++};
    if (const FitOutcome outcome =
            fit_exponents(samples, kReplicates, mix_seed(config.seed, words));
        outcome.fit) {
      const ExponentFit& fit = *outcome.fit;
      json f = {{"alpha", fit.alpha},
                {"alpha_ci", interval(fit.alpha_ci)},
                {"constant", fit.constant},
                {"cells_used", fit.cells_used},
                {"bootstrap_replicates", fit.bootstrap_replicates}};
      f["beta"] = fit.beta ? json(*fit.beta) : json(nullptr);
      f["beta_ci"] = fit.beta_ci ? interval(*fit.beta_ci) : json(nullptr);
      f["gamma"] = fit.gamma ? json(*fit.gamma) : json(nullptr);
      f["gamma_ci"] = fit.gamma_ci ? interval(*fit.gamma_ci) : json(nullptr);
      entry["fit"] = f;
      json verdicts = json::object();
      if (metric.kind != Kind::none) {
        if (metric.alpha)
          verdicts["alpha"] = judge(metric.kind, fit.alpha, fit.alpha_ci, *metric.alpha);
        if (metric.beta && fit.beta)
          verdicts["beta"] = judge(metric.kind, *fit.beta, *fit.beta_ci, *metric.beta);
        if (metric.gamma && fit.gamma)
          verdicts["gamma"] = judge(metric.kind, *fit.gamma, *fit.gamma_ci, *metric.gamma);
      }
      entry["verdicts"] = verdicts;
    } else {
      entry["fit"] = nullptr;
      entry["note"] = outcome.no_fit_reason;
    }
    summary["fits"].push_back(entry);
  }

  // Weak margin: μ of RE's θ̂_0 per dimension, its exponent in d (the d column
  // fitted as the only regressor), the sphere population's μ and the lemma's.
  std::map<int, std::vector<double>> mu_by_d;
  for (const auto& r : rows) mu_by_d[r.dimension].push_back(r.weak_margin_mu);
  std::vector<CellSamples> mu_cells;
  const bool sphere = config.instance.family == "sphere";
  const BoundedDensity density = bounded_density(config.instance);
  for (const auto& [d, values] : mu_by_d) {
    const MeanEstimate m = mean_with_ci(values);
    json entry = {
        {"dimension", d},
        {"mean", m.mean},
        {"ci", interval(m.ci)},
        {"lemma", density.holds ? json(weak_margin_lemma_mu(d, density.c_max)) : json(nullptr)}};
    entry["sphere_population"] =
        sphere ? json(sphere_weak_margin(d, config.margin_floor)) : json(nullptr);
    summary["weak_margin"].push_back(entry);
    mu_cells.push_back({static_cast<double>(d), 1.0, values});
  }
  summary["weak_margin_floor"] = config.margin_floor;
  if (const FitOutcome outcome = fit_exponents(mu_cells, kReplicates, config.seed ^ 0x6d75);
      outcome.fit)
    summary["weak_margin_exponent"] = {
        {"estimate", outcome.fit->alpha}, {"ci", interval(outcome.fit->alpha_ci)}, {"lemma", 0.5}};
  return summary;
}

std::string linear_summary_markdown(const json& summary) {
  const auto exponent = [](const json& fit, const char* key) -> std::string {
    if (fit.is_null() || fit[key].is_null()) return "–";
    const std::string ci = std::string(key) + "_ci";
    return fmt::format("{:.2f} [{:.2f}, {:.2f}]", fit[key].get<double>(), fit[ci][0].get<double>(),
                       fit[ci][1].get<double>());
  };
  const auto theory = [](const json& t, const char* key) -> std::string {
    return t[key].is_null() ? "–" : fmt::format("{:g}", t[key].get<double>());
  };
  std::string out = fmt::format(
      "# Linear sweep `{}`\n\nilgap {}, seed {}. RE's margin oracle: {}.\n\n",
      summary["name"].get<std::string>(), summary["version"].get<std::string>(),
      summary["seed"].get<std::uint64_t>(), summary["margin_oracle"].get<std::string>());
  out += "| metric | theory | α (N) | β (H) | γ (d) | theory (α, β, γ) | verdicts |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const auto& e : summary["fits"]) {
    std::string verdicts;
    if (e.contains("verdicts"))
      for (const auto& [k, v] : e["verdicts"].items())
        verdicts += (verdicts.empty() ? "" : "; ") + k + ": " + v.get<std::string>();
    if (e.contains("note")) verdicts = e["note"].get<std::string>();
    const auto& t = e["theory_exponents"];
    out += fmt::format("| {} | {} ({}) | {} | {} | {} | ({}, {}, {}) | {} |\n",
                       e["metric"].get<std::string>(), e["theory"].get<std::string>(),
                       e["kind"].get<std::string>(), exponent(e["fit"], "alpha"),
                       exponent(e["fit"], "beta"), exponent(e["fit"], "gamma"), theory(t, "alpha"),
                       theory(t, "beta"), theory(t, "gamma"), verdicts);
  }
  out += fmt::format(
      "\n## Weak margin μ (η ≥ {:g})\n\n| d | measured μ [95% CI] | sphere population | lemma "
      "2·c_max·√d |\n|---|---|---|---|\n",
      summary["weak_margin_floor"].get<double>());
  const auto number = [](const json& v) {
    return v.is_null() ? std::string("–") : fmt::format("{:.3f}", v.get<double>());
  };
  for (const auto& w : summary["weak_margin"])
    out += fmt::format("| {} | {:.3f} [{:.3f}, {:.3f}] | {} | {} |\n", w["dimension"].get<int>(),
                       w["mean"].get<double>(), w["ci"][0].get<double>(), w["ci"][1].get<double>(),
                       number(w["sphere_population"]), number(w["lemma"]));
  if (summary.contains("weak_margin_exponent")) {
    const auto& x = summary["weak_margin_exponent"];
    out += fmt::format("\nExponent of μ in d: {:.2f} [{:.2f}, {:.2f}] (lemma: 0.5).\n",
                       x["estimate"].get<double>(), x["ci"][0].get<double>(),
                       x["ci"][1].get<double>());
  }
  return out;
}

}  // namespace ilgap
