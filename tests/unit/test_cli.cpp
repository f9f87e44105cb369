// The `ilgap` command line end to end: files it writes, JSON it prints, and
// exit code 2 with a one-line message (and no output file) on bad input.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

TEST_CASE("instance, sample and solve round trip through files", "[cli]") {
  TempDir dir("cli");
  const auto instance = dir / "mm.json", data = dir / "mm.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 8 --out " + quoted(instance))
              .exit_code == 0);
  REQUIRE(
      run_ilgap("sample --instance " + quoted(instance) + " --n 100 --seed 3 --out " + quoted(data))
          .exit_code == 0);
  const auto run =
      run_ilgap("solve --instance " + quoted(instance) + " --data " + quoted(data) + " --json");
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
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 100 --seed 3 --out " +
                    quoted(again))
              .exit_code == 0);
  CHECK(ilgap::test::slurp(again) == ilgap::test::slurp(data));
}

TEST_CASE("solve --lp-solver staircase-ipm reaches CLP's MM and RE objectives",
          "[cli][staircase]") {
  TempDir dir("staircase");
  const auto instance = dir / "random.json", data = dir / "random.csv";
  REQUIRE(run_ilgap("instance random --horizon 12 -S 6 -A 3 --successors 3 --seed 5 --out " +
                    quoted(instance))
              .exit_code == 0);
  REQUIRE(
      run_ilgap("sample --instance " + quoted(instance) + " --n 40 --seed 2 --out " + quoted(data))
          .exit_code == 0);
  const std::string common =
      "solve --instance " + quoted(instance) + " --data " + quoted(data) + " --algos mm,re --json";
  const auto clp = run_ilgap(common);
  const auto ipm = run_ilgap(common + " --lp-solver staircase-ipm");
  const auto sparse = run_ilgap(common + " --lp-solver staircase-ipm-sparse");
  const auto automatic = run_ilgap(common + " --lp-solver auto");
  REQUIRE(clp.exit_code == 0);
  REQUIRE(ipm.exit_code == 0);
  REQUIRE(sparse.exit_code == 0);
  REQUIRE(automatic.exit_code == 0);
  const auto a = nlohmann::json::parse(clp.out), b = nlohmann::json::parse(ipm.out);
  const auto c = nlohmann::json::parse(sparse.out), d = nlohmann::json::parse(automatic.out);
  for (const char* algo : {"mm", "re"}) {
    INFO(algo);
    // All are certified to a relative 1e-9 of the same optimum.
    const double objective = a[algo]["objective"].get<double>();
    for (const auto* ipm_out : {&b, &c}) {
      CHECK((*ipm_out)[algo]["objective"].get<double>() ==
            Approx(objective).margin(3e-9 * std::max(1.0, objective)));
      CHECK((*ipm_out)[algo]["certificate_residual"].get<double>() <= 1e-9);
    }
    CHECK(objective > 0.0);
    CHECK(c[algo]["lp_solver"] == "staircase-ipm-sparse");
    // 12 x 6 x 3 = 216 occupancy columns: small enough for CLP's exact vertex.
    CHECK(d[algo]["lp_solver"] == "clp");
    CHECK(d[algo]["objective"].get<double>() == objective);
  }
  const auto bad = run_ilgap(common + " --lp-solver simplex");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("simplex"));
}

TEST_CASE("bad input exits with code 2, one line naming the problem, and no output", "[cli]") {
  TempDir dir("bad");
  const auto instance = dir / "mm.json", data = dir / "mm.csv", out = dir / "out.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 6 --out " + quoted(instance))
              .exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 10 --out " + quoted(data))
              .exit_code == 0);

  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {"sample --instance " + quoted(dir / "missing.json") + " --n 5 --out " + quoted(out),
       "missing.json"},
      {"instance no-such-instance --out " + quoted(out), "no-such-instance"},
      {"instance mm-lower-bound --horizon 3 --out " + quoted(out), "horizon"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(data) + " --algos bc,xx", "xx"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(data) + " --re-second-term d3",
       "d3"},
      {"solve --instance " + quoted(instance) + " --data " + quoted(dir / "none.csv"), "none.csv"},
      // An --out in a missing directory is an I/O failure (exit 4, test_errors.cpp).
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
  REQUIRE(run_ilgap("instance mm-lower-bound --n 100 --horizon 6 --out " + quoted(mm)).exit_code ==
          0);
  REQUIRE(run_ilgap("instance bc-lower-bound --n 100 --horizon 6 --out " + quoted(bc)).exit_code ==
          0);
  REQUIRE(
      run_ilgap("sample --instance " + quoted(bc) + " --n 10 --out " + quoted(data)).exit_code ==
      0);
  const auto run = run_ilgap("solve --instance " + quoted(mm) + " --data " + quoted(data));
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("bc.csv"));
  CHECK_THAT(run.err, Contains("trajectory"));
}

namespace {

// Starts ilgap (tests/support/run.hpp's spawn_ilgap), which must start.
pid_t start_ilgap(const std::vector<std::string>& arguments, const std::filesystem::path& err) {
  const pid_t pid = spawn_ilgap(arguments, err);
  REQUIRE(pid > 0);
  return pid;
}

}  // namespace

