#pragma once
// The paper's rate functions (no constants), in S, H and N.

#include <string>

#include "ilgap/estimators.hpp"

namespace ilgap {

// Which rate a (instance, estimator, metric) is compared with.
enum class Rate {
  bc,             // min(H, S·H²/N)              Theorem bclb / Ross & Bagnell
  mm,             // min(H, H·√(S/N))            Theorems folklore, tvlb
  re,             // min(H, S·H^{3/2}/N, H·√(S/N))  Theorem RE-tabular
  re_estimation,  // S·H^{3/2}/N                 the H^{3/2}/N term of Theorem main's proof
};

// The rate an estimator's gap is compared with: BC → bc, MM → mm, RE → re.
Rate estimator_rate(Algorithm algorithm);

double rate_value(Rate rate, double states, double horizon, double n);
// True when the minimum is attained by the cap H (or the slower term for RE),
// so the cell carries no information about the N and H exponents of the fast term.
bool rate_saturated(Rate rate, double states, double horizon, double n);
// "H^2/N", "H/sqrt(N)", "H^{3/2}/N" (for labels and tables).
std::string rate_label(Rate rate);
// Exponents (α of N, β of H) of the unsaturated rate.
double rate_alpha(Rate rate);
double rate_beta(Rate rate);

// "bc", "mm", "re", "re-estimation" (for options and result files), and back;
// parse_rate throws InputError naming the unknown rate.
std::string to_string(Rate rate);
Rate parse_rate(const std::string& name);

}  // namespace ilgap
