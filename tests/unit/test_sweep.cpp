// Sweeps: identical trials.csv for any thread count and after any
// interruption followed by --resume; configuration errors name the field.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <random>

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/cut_sweep.hpp"
#include "../support/run.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

namespace {

// A sweep big enough to be interrupted mid-run (a few seconds on one thread).
void write_config(const std::filesystem::path& path, int trials) {
  const nlohmann::json config = {
      {"name", "resume-test"},
      {"seed", 5},
      {"trials", trials},
      {"estimators", {"bc", "mm", "re"}},
      {"grids",
       {{{"instance", "bc-lower-bound"}, {"horizons", {10, 30}}, {"n", {50, 400}}},
        {{"instance", "mm-lower-bound"}, {"horizons", {8}}, {"n", {25, 400}}}}}};
  std::ofstream(path) << config.dump(2);
}

}  // namespace

TEST_CASE("a sweep writes the same trials.csv for 1 and 2 threads", "[sweep]") {
  TempDir dir("threads");
  REQUIRE(run_ilgap("sweep quick -q --threads 1 --out " + quoted(dir / "one")).exit_code == 0);
  REQUIRE(run_ilgap("sweep quick -q --threads 2 --out " + quoted(dir / "two")).exit_code == 0);
  const auto one = slurp(dir / "one" / "trials.csv");
  CHECK(one.size() > 1000);
  CHECK(one == slurp(dir / "two" / "trials.csv"));
  CHECK(slurp(dir / "one" / "summary.json") == slurp(dir / "two" / "summary.json"));
}

TEST_CASE("resuming a truncated trials.csv reproduces the uninterrupted file", "[sweep]") {
  TempDir dir("truncate");
  REQUIRE(run_ilgap("sweep quick -q --out " + quoted(dir / "full")).exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  for (const std::size_t cut : cut_positions(full)) {
    INFO("cut at byte " << cut);
    const auto out = dir / ("cut" + std::to_string(cut));
    write_cut_sweep(dir / "full", full, cut, out);
    const auto run = run_ilgap("sweep quick -q --resume --out " + quoted(out));
    REQUIRE(run.exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
  }
}

TEST_CASE("a sweep killed with SIGKILL and resumed ends with the same trials.csv", "[sweep]") {
  TempDir dir("kill");
  const auto config = dir / "config.json";
  write_config(config, 40);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "full"))
              .exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  for (const double delay : {0.05, 0.3, 0.8}) {
    INFO("killed after " << delay << " s");
    const auto out = dir / ("killed" + std::to_string(delay));
    ilgap::test::run_ilgap_killed_after(
        delay, "sweep " + quoted(config) + " -q --threads 2 --out " + quoted(out));
    const auto resumed =
        run_ilgap("sweep " + quoted(config) + " -q --resume --threads 1 --out " + quoted(out));
    REQUIRE(resumed.exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
  }
}

TEST_CASE("sweep refuses to overwrite, mix configurations or read bad configs", "[sweep]") {
  TempDir dir("refuse");
  REQUIRE(run_ilgap("sweep quick -q --out " + quoted(dir / "a")).exit_code == 0);
  const auto again = run_ilgap("sweep quick -q --out " + quoted(dir / "a"));
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("--resume"));
  const auto config = dir / "other.json";
  write_config(config, 2);
  const auto mixed =
      run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(dir / "a"));
  CHECK(mixed.exit_code == 2);
  CHECK_THAT(mixed.err, Contains("different sweep configuration"));
  const auto unknown = run_ilgap("sweep no-such-preset --out " + quoted(dir / "b"));
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Contains("no-such-preset"));
  CHECK_THAT(unknown.err, Contains("quick"));

  struct Case {
    nlohmann::json config;
    std::string expected;
  };
  const nlohmann::json base = {
      {"name", "x"},
      {"seed", 1},
      {"trials", 2},
      {"estimators", {"bc"}},
      {"grids", {{{"instance", "mm-lower-bound"}, {"horizons", {8}}, {"n", {25}}}}}};
  std::vector<Case> cases;
  auto with = [&](const nlohmann::json::json_pointer& where, const nlohmann::json& value) {
    nlohmann::json c = base;
    c[where] = value;
    return c;
  };
  cases.push_back({with("/trials"_json_pointer, 0), "trials"});
  cases.push_back({with("/estimators/0"_json_pointer, "gail"), "estimators[0]"});
  cases.push_back({with("/grids/0/instance"_json_pointer, "nope"), "grids[0].instance"});
  cases.push_back({with("/grids/0/horizons/0"_json_pointer, 3), "grids[0]"});
  cases.push_back({with("/grids/0/n/0"_json_pointer, 2.5), "grids[0].n[0]"});
  cases.push_back({with("/trails"_json_pointer, 3), "trails"});
  for (std::size_t k = 0; k < cases.size(); ++k) {
    INFO(cases[k].config.dump());
    const auto path = dir / ("bad" + std::to_string(k) + ".json");
    std::ofstream(path) << cases[k].config.dump();
    const auto out = dir / ("out" + std::to_string(k));
    const auto run = run_ilgap("sweep " + quoted(path) + " -q --out " + quoted(out));
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Contains(cases[k].expected));
    CHECK_FALSE(std::filesystem::exists(out / "trials.csv"));
  }
}

