// Instance families and the worst-case search (docs/search.md): the families
// contain their named instances, build valid instances everywhere in their
// box, and the search recovers mm-lower-bound's normalised MM gap.

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/families.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rates.hpp"
#include "ilgap/search.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/trials_file.hpp"

namespace {

using Catch::Matchers::Contains;
using namespace ilgap::test;
using nlohmann::json;

// The instance file without its name and provenance.
json body(const ilgap::InstanceSpec& spec) {
  json document = ilgap::instance_to_json(ilgap::build_mdp(spec));
  document.erase("name");
  document.erase("parameters");
  return document;
}

ilgap::InstanceParameters params(int n, int horizon, int states = 0) {
  ilgap::InstanceParameters p;
  p.n = n;
  p.horizon = horizon;
  p.states = states;
  return p;
}

}  // namespace

TEST_CASE("each family is its named instance at the reference point", "[search]") {
  const auto& two_state = ilgap::find_family("two-state");
  const auto& leaver = ilgap::find_family("leaver");
  // Perfect squares: N^(−1/2) by pow and 1/√N by sqrt are then the same double.
  for (const int n : {4, 100, 10000})
    for (const int horizon : {4, 9}) {
      INFO("N=" << n << " H=" << horizon);
      CHECK(body(ilgap::build_family_instance(two_state, ilgap::reference_point(two_state), n,
                                              horizon)) ==
            body(ilgap::mm_lower_bound(params(n, horizon))));
      CHECK(
          body(ilgap::build_family_instance(leaver, ilgap::reference_point(leaver), n, horizon)) ==
          body(ilgap::re_lower_bound(params(n, horizon))));
    }
  // rare-state is bc-lower-bound (S = 4) with every good action 0: the same
  // initial distribution, expert occupancy of the states and value, and the
  // same value for the uniform learner (the good action's name is invisible to it).
  const auto& rare = ilgap::find_family("rare-state");
  const auto ours =
      ilgap::build_mdp(ilgap::build_family_instance(rare, ilgap::reference_point(rare), 30, 7));
  auto bc_params = params(30, 7, 4);
  bc_params.seed = 5;
  const auto theirs = ilgap::build_mdp(ilgap::bc_lower_bound(bc_params));
  CHECK((ours.initial() - theirs.initial()).norm() < 1e-15);
  const auto d_ours = ilgap::occupancy(ours, ilgap::expert_policy(ours));
  const auto d_theirs = ilgap::occupancy(theirs, ilgap::expert_policy(theirs));
  for (int t = 0; t < 7; ++t)
    CHECK((d_ours.state_marginal(t) - d_theirs.state_marginal(t)).norm() < 1e-12);
  CHECK(ilgap::expected_reward(ours, d_ours) == Approx(7.0).epsilon(1e-12));
  ilgap::Policy uniform(7, 4, 2);
  for (int t = 0; t < 7; ++t) uniform.at(t).setConstant(0.5);
  CHECK(ilgap::value(ours, uniform) == Approx(ilgap::value(theirs, uniform)).epsilon(1e-12));
}

TEST_CASE("families build valid instances over their whole box", "[search]") {
  for (const auto& family : ilgap::instance_families()) {
    const std::size_t d = family.parameters.size();
    // Every corner of the box, at extreme N and H.
    for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
      std::vector<double> theta;
      for (std::size_t i = 0; i < d; ++i)
        theta.push_back((corner >> i) & 1 ? family.parameters[i].upper
                                          : family.parameters[i].lower);
      for (const int n : {2, 1000})
        for (const int horizon : {family.min_horizon, 12}) {
          INFO(family.name << " corner " << corner << " N=" << n << " H=" << horizon);
          const auto spec = ilgap::build_family_instance(family, theta, n, horizon);
          CHECK(spec.name == family.name);
          CHECK(spec.states == family.states);
          CHECK(spec.parameters.at("n") == n);
          CHECK_NOTHROW(ilgap::build_mdp(spec));
        }
    }
  }
}

TEST_CASE("family points name the parameter that is missing, unknown or out of range", "[search]") {
  const auto& family = ilgap::find_family("two-state");
  auto values = ilgap::named_point(family, ilgap::reference_point(family));
  CHECK(ilgap::family_point(family, values) == ilgap::reference_point(family));
  auto outside = values;
  outside["persist"] = 0.2;
  CHECK_THROWS_WITH(ilgap::family_point(family, outside),
                    Contains("persist = 0.2 is not in [0.5, 1]"));
  auto unknown = values;
  unknown["gama"] = 0.5;
  CHECK_THROWS_WITH(ilgap::family_point(family, unknown),
                    Contains("gama = 0.5 is not a parameter"));
  values.erase("mix");
  CHECK_THROWS_WITH(ilgap::family_point(family, values), Contains("parameter mix is missing"));
  CHECK_THROWS_WITH(ilgap::find_family("three-state"), Contains("known families: two-state"));
}

