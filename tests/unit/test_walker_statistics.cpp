// walker_statistics.hpp: the paired differences over seeds and the verdicts
// on the paper's claims, on constructed cells whose answers are worked out by
// hand (docs/walkers.md, "Verdicts").
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ilgap/walker_statistics.hpp"

using namespace ilgap;

namespace {

// A cell with J(pi^E) = 1000 (so 10% is 100) whose estimators' returns at
// each N are given per seed.
WalkerCellReturns cell(const std::string& variant, std::vector<int> ns,
                       const std::map<std::string, std::vector<double>>& by_estimator) {
  WalkerCellReturns c{"hopper", variant, 1000.0, ns, {}};
  for (const auto& [est, values] : by_estimator)
    for (const int n : ns)
      for (std::size_t seed = 0; seed < values.size(); ++seed)
        c.returns[est][n][static_cast<int>(seed)] = values[seed] + n;  // N shifts every estimator alike
  return c;
}

const std::vector<std::string> kEstimators{"bc", "mm", "re_exp", "re_max"};

const nlohmann::json& claim(const nlohmann::json& claims, int number) {
  for (const auto& c : claims)
    if (c["claim"] == number) return c;
  FAIL("no claim " << number);
  return claims;
}

}  // namespace

TEST_CASE("paired differences per cell: t intervals, MDE and seeds needed", "[walkers][stats]") {
  // RE-MAX − MM = (10, 20, 30): mean 20, sd 10, se 10/√3, t_{0.975, 2} = 4.302653.
  const auto c = cell("standard", {6},
                      {{"bc", {0, 0, 0}}, {"mm", {100, 100, 100}}, {"re_exp", {100, 100, 100}},
                       {"re_max", {110, 120, 130}}});
  const auto paired = walker_paired_statistics(c, kEstimators);
  // RE-EXP − MM, RE-MAX − MM, MM − BC, RE-EXP − BC, RE-MAX − BC.
  REQUIRE(paired.size() == 5);
  CHECK(paired[1]["difference"] == "RE-MAX − MM");
  const auto& r = paired[1]["by_n"][0];
  CHECK(r["seeds"] == 3);
  CHECK(r["df"] == 2);
  CHECK(r["mean"].get<double>() == Approx(20));
  CHECK(r["sd"].get<double>() == Approx(10));
  CHECK(r["ci95"][0].get<double>() == Approx(20 - 4.302653 * 10 / std::sqrt(3.0)).epsilon(1e-6));
  CHECK(r["relevant_effect"].get<double>() == Approx(100));
  // sd 10 against an effect of 100 (d_z = 10): 3 seeds suffice (power at 2
  // seeds: t_{0.975,1} = 12.7 against a noncentrality of 14.1, below 80%).
  CHECK(r["seeds_needed"] == 3);
  CHECK(r["mde80"].get<double>() > 20.0);  // at 3 seeds the MDE exceeds 2 sd
  // Identical returns: a zero difference with a zero-width interval.
  CHECK(paired[0]["by_n"][0]["sd"].get<double>() == 0);
  CHECK(paired[0]["by_n"][0]["ci95"][1].get<double>() == 0);
}

