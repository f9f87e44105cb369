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

}  // namespace ilgap