// ---- reliability (docs/errors.md) --------------------------------------------

namespace {

// About 1-2 s on one thread in Release: big enough to be killed mid-run.
void write_kill_config(const std::filesystem::path& path) {
  const nlohmann::json config = {
      {"name", "kill-test"},
      {"seed", 11},
      {"trials", 40},
      {"estimators", {"bc", "mm", "re"}},
      {"grids",
       {{{"instance", "bc-lower-bound"}, {"horizons", {10, 30}}, {"n", {50, 400}}},
        {{"instance", "mm-lower-bound"}, {"horizons", {8}}, {"n", {25, 400}}}}}};
  std::ofstream(path) << config.dump(2);
}

bool is_prefix(const std::string& prefix, const std::string& full) {
  return prefix.size() <= full.size() && full.compare(0, prefix.size(), prefix) == 0;
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Sets an environment variable for the commands this scope runs.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

}  // namespace

TEST_CASE("a sweep killed at 24 random moments and resumed each time ends byte-identical",
          "[sweep][crash]") {
  TempDir dir("kill24");
  const auto config = dir / "config.json";
  write_kill_config(config);
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "full"))
              .exit_code == 0);
  const double full_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string full = slurp(dir / "full" / "trials.csv");
  const std::string header = full.substr(0, full.find('\n') + 1);
  // A run with nothing left to do: start-up, recovery and summaries.
  const auto idle_started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(dir / "full"))
              .exit_code == 0);
  const double idle_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_started).count();
  // Kill points drawn from a fixed seed and scaled to this build's speed (a
  // sanitizer build is several times slower): each run lives for its start-up
  // plus up to a twelfth of a full run, so 24 kills spread over the whole sweep.
  std::mt19937_64 rng(20260613);
  std::uniform_real_distribution<double> delay(0.5 * idle_seconds,
                                               0.5 * idle_seconds + full_seconds / 12);
  const auto out = dir / "killed";
  std::size_t mid_run = 0;
  for (int kill = 0; kill < 24; ++kill) {
    const double seconds = delay(rng);
    const int threads = 1 + kill % 2;
    INFO("kill " << kill << " after " << seconds << " s, " << threads << " threads");
    ilgap::test::run_ilgap_killed_after(
        seconds, fmt::format("sweep {} -q --resume --threads {} --out {}", quoted(config), threads,
                             quoted(out)));
    if (!std::filesystem::exists(out / "trials.csv")) continue;
    const std::string partial = slurp(out / "trials.csv");
    CHECK(is_prefix(partial, full));  // torn last line included
    if (partial.size() > header.size() && partial.size() < full.size()) ++mid_run;
  }
  CHECK(mid_run >= 3);  // the kills did land inside the run
  const auto resumed = run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(out));
  REQUIRE(resumed.exit_code == 0);
  CHECK(slurp(out / "trials.csv") == full);
  CHECK(slurp(out / "failures.csv") == slurp(dir / "full" / "failures.csv"));
  CHECK(slurp(out / "summary.json") == slurp(dir / "full" / "summary.json"));
}

