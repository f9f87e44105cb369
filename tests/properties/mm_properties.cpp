// Empirical TV moment matching: the proof of Theorem folklore.
#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"

using namespace ilgap;
using namespace ilgap::prop;

namespace {

// The LP is certified to a relative 1e-9 (tv_matching.hpp); the inequalities
// below compare certified objectives, so they hold to a few times that.
constexpr double kLp = 1e-8;

double reward_value(const StepFunction& r, const Occupancy& d) { return r.integrate(d); }

}  // namespace

// Theorem folklore, eq. final-decomp: J_r(π^E) − J_r(π^MM) ≤ 2 Σ_t TV(d^E_t, d^D_t)
// for every reward r_t ∈ [0, 1] (here: the instance's reward, three random
// rewards and the worst case Σ_t TV(d^E_t, d^MM_t)).
TEST_CASE(
    "Theorem folklore: J(pi^E) - J(pi^MM) <= 2 sum_t TV(d^E_t, d^D_t) for every reward in [0,1]",
    "[property][mm][folklore]") {
  rc::prop("gap under random rewards <= worst-case gap <= 2 sum_t TV(d^E_t, d^D_t)", [] {
    const InstanceSpec spec = *tabular_spec();
    const TabularMDP mdp = build_mdp(spec);
    const ExpertData d = *expert_data(mdp, 1, 40);
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, d.data, {}, lp);
    const double bound =
        2.0 * summed_total_variation(expert.occupancy, empirical_occupancy(mdp, d.data));
    ILGAP_RC_LE(mm.gap, mm.worst_case_gap, 1e-12);
    ILGAP_RC_LE(mm.worst_case_gap, bound, kLp);
    for (int k = 0; k < 3; ++k) {
      const StepFunction r = *step_function(mdp.horizon(), mdp.states(), mdp.actions());
      ILGAP_RC_LE(reward_value(r, expert.occupancy) - reward_value(r, mm.occupancy),
                  mm.worst_case_gap, 1e-12);
    }
  });
}

// eq. altobj and the step "(i)" of eq. final-decomp: π^MM minimises
// Σ_t TV(d^π_t, d^D_t), so its objective is at most the expert's and at most
// that of any (random, stochastic or deterministic) policy; the LP certificate
// holds.
TEST_CASE(
    "Theorem folklore: sum_t TV(d^MM_t, d^D_t) <= sum_t TV(d^pi_t, d^D_t) for the expert and "
    "random policies",
    "[property][mm][folklore][lp]") {
  rc::prop("MM's objective is minimal", [] {
    const TabularMDP mdp = build_mdp(*tabular_spec());
    const ExpertData d = *expert_data(mdp, 1, 40);
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, d.data, {}, lp);
    const Occupancy empirical = empirical_occupancy(mdp, d.data);
    RC_ASSERT(mm.certificate_residual.has_value());
    ILGAP_RC_LE(*mm.certificate_residual, kCertificateTolerance, 0.0);
    ILGAP_RC_NEAR(*mm.objective, summed_total_variation(mm.occupancy, empirical), 1e-12);
    ILGAP_RC_LE(*mm.objective, summed_total_variation(expert.occupancy, empirical), kLp);
    for (int k = 0; k < 3; ++k) {
      const Policy other = *stochastic_policy(mdp.horizon(), mdp.states(), mdp.actions());
      ILGAP_RC_LE(*mm.objective, summed_total_variation(occupancy(mdp, other), empirical), kLp);
    }
  });
}

// The same two statements on the paper's instances (mm-lower-bound,
// bc-lower-bound and their mixture) with random (N, H).
TEST_CASE("Theorem folklore on the paper's instances", "[property][mm][folklore]") {
  rc::prop("worst-case gap <= 2 sum_t TV(d^E_t, d^D_t) and MM beats the expert's objective", [] {
    const PaperInstance instance = *paper_instance();
    const TabularMDP mdp = build_mdp(instance.spec);
    const auto n = *rc::gen::inRange(1, 2 * instance.parameters.n + 1);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    RC_LOG() << "N = " << n << ", data seed = " << seed << "\n";
    const Dataset data = sample_expert_data(mdp, n, seed);
    const ExpertReference expert = expert_reference(mdp);
    TvMatchingLp lp(mdp);
    const Estimate mm = estimate(Algorithm::mm, mdp, expert, data, {}, lp);
    const Occupancy empirical = empirical_occupancy(mdp, data);
    const double expert_objective = summed_total_variation(expert.occupancy, empirical);
    ILGAP_RC_LE(*mm.objective, expert_objective, kLp);
    ILGAP_RC_LE(mm.gap, mm.worst_case_gap, 1e-12);
    ILGAP_RC_LE(mm.worst_case_gap, 2.0 * expert_objective, kLp);
  });
}
