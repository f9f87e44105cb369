// Linear sweeps on the sweep runner: the same trials.csv for any thread count
// and after an interruption followed by --resume, and the runner's refusals.
#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/cut_sweep.hpp"
#include "../support/run.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

namespace {

// 2 × 2 × 2 cells of 4 trials with both moment-matching LPs (warm-started
// within a trial, so the LP path is part of what must not depend on threads):
// about a second on one thread in Release.
void write_config(const std::filesystem::path& path, int seed = 3) {
  const nlohmann::json config = {
      {"name", "linear-resume-test"},
      {"seed", seed},
      {"trials", 4},
      {"instance", {{"family", "sphere"}, {"states", 120}, {"seed", 2}}},
      {"estimators", {{"solve_lp", true}}},
      {"grids", {{{"dimensions", {2, 3}}, {"horizons", {3, 5}}, {"n", {16, 48}}}}}};
  std::ofstream(path) << config.dump(2);
}

std::string sweep(const std::filesystem::path& config, const std::filesystem::path& out,
                  const std::string& flags) {
  return "linear sweep " + quoted(config) + " -q " + flags + " --out " + quoted(out);
}

}  // namespace

TEST_CASE("a linear sweep writes the same trials.csv for 1 and 2 threads", "[linear][sweep]") {
  TempDir dir("linear-threads");
  const auto config = dir / "config.json";
  write_config(config);
  REQUIRE(run_ilgap(sweep(config, dir / "one", "--threads 1")).exit_code == 0);
  REQUIRE(run_ilgap(sweep(config, dir / "two", "--threads 2")).exit_code == 0);
  const std::string one = slurp(dir / "one" / "trials.csv");
  // 2 dimensions × 2 horizons × 2 N × 4 trials rows and the header.
  CHECK(std::count(one.begin(), one.end(), '\n') == 33);
  CHECK(one == slurp(dir / "two" / "trials.csv"));
  CHECK(slurp(dir / "one" / "summary.json") == slurp(dir / "two" / "summary.json"));
  // One timing per trial, beside (not in) trials.csv.
  const std::string timings = slurp(dir / "two" / "timings.csv");
  CHECK(std::count(timings.begin(), timings.end(), '\n') == 33);
  // A different seed gives different rows: the comparison above can fail.
  write_config(config, 4);
  REQUIRE(run_ilgap(sweep(config, dir / "other", "--threads 2")).exit_code == 0);
  CHECK(slurp(dir / "other" / "trials.csv") != one);
}

TEST_CASE("a linear sweep cut or killed and resumed ends with the same files", "[linear][sweep]") {
  TempDir dir("linear-resume");
  const auto config = dir / "config.json";
  write_config(config);
  REQUIRE(run_ilgap(sweep(config, dir / "full", "--threads 2")).exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  const std::string summary = slurp(dir / "full" / "summary.json");

  for (const std::size_t cut : cut_positions(full)) {
    INFO("cut at byte " << cut);
    const auto out = dir / ("cut" + std::to_string(cut));
    write_cut_sweep(dir / "full", full, cut, out);
    const auto run = run_ilgap(sweep(config, out, "--resume --threads 2"));
    REQUIRE(run.exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
    CHECK(slurp(out / "summary.json") == summary);
  }

  // SIGKILL at a few moments (before, during or after the trials: each must
  // resume to the same files).
  for (const double delay : {0.1, 0.4, 0.9}) {
    INFO("killed after " << delay << " s");
    const auto out = dir / ("killed" + std::to_string(delay));
    ilgap::test::run_ilgap_killed_after(delay, sweep(config, out, "--threads 2"));
    const auto resumed = run_ilgap(sweep(config, out, "--resume --threads 1"));
    REQUIRE(resumed.exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
    CHECK(slurp(out / "summary.json") == summary);
  }
}

TEST_CASE("a linear sweep refuses to overwrite or to resume another configuration",
          "[linear][sweep]") {
  TempDir dir("linear-refuse");
  const auto config = dir / "config.json";
  write_config(config);
  REQUIRE(run_ilgap(sweep(config, dir / "a", "--threads 2")).exit_code == 0);
  const std::string before = slurp(dir / "a" / "trials.csv");
  const auto again = run_ilgap(sweep(config, dir / "a", ""));
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("--resume"));
  write_config(config, 9);
  const auto mixed = run_ilgap(sweep(config, dir / "a", "--resume"));
  CHECK(mixed.exit_code == 2);
  CHECK_THAT(mixed.err, Contains("different sweep configuration"));
  CHECK(slurp(dir / "a" / "trials.csv") == before);
  // Rows of another sweep at a position are refused, not silently kept.
  write_config(config);
  std::string swapped = before;
  const auto first = swapped.find("\n2,3,16,0,") + 1;
  REQUIRE(first != 0);
  swapped.replace(first, 8, "3,3,16,0");
  std::ofstream(dir / "a" / "trials.csv", std::ios::binary) << swapped;
  const auto foreign = run_ilgap(sweep(config, dir / "a", "--resume"));
  CHECK(foreign.exit_code == 2);
  CHECK_THAT(foreign.err, Contains("line 2"));
}
