// The `ilgap` command line end to end: files it writes, JSON it prints, and
// exit code 2 with a one-line message (and no output file) on bad input.
#include <cmath>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"

using Catch::Matchers::Contains;
using ilgap::test::quoted;
using ilgap::test::run_ilgap;
using ilgap::test::TempDir;

TEST_CASE("instance, sample and solve round trip through files", "[cli]") {
  TempDir dir("cli");
  const auto instance = dir / "mm.json", data = dir / "mm.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 8 --out " + quoted(instance)).exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 100 --seed 3 --out " + quoted(data)).exit_code == 0);
  const auto run = run_ilgap("solve --instance " + quoted(instance) + " --data " + quoted(data) + " --json");
  REQUIRE(run.exit_code == 0);
  const auto json = nlohmann::json::parse(run.out);
  for (const char* algo : {"bc", "mm", "re"}) {
    INFO(algo);
    REQUIRE(json.contains(algo));
    const auto& e = json[algo];
    // The gap can never exceed the worst-case gap (the sup over rewards in [0,1]).
    CHECK(e["gap"].get<double>() <= e["worst_case_gap"].get<double>() + 1e-12);
    CHECK(e["worst_case_gap"].get<double>() <= 8.0);
  }
  CHECK(json["bc"]["objective"].is_null());
  CHECK(json["mm"]["certificate_residual"].get<double>() <= 1e-9);
  CHECK(json["re"]["lp_seconds"].get<double>() >= 0.0);
  // Same seed, same dataset, bit for bit.
  const auto again = dir / "again.csv";
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 100 --seed 3 --out " + quoted(again)).exit_code == 0);
  CHECK(ilgap::test::slurp(again) == ilgap::test::slurp(data));
}

TEST_CASE("solve --lp-solver staircase-ipm reaches CLP's MM and RE objectives", "[cli][staircase]") {
  TempDir dir("staircase");
  const auto instance = dir / "random.json", data = dir / "random.csv";
  REQUIRE(run_ilgap("instance random --horizon 12 -S 6 -A 3 --successors 3 --seed 5 --out " +
                    quoted(instance)).exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 40 --seed 2 --out " + quoted(data)).exit_code == 0);
  const std::string common = "solve --instance " + quoted(instance) + " --data " + quoted(data) +
                             " --algos mm,re --json";
  const auto clp = run_ilgap(common);
  const auto ipm = run_ilgap(common + " --lp-solver staircase-ipm");
  REQUIRE(clp.exit_code == 0);
  REQUIRE(ipm.exit_code == 0);
  const auto a = nlohmann::json::parse(clp.out), b = nlohmann::json::parse(ipm.out);
  for (const char* algo : {"mm", "re"}) {
    INFO(algo);
    // Both are certified to a relative 1e-9 of the same optimum.
    const double objective = a[algo]["objective"].get<double>();
    CHECK(b[algo]["objective"].get<double>() == Approx(objective).margin(3e-9 * std::max(1.0, objective)));
    CHECK(b[algo]["certificate_residual"].get<double>() <= 1e-9);
    CHECK(objective > 0.0);
  }
  const auto bad = run_ilgap(common + " --lp-solver simplex");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("simplex"));
}

TEST_CASE("bad input exits with code 2, one line naming the problem, and no output", "[cli]") {
  TempDir dir("bad");
  const auto instance = dir / "mm.json", data = dir / "mm.csv", out = dir / "out.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 6 --out " + quoted(instance)).exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 10 --out " + quoted(data)).exit_code == 0);

  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {"sample --instance " + quoted(dir / "missing.json") + " --n 5 --out " + quoted(out), "missing.json"},
      {"instance no-such-instance --out " + quoted(out), "no-such-instance"},
      {"instance mm-lower-bound --horizon 3 --out " + quoted(out), "horizon"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(data) + " --algos bc,xx", "xx"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(data) + " --re-second-term d3", "d3"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(dir / "none.csv"), "none.csv"},
      {"sample --instance " + quoted(instance) + " --n 5 --out " + quoted(dir / "no" / "dir" / "x.csv"), "x.csv"},
  };
  for (const auto& c : cases) {
    INFO(c.arguments);
    const auto run = run_ilgap(c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Contains(c.expected));
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("a dataset that does not fit the instance is rejected", "[cli]") {
  TempDir dir("fit");
  const auto mm = dir / "mm.json", bc = dir / "bc.json", data = dir / "bc.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 6 --out " + quoted(mm)).exit_code == 0);
  REQUIRE(run_ilgap("instance bc-lower-bound --n 100 --horizon 6 --out " + quoted(bc)).exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(bc) + " --n 10 --out " + quoted(data)).exit_code == 0);
  const auto run = run_ilgap("solve --instance " + quoted(mm) + " --data " + quoted(data));
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("bc.csv"));
  CHECK_THAT(run.err, Contains("trajectory"));
}