TEST_CASE("the claims are reproduced, refuted or undecided by the documented rule",
          "[walkers][stats]") {
  // Standard, smallest N = 6 only: RE-MAX at 1000 ± 10 + 6 against J = 1000
  // (within 10%: for) and RE-MAX − MM ≈ 500 ± small on 5 seeds: for.
  const auto standard = cell("standard", {6, 18},
                             {{"bc", {0, 0, 0, 0, 0}},
                              {"mm", {500, 520, 480, 510, 490}},
                              {"re_exp", {0, 0, 0, 0, 0}},
                              {"re_max", {990, 1010, 1000, 995, 1005}}});
  // Noisy: RE-MAX − MM = (−5, 5, 0, 2, −2) at both N: sd √14.5, and the
  // Bonferroni 97.5% interval (t_{0.9875, 4} = 3.495) is ±3.495·3.81/√5 ≈
  // ±5.95 around 0, below 10% of J(pi^E) = 100: against (no relevant effect).
  const auto noisy = cell("noisy", {6, 18},
                          {{"bc", {0, 0, 0, 0, 0}},
                           {"mm", {500, 500, 500, 500, 500}},
                           {"re_exp", {0, 0, 0, 0, 0}},
                           {"re_max", {495, 505, 500, 502, 498}}});
  // Shifted, two seeds: MM − BC = (100, 300), RE-MAX − BC = (50, 350):
  // intervals at 1 − 0.05/2 with df = 1 are ±25.45·se (se 100, 150): open.
  const auto shifted = cell("shifted", {6},
                            {{"bc", {1000, 1000}},
                             {"mm", {1100, 1300}},
                             {"re_exp", {1000, 1000}},
                             {"re_max", {1050, 1350}}});
  const auto claims = walker_claim_verdicts({standard, noisy, shifted}, kEstimators);
  REQUIRE(claims.size() == 3);
  const auto& one = claim(claims, 1);
  CHECK(one["verdict"] == "reproduced");
  REQUIRE(one["comparisons"].size() == 2);  // the smallest N only: near the expert, beats MM
  for (const auto& c : one["comparisons"]) {
    CHECK(c["n"] == 6);
    CHECK(c["outcome"] == "for");
  }
  CHECK(one["comparisons"][0]["difference"] == "RE-MAX − J(π^E)");
  // Beating MM far below the expert (800 of 1000: the interval is below −100) refutes claim 1.
  const auto far = cell("standard", {6},
                        {{"bc", {0, 0, 0}}, {"mm", {500, 510, 490}}, {"re_exp", {0, 0, 0}},
                         {"re_max", {790, 800, 810}}});
  const auto far_claims = walker_claim_verdicts({far}, kEstimators);
  CHECK(claim(far_claims, 1)["verdict"] == "refuted");
  CHECK(claim(far_claims, 1)["comparisons"][0]["outcome"] == "against");
  CHECK(claim(far_claims, 1)["comparisons"][1]["outcome"] == "for");
  const auto& two = claim(claims, 2);
  CHECK(two["verdict"] == "refuted");
  CHECK(two["family_level"].get<double>() == Approx(0.975));
  CHECK(two["comparisons"][0]["ci"][1].get<double>() ==
        Approx(3.4954 * std::sqrt(14.5 / 5)).epsilon(1e-3));
  CHECK(two["comparisons"][0]["ci"][1].get<double>() > 0);
  const auto& three = claim(claims, 3);
  CHECK(three["verdict"] == "undecided");
  CHECK(three["comparisons"].size() == 2);
  for (const auto& c : three["comparisons"]) CHECK(c["outcome"] == "open");

  // A noisy cell where RE loses clearly: against, so claim 2 is refuted
  // even when another noisy cell has no trials.
  auto losing = cell("noisy", {6},
                     {{"bc", {0, 0, 0}},
                      {"mm", {900, 950, 1000}},
                      {"re_exp", {0, 0, 0}},
                      {"re_max", {400, 420, 410}}});
  WalkerCellReturns empty{"walker2d", "noisy", 1000.0, {6}, {}};
  for (const auto& est : kEstimators) empty.returns[est];
  const auto second = walker_claim_verdicts({losing, empty}, kEstimators);
  CHECK(claim(second, 2)["verdict"] == "refuted");
  CHECK(claim(second, 2)["comparisons"][1]["why"] == "no trials yet");
  // Without a standard or shifted cell those claims are undecided, not judged.
  CHECK(claim(second, 1)["verdict"] == "undecided");
  CHECK(claim(second, 3)["comparisons"].empty());
  // One seed gives no interval: undecided however large the difference.
  const auto single = cell("standard", {6},
                           {{"bc", {0}}, {"mm", {0}}, {"re_exp", {0}}, {"re_max", {900}}});
  CHECK(claim(walker_claim_verdicts({single}, kEstimators), 1)["verdict"] == "undecided");
}
