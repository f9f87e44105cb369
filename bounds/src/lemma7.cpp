// Lemma 7 (lower bound for empirical moment matching): the exact probability of
// E1 ∩ E2 ∩ E3 on mm-lower-bound from two independent binomials, and a Monte
// Carlo estimate on sampled datasets. The exact reading of the events is in
// theory.hpp and docs/bounds.md.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <boost/math/distributions/binomial.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/theory.hpp"
#include "validation.hpp"

namespace ilgap {
namespace {

void require_multiplier(double delta_multiplier) {
  if (!(delta_multiplier >= 0.0) || !std::isfinite(delta_multiplier))
    throw InputError(
        fmt::format("Lemma 7: delta multiplier c = {} must be finite and >= 0", delta_multiplier));
}

// E2: X ≤ √N ⇔ X² ≤ N, in integers.
bool e2_holds(long long x, long long n) { return x * x <= n; }

// E3: Y/N ≤ ½ − c/√N ⇔ N − 2Y ≥ 0 and (N − 2Y)² ≥ 4c²N. The squares are exact in
// double for N < 2^26; 4c²N is exact when 4c² is a short dyadic rational.
bool e3_holds(long long y, long long n, double c) {
  const long long gap = n - 2 * y;
  if (gap < 0) return false;
  const auto gap_d = static_cast<double>(gap);
  return gap_d * gap_d >= 4.0 * c * c * static_cast<double>(n);
}

// x* = ⌊√N⌋ by the integer test.
int largest_e2_count(int n) {
  auto x = static_cast<long long>(std::sqrt(static_cast<double>(n)));
  while (x > 0 && !e2_holds(x, n)) --x;
  while (e2_holds(x + 1, n)) ++x;
  return static_cast<int>(x);
}

// y*: the largest Y satisfying E3 (E3 is monotone: smaller Y, larger gap), −1 if none.
int largest_e3_count(int n, double c) {
  const double guess = n / 2.0 - c * std::sqrt(static_cast<double>(n));
  auto y = static_cast<long long>(std::floor(std::max(guess, -1.0))) + 2;
  y = std::min<long long>(y, n / 2);
  while (y >= 0 && !e3_holds(y, n, c)) --y;
  return static_cast<int>(y);
}

// Pr(lo ≤ X ≤ hi) for X ~ Bin(n, q); from whichever tail keeps precision.
double binomial_interval(int n, double q, int lo, int hi) {
  lo = std::max(lo, 0);
  hi = std::min(hi, n);
  if (hi < lo) return 0.0;
  const boost::math::binomial_distribution<double> binomial(n, q);
  const double below_hi = boost::math::cdf(binomial, hi);
  if (below_hi <= 0.5) {
    const double below_lo = lo > 0 ? boost::math::cdf(binomial, lo - 1) : 0.0;
    return below_hi - below_lo;
  }
  const double above_lo =
      lo > 0 ? boost::math::cdf(boost::math::complement(binomial, lo - 1)) : 1.0;
  const double above_hi = boost::math::cdf(boost::math::complement(binomial, hi));
  return above_lo - above_hi;
}

}  // namespace

// Lemma 7: Pr(E1 ∩ E2 ∩ E3) = Pr(1 ≤ X ≤ min(x*, N−1)) Pr(1 ≤ Y ≤ min(y*, N−1)),
// X ~ Bin(N, 1/√N) and Y ~ Bin(N, ½) independent.
Lemma7Probabilities lemma7_probabilities(int n, double delta_multiplier) {
  detail::require_count("Lemma 7", "N", n, 1);
  require_multiplier(delta_multiplier);
  const double minority = 1.0 / std::sqrt(static_cast<double>(n));
  Lemma7Probabilities p;
  p.n = n;
  p.delta_multiplier = delta_multiplier;
  p.e2_max_count = largest_e2_count(n);
  p.e3_max_count = largest_e3_count(n, delta_multiplier);
  p.e1 = binomial_interval(n, minority, 1, n - 1) * binomial_interval(n, 0.5, 1, n - 1);
  p.e2 = binomial_interval(n, minority, 0, p.e2_max_count);
  p.e3 = binomial_interval(n, 0.5, 0, p.e3_max_count);
  p.e2_e3 = p.e2 * p.e3;
  p.e1_e2_e3 = binomial_interval(n, minority, 1, std::min(p.e2_max_count, n - 1)) *
               binomial_interval(n, 0.5, 1, std::min(p.e3_max_count, n - 1));
  return p;
}

Lemma7Events lemma7_events(const Dataset& data, double delta_multiplier) {
  require_multiplier(delta_multiplier);
  const int n = data.size(), horizon = data.horizon();
  detail::require_count("Lemma 7 events", "horizon", horizon, 2);
  detail::require_count("Lemma 7 events", "N", n, 1);
  bool all_visited = true;
  for (int t = 0; t < horizon; ++t) {
    bool seen[2] = {false, false};
    for (int i = 0; i < n; ++i) {
      const int s = data.state(i, t);
      if (s != 0 && s != 1)
        throw InputError(fmt::format(
            "Lemma 7 events: trajectory {} has state {} at t = {}; mm-lower-bound has states 0, 1",
            i, s, t));
      seen[s] = true;
    }
    all_visited = all_visited && seen[0] && seen[1];
  }
  long long x = 0, y = 0;
  for (int i = 0; i < n; ++i) {
    x += data.state(i, 0) == 1;
    y += data.state(i, 1) == 0;
  }
  return {all_visited, e2_holds(x, n), e3_holds(y, n, delta_multiplier)};
}

Lemma7Estimate lemma7_monte_carlo(const TabularMDP& mdp, int n, int datasets, Rng& rng,
                                  double delta_multiplier) {
  if (mdp.states() != 2)
    throw InputError(fmt::format("Lemma 7 Monte Carlo: '{}' has {} states, mm-lower-bound has 2",
                                 mdp.name(), mdp.states()));
  detail::require_count("Lemma 7 Monte Carlo", "N", n, 1);
  detail::require_count("Lemma 7 Monte Carlo", "datasets", datasets, 1);
  long long e1 = 0, e2 = 0, e3 = 0, e23 = 0, e123 = 0;
  for (int k = 0; k < datasets; ++k) {
    const Lemma7Events events = lemma7_events(sample_dataset(mdp, n, rng), delta_multiplier);
    e1 += events.e1;
    e2 += events.e2;
    e3 += events.e3;
    e23 += events.e2 && events.e3;
    e123 += events.e1 && events.e2 && events.e3;
  }
  const auto frequency = [datasets](long long count) {
    const double p = static_cast<double>(count) / datasets;
    return EventFrequency{p, std::sqrt(p * (1.0 - p) / datasets)};
  };
  return {datasets, frequency(e1), frequency(e2), frequency(e3), frequency(e23), frequency(e123)};
}

}  // namespace ilgap
