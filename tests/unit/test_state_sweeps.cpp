// S as a swept axis: grids with a list of S, the fit of γ in S^γ and the
// summary's state fits judged against the finite-S law of each claim.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/fit.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/sweep_config.hpp"

using namespace ilgap;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

const std::vector<int> kStates{4, 8, 16, 32, 64};

// BC rows on bc-lower-bound with gap = c · law(S) · H²/N · (1 + ε), ε ~ Unif[−0.3, 0.3].
std::vector<TrialRow> synthetic_rows(double (*law)(double), std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TrialRow> rows;
  for (const int s : kStates)
    for (const int h : {8, 16})
      for (const int n : {2048, 4096, 8192})
        for (int trial = 0; trial < 30; ++trial) {
          TrialRow r;
          r.instance = "bc-lower-bound";
          r.states = s;
          r.actions = 2;
          r.horizon = h;
          r.n = n;
          r.trial = trial;
          r.estimator = Algorithm::bc;
          r.gap = 0.2 * law(s) * h * h / n * (1.0 + 0.6 * (uniform01(rng) - 0.5));
          r.worst_case_gap = r.gap;
          rows.push_back(r);
        }
  return rows;
}

SweepConfig config_with(const json& grid) {
  return parse_sweep_config({{"name", "s"},
                             {"seed", 3},
                             {"trials", 2},
                             {"estimators", {"bc"}},
                             {"grids", json::array({grid})}},
                            "test.json");
}

const json& state_fit(const json& summary, const std::string& metric) {
  for (const auto& f : summary.at("state_fits"))
    if (f["metric"] == metric) return f;
  FAIL("no state fit for " << metric);
  throw;
}

}  // namespace

TEST_CASE("the fitter recovers γ of S^γ from synthetic cells", "[stats]") {
  for (const double gamma : {0.5, 1.0}) {
    INFO("gamma = " << gamma);
    Rng rng(41);
    std::vector<CellSamples> cells;
    for (const double n : {100.0, 400.0, 1600.0})
      for (const double h : {8.0, 16.0})
        for (const int s : kStates) {
          CellSamples cell{n, h, {}, static_cast<double>(s)};
          for (int i = 0; i < 20; ++i)
            cell.values.push_back(2.0 * std::pow(n, -0.5) * h * std::pow(s, gamma) *
                                  (1.0 + 0.6 * (uniform01(rng) - 0.5)));
          cells.push_back(std::move(cell));
        }
    const ExponentFit fit = fit_exponents(cells, 400, 7).fit.value();
    REQUIRE(fit.gamma.has_value());
    CHECK(std::abs(*fit.gamma - gamma) < 0.03);
    CHECK(fit.gamma_ci->lower <= gamma);
    CHECK(gamma <= fit.gamma_ci->upper);
    CHECK(std::abs(fit.alpha + 0.5) < 0.03);
  }
}

TEST_CASE("a grid lists S (and A): cells run S, A, H, N in order", "[sweep]") {
  const auto config = config_with({{"instance", "bc-lower-bound"},
                                   {"states", {4, 8}},
                                   {"actions", {2, 3}},
                                   {"horizons", {5}},
                                   {"n", {10, 20}}});
  const auto cells = sweep_cells(config);
  REQUIRE(cells.size() == 8);
  CHECK(cells[0].parameters.states == 4);
  CHECK(cells[0].parameters.actions == 2);
  CHECK(cells[1].parameters.n == 20);
  CHECK(cells[2].parameters.actions == 3);
  CHECK(cells[4].parameters.states == 8);
  const auto spec = grid_instance(config.grids[0], cells[7].parameters);
  CHECK(spec.states == 8);
  CHECK(spec.actions == 3);
  // A scalar keeps the one-S grid of every existing preset.
  const auto one = config_with(
      {{"instance", "bc-lower-bound"}, {"states", 6}, {"horizons", {5}}, {"n", {10, 20}}});
  CHECK(one.grids[0].states == std::vector<int>{6});
  CHECK(sweep_cells(one).size() == 2);
  // Every S is checked before a trial runs; a repeated S is refused.
  CHECK_THROWS_WITH(config_with({{"instance", "bc-lower-bound"},
                                 {"states", {4, 40}},
                                 {"horizons", {5}},
                                 {"n", {10, 20}}}),
                    Contains("grids[0]: cell S = 40, H = 5, N = 10"));
  CHECK_THROWS_WITH(config_with({{"instance", "bc-lower-bound"},
                                 {"states", {4, 4}},
                                 {"horizons", {5}},
                                 {"n", {10}}}),
                    Contains("grids[0].states[1]: 4 repeats grids[0].states[0]"));
}

TEST_CASE("the summary fits γ across S and judges it against the claim's finite-S law",
          "[sweep]") {
  const auto config = config_with(
      {{"instance", "bc-lower-bound"}, {"states", kStates}, {"horizons", {8}}, {"n", {2048}}});
  // BC on bc-lower-bound: (S − 2) rare states, so the law's slope over S = 4 … 64 is
  // about 1.22 (the claim's γ is 1 as S → ∞).
  const json good = summarise(config, synthetic_rows([](double s) { return s - 2.0; }, 1));
  // The least-squares slope of log(S − 2) on log S over the five S, by hand.
  double mean_x = 0, mean_y = 0, sxy = 0, sxx = 0;
  for (const int s : kStates) {
    mean_x += std::log(s) / 5;
    mean_y += std::log(s - 2.0) / 5;
  }
  for (const int s : kStates) {
    sxy += (std::log(s) - mean_x) * (std::log(s - 2.0) - mean_y);
    sxx += (std::log(s) - mean_x) * (std::log(s) - mean_x);
  }
  const double law_slope = sxy / sxx;
  const json& fit = state_fit(good, "gap");
  CHECK(fit["theory_gamma"] == json::array({1.0, 1.0}));
  CHECK(fit["theory_gamma_grid"][0].get<double>() == Approx(law_slope).epsilon(1e-9));
  CHECK(std::abs(fit["fit"]["gamma"].get<double>() - law_slope) < 0.03);
  CHECK(fit["verdict"] == "consistent");
  // A metric growing as S² is reported as missing γ.
  const json bad = summarise(config, synthetic_rows([](double s) { return s * s; }, 2));
  CHECK_THAT(state_fit(bad, "gap")["verdict"].get<std::string>(),
             Contains("inconsistent") && Contains("γ misses by +0.7"));
  // No claim about BC's worst-case gap: a fit without a verdict.
  CHECK_FALSE(state_fit(good, "worst_case_gap").contains("verdict"));
  CHECK(summary_markdown(good).find("## Growth in S") != std::string::npos);
}
