// The two exact forms of the TV-matching LP (tv_matching.hpp) reach the same
// optimum, cold and warm, and shared-storage dataset slices read the steps of
// their range.
#include <catch2/catch.hpp>

#include "ilgap/certificate.hpp"
#include "ilgap/dataset.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/tv_matching.hpp"

using namespace ilgap;

namespace {

TabularMDP random_mdp(std::uint64_t seed) {
  return build_mdp(random_instance({.horizon = 7, .states = 5, .actions = 3, .seed = seed}, 3));
}

// Few trajectories: the support of τ is a small part of the H·S·A cells and
// differs between datasets, so the capped split adds and zeroes columns.
Occupancy target_of(const TabularMDP& mdp, std::uint64_t seed, int n = 4) {
  Rng rng(seed);
  return empirical_occupancy(mdp, sample_dataset(mdp, n, rng));
}

}  // namespace

TEST_CASE("the capped split reaches the cover rows' optimum, cold and warm (dual and primal)",
          "[tv-matching]") {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const TabularMDP mdp = random_mdp(seed);
    const Policy fallback = Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
    TvMatchingLp kept(mdp, LpAlgorithm::automatic, TvMatchingForm::capped_split);
    // Warm re-solves by the primal simplex, on both forms.
    TvMatchingLp kept_primal(mdp, LpAlgorithm::automatic, TvMatchingForm::capped_split,
                             WarmAlgorithm::primal);
    TvMatchingLp kept_cover_primal(mdp, LpAlgorithm::automatic, TvMatchingForm::cover_rows,
                                   WarmAlgorithm::primal);
    for (std::uint64_t k = 0; k < 4; ++k) {
      // The last target is a mixture of two datasets: a support the earlier
      // solves have only partly seen.
      Occupancy target = target_of(mdp, 100 * seed + k);
      if (k == 3)
        for (int t = 0; t < mdp.horizon(); ++t)
          target.at(t) = 0.5 * (target.at(t) + target_of(mdp, 7 + seed, 9).at(t));
      const auto reference = TvMatchingLp(mdp).solve(target, fallback);
      const auto cold = TvMatchingLp(mdp, LpAlgorithm::dual, TvMatchingForm::capped_split)
                            .solve(target, fallback);
      const auto warm = kept.solve(target, fallback);
      const auto primal = kept_primal.solve(target, fallback);
      const auto cover_primal = kept_cover_primal.solve(target, fallback);
      INFO("seed " << seed << ", target " << k);
      // Both LPs are exact, so the optima agree to the solvers' tolerances;
      // the extracted policies need not agree (degenerate ties), but each is
      // certified by its own exact re-evaluation.
      CHECK(cold.lp_objective == Approx(reference.lp_objective).margin(1e-9));
      CHECK(warm.lp_objective == Approx(reference.lp_objective).margin(1e-9));
      CHECK(primal.lp_objective == Approx(reference.lp_objective).margin(1e-9));
      CHECK(cover_primal.lp_objective == Approx(reference.lp_objective).margin(1e-9));
      CHECK(certificate_holds(cold));
      CHECK(certificate_holds(warm));
      CHECK(certificate_holds(primal));
      CHECK(certificate_holds(cover_primal));
      CHECK(reference.lp_objective > 0.0);
    }
  }
}

TEST_CASE("barrier solves the capped split to the certified optimum", "[tv-matching]") {
  const TabularMDP mdp = random_mdp(11);
  const Occupancy target = target_of(mdp, 12, 6);
  const Policy fallback = Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
  const auto reference = TvMatchingLp(mdp).solve(target, fallback);
  const auto barrier =
      TvMatchingLp(mdp, LpAlgorithm::barrier, TvMatchingForm::capped_split).solve(target, fallback);
  CHECK(barrier.lp_objective == Approx(reference.lp_objective).margin(1e-9));
  CHECK(certificate_holds(barrier));
}

TEST_CASE("the LP refuses a target of another shape, naming both", "[tv-matching][errors]") {
  const TabularMDP mdp = random_mdp(3);
  const Policy fallback = Policy::uniform(mdp.horizon(), mdp.states(), mdp.actions());
  CHECK_THROWS_WITH(TvMatchingLp(mdp).solve(Occupancy(7, 4, 3), fallback),
                    Catch::Contains("TV-matching LP on") &&
                        Catch::Contains("target is 7 x 4 x 3, the instance is 7 x 5 x 3"));
}

TEST_CASE("dataset slices share storage and read their own trajectories", "[dataset]") {
  // Three trajectories of horizon 2: (0,1), (2,3), (4,5); actions 10 + state.
  const Dataset data(2, {0, 1, 2, 3, 4, 5}, {10, 11, 12, 13, 14, 15});
  const Dataset tail = data.slice(1, 3);
  REQUIRE(tail.size() == 2);
  CHECK(tail.state(0, 0) == 2);
  CHECK(tail.action(1, 1) == 15);
  const Dataset middle = tail.slice(0, 1);  // a slice of a slice
  REQUIRE(middle.size() == 1);
  CHECK(middle.state(0, 1) == 3);
  // Equality compares steps, not storage.
  CHECK(middle == Dataset(2, {2, 3}, {12, 13}));
  CHECK_FALSE(middle == Dataset(2, {2, 3}, {12, 14}));
  CHECK_FALSE(tail == data);
}