TEST_CASE("the objective is deterministic and independent of the thread count", "[search]") {
  ilgap::SearchProblem problem;
  problem.family = ilgap::find_family("leaver");
  problem.estimator = ilgap::Algorithm::re;
  problem.n = 40;
  problem.horizon = 6;
  problem.trials = 12;
  const auto theta = ilgap::reference_point(problem.family);
  const auto once = ilgap::evaluate_point(problem, theta);
  problem.threads = 3;
  const auto again = ilgap::evaluate_point(problem, theta);
  CHECK(once.mean_gap == again.mean_gap);
  CHECK(once.normalised_gap == again.normalised_gap);
  CHECK(once.normalised_gap ==
        once.mean_gap / ilgap::rate_value(ilgap::Rate::re, 4, problem.horizon, problem.n));
  // Another seed draws other datasets.
  problem.seed = 2;
  CHECK(ilgap::evaluate_point(problem, theta).mean_gap != once.mean_gap);
}

// The acceptance test of the search: started at the centre of the two-state
// box, LN_SBPLX must reach at least 80% of the normalised MM gap of
// mm-lower-bound (the family's reference point) under the same 24 datasets.
// 24 trials and 60 evaluations keep it to a few seconds; the tolerance is the
// requirement itself.
TEST_CASE("the search recovers mm-lower-bound's normalised MM gap", "[search]") {
  ilgap::SearchProblem problem;
  problem.family = ilgap::find_family("two-state");
  problem.estimator = ilgap::Algorithm::mm;
  problem.n = 100;
  problem.horizon = 8;
  problem.trials = 24;
  problem.seed = 3;
  ilgap::SearchSettings settings;
  settings.evaluations = 60;
  int calls = 0;
  const auto result = ilgap::search_worst_case(
      problem, settings,
      [&](int k, const ilgap::PointValue&, const ilgap::PointValue&) { CHECK(k == ++calls); });
  CHECK(calls == static_cast<int>(result.history.size()));
  CHECK(calls <= settings.evaluations);
  INFO("reference " << result.reference.normalised_gap << ", start " << result.start.normalised_gap
                    << ", best " << result.best.normalised_gap);
  REQUIRE(result.reference.normalised_gap > 0.0);
  CHECK(result.start.normalised_gap < 0.8 * result.reference.normalised_gap);
  CHECK(result.best.normalised_gap >= 0.8 * result.reference.normalised_gap);
  // The best point's value is the objective at its θ.
  CHECK(ilgap::evaluate_point(problem, result.best.theta).normalised_gap ==
        result.best.normalised_gap);
}

TEST_CASE("ilgap search writes a loadable instance and a sweep that repeats its trials",
          "[search][cli]") {
  TempDir dir("search");
  const auto out = dir / "found";
  const auto run = run_ilgap(
      "search two-state --estimator mm --n 40 -H 6 --trials 6 "
      "--evaluations 12 --seed 9 -q --out " +
      quoted(out));
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("mm-lower-bound: gap/rate"));
  const auto mdp = ilgap::read_instance(out / "instance.json");
  CHECK(mdp.name() == "two-state");
  CHECK(mdp.horizon() == 6);
  CHECK(mdp.parameters().at("search_seed") == 9);
  const json report = json::parse(ilgap::test::slurp(out / "search.json"));
  CHECK(report.at("seed") == 9);
  CHECK(report.at("history").size() <= 12);
  const double best_gap = report.at("best").at("mean_gap").get<double>();
  // The instance file is the best point at (N, H).
  std::map<std::string, double> theta = report.at("best").at("theta");
  for (const auto& [name, value] : theta) CHECK(mdp.parameters().at(name) == value);

  // `ilgap solve` runs all three estimators on it.
  REQUIRE(run_ilgap("sample --instance " + quoted(out / "instance.json") +
                    " --n 40 --seed 9 --out " + quoted(dir / "data.csv"))
              .exit_code == 0);
  const auto solved = run_ilgap("solve --json --instance " + quoted(out / "instance.json") +
                                " --data " + quoted(dir / "data.csv"));
  REQUIRE(solved.exit_code == 0);
  CHECK(json::parse(solved.out).contains("re"));
  const auto config = ilgap::load_sweep_config((out / "sweep.json").string(), ".");
  REQUIRE(config.grids.size() == 1);
  CHECK(config.grids[0].instance == "two-state");
  // The sweep's cell (N, H) = (40, 6) draws the search's streams: its mean MM gap
  // is the best point's, to rounding.
  const auto swept = run_ilgap("sweep " + quoted(out / "sweep.json") + " -q --threads 1 --out " +
                               quoted(dir / "sweep"));
  REQUIRE(swept.exit_code == 0);
  const std::string trials = ilgap::test::slurp(dir / "sweep" / "trials.csv");
  double sum = 0.0;
  int count = 0;
  for (const ilgap::TrialRow& row : ilgap::read_trials(dir / "sweep" / "trials.csv"))
    if (row.horizon == 6 && row.n == 40 && row.estimator == ilgap::Algorithm::mm) {
      sum += row.gap;
      ++count;
    }
  CHECK(count == 6);
  CHECK(sum / count == Approx(best_gap).margin(1e-12));
  // Shards of a family sweep merge into the same trials.csv.
  for (const std::string shard : {"0", "1"})
    REQUIRE(run_ilgap("sweep " + quoted(out / "sweep.json") + " -q --shard " + shard + "/2 --out " +
                      quoted(dir / ("shard" + shard)))
                .exit_code == 0);
  REQUIRE(run_ilgap("merge --out " + quoted(dir / "merged") + " " + quoted(dir / "shard0") + " " +
                    quoted(dir / "shard1"))
              .exit_code == 0);
  CHECK(ilgap::test::slurp(dir / "merged" / "trials.csv") == trials);
}