TEST_CASE("a sweep on a full disk stops with a clear error and resumes to the same file",
          "[sweep][crash]") {
  TempDir dir("fulldisk");
  const auto config = dir / "config.json";
  write_kill_config(config);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --out " + quoted(dir / "full")).exit_code ==
          0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  REQUIRE(full.size() > 16 * 1024);
  const auto out = dir / "limited";
  // 16 KiB per file (bash counts 1024-byte blocks); SIGXFSZ ignored, so write(2)
  // fails with EFBIG instead of the process dying.
  const std::string command =
      "bash -c \"trap '' XFSZ; ulimit -f 16; exec " + std::string(ILGAP_BINARY) + " sweep " +
      config.string() + " -q --threads 2 --out " + out.string() + "\" 2>" + (dir / "err").string();
  const int status = std::system(command.c_str());
  CHECK(WIFEXITED(status));
  // A failing write is the system's failure, not the input's: exit 4.
  CHECK(WEXITSTATUS(status) == 4);
  const std::string err = slurp(dir / "err");
  CHECK_THAT(err, Contains("ilgap: I/O error: " + (out / "trials.csv").string() +
                           ": write failed: File too large"));
  CHECK(count_lines(err) == 1);
  const std::string partial = slurp(out / "trials.csv");
  CHECK(partial.size() <= 16 * 1024);
  CHECK(partial.size() > 8 * 1024);
  CHECK(is_prefix(partial, full));
  CHECK_FALSE(std::filesystem::exists(out / "summary.json"));
  const auto resumed = run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(out));
  REQUIRE(resumed.exit_code == 0);
  CHECK(slurp(out / "trials.csv") == full);
}

TEST_CASE("the same configuration run twice gives the same summary.json", "[sweep][determinism]") {
  TempDir dir("twice");
  const auto config = dir / "config.json";
  write_kill_config(config);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "a"))
              .exit_code == 0);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 1 --out " + quoted(dir / "b"))
              .exit_code == 0);
  const std::string summary = slurp(dir / "a" / "summary.json");
  CHECK(summary.size() > 1000);
  CHECK(summary == slurp(dir / "b" / "summary.json"));
  CHECK(slurp(dir / "a" / "summary.md") == slurp(dir / "b" / "summary.md"));
  CHECK(slurp(dir / "a" / "trials.csv") == slurp(dir / "b" / "trials.csv"));
}

TEST_CASE("a failed LP is recorded in failures.csv and the sweep goes on, resumably",
          "[sweep][solver]") {
  TempDir dir("fault");
  const auto config = dir / "config.json";
  write_kill_config(config);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --out " + quoted(dir / "clean")).exit_code ==
          0);
  const std::string clean = slurp(dir / "clean" / "trials.csv");
  const ScopedEnv fault("ILGAP_TEST_SOLVER_FAULT",
                        "30:50:3");  // bc-lower-bound, H 30, N 50, trial 3
  const auto run =
      run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "faulty"));
  CHECK(run.exit_code == 3);
  CHECK(count_lines(run.err) == 1);
  CHECK_THAT(run.err, Contains("ilgap: solver error: 1 of 240 trials failed"));
  CHECK_THAT(run.err, Contains("bc-lower-bound/S=6/A=2, H = 30, N = 50, trial 3, mm: injected"));
  const std::string failures = slurp(dir / "faulty" / "failures.csv");
  CHECK(count_lines(failures) == 2);
  CHECK_THAT(failures, Contains("\nbc-lower-bound,6,2,30,50,3,mm,\""));
  // trials.csv is the clean file without that trial's three rows, and the
  // summaries were still written.
  const std::string faulty = slurp(dir / "faulty" / "trials.csv");
  CHECK(count_lines(faulty) + 3 == count_lines(clean));
  CHECK(faulty.find("bc-lower-bound,6,2,30,50,3,") == std::string::npos);
  CHECK(clean.find("bc-lower-bound,6,2,30,50,3,") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "faulty" / "summary.json"));

  // Interrupted before the failure (failures.csv still empty) or after it:
  // resuming reproduces both files.
  const std::string failures_header = failures.substr(0, failures.find('\n') + 1);
  for (const std::size_t cut : {faulty.size() / 4, faulty.size() * 3 / 4}) {
    INFO("cut at byte " << cut);
    const auto out = dir / ("cut" + std::to_string(cut));
    std::filesystem::create_directories(out);
    std::filesystem::copy_file(dir / "faulty" / "sweep.json", out / "sweep.json");
    std::filesystem::copy_file(dir / "faulty" / "trials.digest", out / "trials.digest");
    std::ofstream(out / "trials.csv", std::ios::binary) << faulty.substr(0, cut);
    std::ofstream(out / "failures.csv", std::ios::binary)
        << (cut < faulty.size() / 2 ? failures_header : failures);
    const auto resumed = run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(out));
    CHECK(resumed.exit_code == 3);
    CHECK(slurp(out / "trials.csv") == faulty);
    CHECK(slurp(out / "failures.csv") == failures);
  }
}