TEST_CASE("SIGINT and SIGTERM stop a sweep between trials, --resume completes it",
          "[cli][signals]") {
  TempDir dir("signals");
  const auto config = dir / "signals.json";
  // 3 estimators x 6 cells x 30 trials: long enough to be interrupted midway.
  std::ofstream(config) << nlohmann::json{
      {"name", "signals"},
      {"seed", 4},
      {"trials", 30},
      {"estimators", {"bc", "mm", "re"}},
      {"grids",
       {{{"instance", "bc-lower-bound"}, {"horizons", {12, 40}}, {"n", {60, 500}}},
        {{"instance", "mm-lower-bound"},
         {"horizons", {10}},
         {"n", {30, 500}}}}}}.dump();
  const auto full = dir / "full";
  REQUIRE(
      run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(full)).exit_code ==
      0);
  const std::string full_trials = ilgap::test::slurp(full / "trials.csv");
  const std::size_t full_lines = line_count(full / "trials.csv");

  for (const int signal : {SIGINT, SIGTERM}) {
    const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    INFO(name);
    const auto out = dir / name;
    const pid_t pid = start_ilgap(
        {"sweep", config.string(), "-q", "--threads", "2", "--out", out.string()}, dir / "err");
    // A fifth of the trials written, then the signal.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (line_count(out / "trials.csv") < full_lines / 5 &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE(::kill(pid, signal) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    const std::string err = ilgap::test::slurp(dir / "err");
    INFO(err);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + signal);
    CHECK(err == "ilgap: interrupted: " + name +
                     ": stopped between trials; the files hold every trial before, and --resume "
                     "continues\n");
    // A prefix of whole trials (3 rows each) of the uninterrupted file.
    const std::string part = ilgap::test::slurp(out / "trials.csv");
    CHECK(part.size() < full_trials.size());
    CHECK(full_trials.compare(0, part.size(), part) == 0);
    CHECK((line_count(out / "trials.csv") - 1) % 3 == 0);
    CHECK_FALSE(std::filesystem::exists(out / "summary.json"));
    REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --resume --out " + quoted(out))
                .exit_code == 0);
    CHECK(ilgap::test::slurp(out / "trials.csv") == full_trials);
    CHECK(ilgap::test::slurp(out / "summary.json") == ilgap::test::slurp(full / "summary.json"));
  }
}

TEST_CASE("SIGINT stops a linear sweep between trials too", "[cli][signals][linear]") {
  TempDir dir("signals-linear");
  const auto full = dir / "full", out = dir / "interrupted";
  REQUIRE(run_ilgap("linear sweep linear-quick -q --threads 2 --out " + quoted(full)).exit_code ==
          0);
  const std::string full_trials = ilgap::test::slurp(full / "trials.csv");
  const pid_t pid = start_ilgap(
      {"linear", "sweep", "linear-quick", "-q", "--threads", "2", "--out", out.string()},
      dir / "err");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (line_count(out / "trials.csv") < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  REQUIRE(::kill(pid, SIGINT) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  INFO(ilgap::test::slurp(dir / "err"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::string part = ilgap::test::slurp(out / "trials.csv");
  CHECK(part.size() < full_trials.size());
  CHECK(full_trials.compare(0, part.size(), part) == 0);
  REQUIRE(run_ilgap("linear sweep linear-quick -q --threads 2 --resume --out " + quoted(out))
              .exit_code == 0);
  CHECK(ilgap::test::slurp(out / "trials.csv") == full_trials);
}

TEST_CASE("sample --seed S --trial K draws the dataset of trial K of a sweep with seed S",
          "[cli]") {
  TempDir dir("cli-trial");
  const auto config = dir / "sweep.json", instance = dir / "mm.json";
  std::ofstream(config) << R"({"name": "one-cell", "seed": 20221128, "trials": 3,
    "estimators": ["mm"], "grids": [{"instance": "mm-lower-bound", "horizons": [8], "n": [25]}]})";
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --out " + quoted(dir / "out")).exit_code == 0);
  REQUIRE(
      run_ilgap("instance mm-lower-bound --n 25 --horizon 8 --out " + quoted(instance)).exit_code ==
      0);
  std::ifstream trials(dir / "out" / "trials.csv");
  std::string line;
  std::getline(trials, line);  // header; estimation_error is the 10th column
  for (int trial = 0; trial < 3; ++trial) {
    INFO("trial " << trial);
    REQUIRE(std::getline(trials, line));
    std::vector<std::string> cells;
    for (std::size_t start = 0, comma; start <= line.size(); start = comma + 1) {
      comma = std::min(line.find(',', start), line.size());
      cells.push_back(line.substr(start, comma - start));
    }
    const auto data = dir / ("trial" + std::to_string(trial) + ".csv");
    REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 25 --seed 20221128 --trial " +
                      std::to_string(trial) + " --out " + quoted(data))
                .exit_code == 0);
    const auto solved = run_ilgap("solve --instance " + quoted(instance) + " --data " +
                                  quoted(data) + " --algos mm --json");
    REQUIRE(solved.exit_code == 0);
    // The empirical target's error is a function of the dataset: another
    // stream gives another value (the sweep's rows differ between trials).
    CHECK(nlohmann::json::parse(solved.out)["mm"]["estimation_error"].get<double>() ==
          std::stod(cells.at(9)));
  }
}
