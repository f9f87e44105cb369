// The paper's rate functions without constants (Theorems bclb, folklore, tvlb
// and RE-tabular). Inputs must be positive; a cell is "saturated" when its fast
// term is not the strict minimum.
#include "ilgap/rates.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

void require_positive(double states, double horizon, double n) {
  if (!(states > 0.0 && horizon > 0.0 && n > 0.0))
    throw InputError(
        fmt::format("rate: states, horizon and n must be positive, got S = {}, H = {}, N = {}",
                    states, horizon, n));
}

// The term whose exponents the sweeps fit: S·H²/N, H·√(S/N) or S·H^{3/2}/N.
double fast_term(Rate rate, double states, double horizon, double n) {
  switch (rate) {
    case Rate::bc:
      return states * horizon * horizon / n;
    case Rate::mm:
      return horizon * std::sqrt(states / n);
    case Rate::re:
    case Rate::re_estimation:
      return states * std::pow(horizon, 1.5) / n;
  }
  return 0.0;
}

// The competitors of the fast term inside the rate's minimum (+∞ if none).
double slower_terms(Rate rate, double states, double horizon, double n) {
  switch (rate) {
    case Rate::bc:
    case Rate::mm:
      return horizon;
    case Rate::re:
      return std::min(horizon, horizon * std::sqrt(states / n));
    case Rate::re_estimation:
      return HUGE_VAL;
  }
  return HUGE_VAL;
}

}  // namespace

Rate estimator_rate(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::bc:
      return Rate::bc;
    case Algorithm::mm:
      return Rate::mm;
    case Algorithm::re:
    case Algorithm::re_exp:
    case Algorithm::re_rnd:
    case Algorithm::re_var:
    case Algorithm::re_max:
      return Rate::re;
    case Algorithm::select:
      return Rate::mm;  // the better of BC's and MM's upper rates once N ≥ S H²
  }
  return Rate::re;
}

double rate_value(Rate rate, double states, double horizon, double n) {
  require_positive(states, horizon, n);
  return std::min(fast_term(rate, states, horizon, n), slower_terms(rate, states, horizon, n));
}

// Ties count as saturated: the cap (or slower term) then attains the minimum.
bool rate_saturated(Rate rate, double states, double horizon, double n) {
  require_positive(states, horizon, n);
  return fast_term(rate, states, horizon, n) >= slower_terms(rate, states, horizon, n);
}

std::string rate_label(Rate rate) {
  switch (rate) {
    case Rate::bc:
      return "H^2/N";
    case Rate::mm:
      return "H/sqrt(N)";
    case Rate::re:
    case Rate::re_estimation:
      return "H^{3/2}/N";
  }
  return "?";
}

double rate_alpha(Rate rate) { return rate == Rate::mm ? -0.5 : -1.0; }

double rate_beta(Rate rate) {
  switch (rate) {
    case Rate::bc:
      return 2.0;
    case Rate::mm:
      return 1.0;
    case Rate::re:
    case Rate::re_estimation:
      return 1.5;
  }
  return 0.0;
}

std::string to_string(Rate rate) {
  switch (rate) {
    case Rate::bc:
      return "bc";
    case Rate::mm:
      return "mm";
    case Rate::re:
      return "re";
    case Rate::re_estimation:
      return "re-estimation";
  }
  return "?";
}

Rate parse_rate(const std::string& name) {
  for (const auto rate : {Rate::bc, Rate::mm, Rate::re, Rate::re_estimation})
    if (to_string(rate) == name) return rate;
  throw InputError(fmt::format("unknown rate '{}' (known: bc, mm, re, re-estimation)", name));
}

}  // namespace ilgap
