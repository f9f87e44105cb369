#include "ilgap/claims.hpp"

#include <array>

namespace ilgap {

std::span<const InstanceClaim> instance_claims() {
  using enum ClaimMetric;
  using enum ClaimKind;
  static constexpr std::array claims{
      InstanceClaim{"bc-lower-bound", Algorithm::bc, gap, exponents, "Theorem bclb"},
      InstanceClaim{"mm-lower-bound", Algorithm::mm, gap, exponents, "Theorem tvlb"},
      InstanceClaim{"bc-lower-bound", Algorithm::re, estimation_error, exponents,
                    "the H^{3/2}/N term of Theorem main's proof"},
      InstanceClaim{"re-lower-bound", Algorithm::re, gap, exponents,
                    "docs/re-lower-bound.md (Theorem RE-tabular is tight)"},
      InstanceClaim{"", Algorithm::re, gap, upper_bound, "Theorem RE-tabular"},
  };
  return claims;
}

std::optional<InstanceClaim> claim_for(std::string_view instance, Algorithm estimator,
                                       ClaimMetric metric) {
  for (const InstanceClaim& claim : instance_claims())
    if ((claim.instance.empty() || claim.instance == instance) && claim.estimator == estimator &&
        claim.metric == metric)
      return claim;
  return std::nullopt;
}

std::span<const StateClaim> state_claims() {
  using enum ClaimMetric;
  using enum ClaimKind;
  static constexpr std::array claims{
      // S − 2 rare good states of mass 1/(N + 1), each unseen w.p. ≈ e^{−1}.
      StateClaim{"bc-lower-bound", Algorithm::bc, gap, exponents, 1.0, 1.0, 2.0, "Theorem bclb"},
      // Uniform over S − 1 good states: E‖p̂ − p‖₁ ≈ √(2(S − 2)/(π N)) at every t.
      StateClaim{"fig3", Algorithm::mm, estimation_error, exponents, 0.5, 0.5, 2.0,
                 "Theorem folklore's concentration step (docs/bounds.md)"},
      StateClaim{"fig3", Algorithm::mm, worst_case_gap, upper_bound, 0.5, 0.5, 2.0,
                 "Theorem folklore"},
      // k = S − 3 rare states (docs/re-lower-bound.md, "More states").
      StateClaim{"re-lower-bound", Algorithm::re, gap, exponents, 0.5, 0.5, 3.0,
                 "docs/re-lower-bound.md, More states"},
      StateClaim{"re-lower-bound", Algorithm::re, estimation_error, exponents, 0.5, 1.0, 3.0,
                 "docs/re-lower-bound.md, More states"},
  };
  return claims;
}

std::optional<StateClaim> state_claim_for(std::string_view instance, Algorithm estimator,
                                          ClaimMetric metric) {
  for (const StateClaim& claim : state_claims())
    if (claim.instance == instance && claim.estimator == estimator && claim.metric == metric)
      return claim;
  return std::nullopt;
}

}  // namespace ilgap
