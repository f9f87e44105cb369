// paired.hpp: paired differences with Student-t intervals and the power of
// the paired t-test, against hand-computed and textbook values.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "ilgap/paired.hpp"

using namespace ilgap;

TEST_CASE("a paired difference has the hand-computed mean, sd and t interval", "[stats]") {
  // d = (2, 3, 3): mean 8/3, sd √(1/3), se 1/3; t_{0.975, 2} = 4.302653 (tables).
  const PairedDifference d = paired_difference({3, 5, 7}, {1, 2, 4});
  CHECK(d.pairs == 3);
  CHECK(d.df == 2);
  CHECK(d.mean == Approx(8.0 / 3.0));
  CHECK(d.sd == Approx(std::sqrt(1.0 / 3.0)));
  CHECK(d.se == Approx(1.0 / 3.0));
  REQUIRE(d.ci.has_value());
  CHECK(d.ci->lower == Approx(8.0 / 3.0 - 4.302653 / 3.0).epsilon(1e-6));
  CHECK(d.ci->upper == Approx(8.0 / 3.0 + 4.302653 / 3.0).epsilon(1e-6));
  // Bonferroni over 2: the 97.5% interval, t_{0.9875, 2} = 6.205347.
  const auto wide = paired_interval(d, 0.975);
  REQUIRE(wide.has_value());
  CHECK(wide->upper - d.mean == Approx(6.205347 / 3.0).epsilon(1e-6));
  // One pair: a mean and no interval.
  const PairedDifference one = paired_difference({4}, {1});
  CHECK(one.mean == 3);
  CHECK(one.df == 0);
  CHECK_FALSE(one.ci.has_value());
  CHECK_THROWS_AS(paired_difference({1, 2}, {1}), std::invalid_argument);
  CHECK_THROWS_AS(paired_difference({}, {}), std::invalid_argument);
}

TEST_CASE("the paired t-test's power matches textbook sample sizes", "[stats]") {
  // At no effect the two-sided test rejects with probability alpha.
  CHECK(paired_t_power(0.0, 1.0, 5) == Approx(0.05).epsilon(1e-9));
  CHECK(paired_t_power(0.0, 2.0, 40, 0.01) == Approx(0.01).epsilon(1e-9));
  // Cohen's d_z = 0.5 at alpha 0.05 and power 0.8 needs 34 pairs (power
  // 0.808; the normal approximation's ((1.960 + 0.842)/0.5)² = 31.4 is too few).
  CHECK(pairs_needed(0.5, 1.0) == 34);
  CHECK(paired_t_power(0.5, 1.0, 34) == Approx(0.808).margin(0.001));
  CHECK(paired_t_power(0.5, 1.0, 33) < 0.8);
  // d_z = 0.8: 15 pairs; d_z = 1.0: 10 pairs.
  CHECK(pairs_needed(8.0, 10.0) == 15);
  CHECK(pairs_needed(1.0, 1.0) == 10);
  CHECK(pairs_needed(1.0, 0.0) == 2);
  // A near-zero sd (returns equal but for rounding) has power 1, not a failure.
  CHECK(paired_t_power(1.0, 1e-28, 2) == 1.0);
  CHECK(pairs_needed(1.0, 1e-28) == 2);
  CHECK(minimum_detectable_effect(1e-28, 3) < 1e-26);
  CHECK_FALSE(pairs_needed(1e-3, 1.0, 0.05, 0.8, 1000).has_value());
}

TEST_CASE("the minimum detectable effect tends to the normal approximation", "[stats]") {
  // (z_{0.975} + z_{0.8}) sd/√n = (1.959964 + 0.841621)·3/√100 = 0.8404755.
  CHECK(normal_minimum_detectable_effect(3.0, 100) == Approx(0.8404755).epsilon(1e-6));
  // The t-test needs a little more at n = 100, and the same at n = 10⁴.
  CHECK(minimum_detectable_effect(3.0, 100) > 0.8404755 * 1.005);
  CHECK(minimum_detectable_effect(3.0, 100) < 0.8404755 * 1.02);
  CHECK(minimum_detectable_effect(3.0, 10000) == Approx(0.08404755).epsilon(1e-3));
  // At the effect it returns, the power is the one asked for; at two pairs
  // (t_{0.975, 1} = 12.71) the effect is many standard deviations.
  CHECK(paired_t_power(minimum_detectable_effect(1.0, 6), 1.0, 6) == Approx(0.8).epsilon(1e-8));
  CHECK(minimum_detectable_effect(1.0, 2) > 10.0);
  CHECK(minimum_detectable_effect(0.0, 5) == 0.0);
  // 34 pairs detect d_z = 0.5 (above): so the MDE at 34 is below 0.5, at 33 above.
  CHECK(minimum_detectable_effect(1.0, 34) < 0.5);
  CHECK(minimum_detectable_effect(1.0, 33) > 0.5);
  CHECK_THROWS_AS(minimum_detectable_effect(1.0, 1), std::invalid_argument);
}
