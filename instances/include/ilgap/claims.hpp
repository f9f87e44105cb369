#pragma once
// What each instance is built to show: the paper's claims that a sweep over
// the instance tests, kept beside the instances so that the sweep summary
// reads its verdict rows from one table instead of comparing names.

#include <optional>
#include <span>
#include <string_view>

#include "ilgap/estimators.hpp"

namespace ilgap {

// The measured quantity a claim is about (docs/conventions.md).
enum class ClaimMetric { gap, worst_case_gap, estimation_error };

// Exponents: the metric follows the rate, N^α H^β with the rate's α and β.
// Upper bound: metric ≤ c · rate, a c that does not grow with N or H.
enum class ClaimKind { exponents, upper_bound };

struct InstanceClaim {
  std::string_view instance;  // an instance name; empty: every instance
  Algorithm estimator;
  ClaimMetric metric;
  ClaimKind kind;
  std::string_view statement;  // where the paper (or docs/) states it
};

// Every claim, most specific first.
std::span<const InstanceClaim> instance_claims();

// The first claim of instance_claims() about (instance, estimator, metric).
std::optional<InstanceClaim> claim_for(std::string_view instance, Algorithm estimator,
                                       ClaimMetric metric);

// How a metric grows with the number of states S on an instance whose grid
// sweeps S: asymptotically as S^γ, γ in [gamma_low, gamma_high] (one value
// unless two terms of the derivation compete), and at finite S as
// (S − offset)^γ, offset the states that do not carry the effect (the
// instance's common and absorbing states). Exponents: the metric follows the
// law with the estimator's N and H exponents; upper bound: metric / rate does
// not grow in N, H or S.
struct StateClaim {
  std::string_view instance;
  Algorithm estimator;
  ClaimMetric metric;
  ClaimKind kind;
  double gamma_low, gamma_high, offset;
  std::string_view statement;
};

std::span<const StateClaim> state_claims();
std::optional<StateClaim> state_claim_for(std::string_view instance, Algorithm estimator,
                                          ClaimMetric metric);

}  // namespace ilgap