TEST_CASE("ilgap search rejects bad input without writing", "[search][cli]") {
  TempDir dir("search-errors");
  const auto unknown = run_ilgap("search three-state --out " + quoted(dir / "a"));
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Contains("known families"));
  const auto start = run_ilgap("search two-state --start gamma=2 --out " + quoted(dir / "b"));
  CHECK(start.exit_code == 2);
  CHECK_THAT(start.err, Contains("--start"));
  const auto horizon = run_ilgap("search two-state -H 3 --out " + quoted(dir / "c"));
  CHECK(horizon.exit_code == 2);
  CHECK_THAT(horizon.err, Contains("minimum 4"));
  CHECK_FALSE(std::filesystem::exists(dir / "a"));
  CHECK_FALSE(std::filesystem::exists(dir / "b"));
  CHECK_FALSE(std::filesystem::exists(dir / "c"));
}

TEST_CASE("sweep grids name family points by parameter", "[search][sweep]") {
  const auto& family = ilgap::find_family("leaver");
  const json theta = ilgap::named_point(family, ilgap::reference_point(family));
  auto config = [&](json grid) {
    return json{{"name", "families"},
                {"seed", 1},
                {"trials", 2},
                {"estimators", {"re"}},
                {"grids", json::array({grid})}};
  };
  const json grid = {{"family", "leaver"}, {"theta", theta}, {"horizons", {5}}, {"n", {20, 40}}};
  const auto parsed = ilgap::parse_sweep_config(config(grid), "families.json");
  CHECK(parsed.grids[0].theta == ilgap::reference_point(family));
  // The family point at a cell is re-lower-bound but for its name.
  CHECK(body(ilgap::grid_instance(parsed.grids[0], {40, 5})) ==
        body(ilgap::re_lower_bound(params(40, 5))));
  auto rejects = [&](json bad, const std::string& message) {
    INFO(bad.dump());
    CHECK_THROWS_WITH(ilgap::parse_sweep_config(config(bad), "families.json"), Contains(message));
  };
  json unknown = grid;
  unknown["family"] = "leavers";
  rejects(unknown, "grids[0].family: family: name = \"leavers\" is unknown");
  json missing = grid;
  missing["theta"].erase("split");
  rejects(missing, "grids[0].theta: leaver: parameter split is missing");
  json outside = grid;
  outside["theta"]["stick"] = 0.1;
  rejects(outside, "stick = 0.1 is not in [0.5, 1]");
  json with_states = grid;
  with_states["states"] = 5;
  rejects(with_states, "grids[0].states: is not used with \"family\"");
  json orphan = {{"instance", "re-lower-bound"}, {"theta", theta}, {"horizons", {5}}, {"n", {20}}};
  rejects(orphan, "grids[0].theta: needs \"family\"");
  json short_horizon = grid;
  short_horizon["horizons"] = {2};
  rejects(short_horizon, "cell H = 2, N = 20: leaver: horizon = 2 must be at least 3");
}
