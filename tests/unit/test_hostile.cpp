// Hostile conditions (docs/errors.md, "Hostile conditions"), one test per
// class, end to end through the `ilgap` binary: two writers on one result
// directory, result rows edited or added by hand, a resume without its
// stamp, duplicated configuration, sizes beyond memory and meaningless
// option values, a gnuplot that never exits, SIGINT at random moments, a
// walker trial killed between its games, and a MuJoCo simulation that
// diverges.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/walkers/mujoco_env.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

namespace {

namespace fs = std::filesystem;

// A sweep of 3 estimators x 2 cells x `trials` trials (under a second for 20).
void write_config(const fs::path& path, int trials, int seed = 4) {
  std::ofstream(path) << nlohmann::json{
      {"name", "hostile"},
      {"seed", seed},
      {"trials", trials},
      {"estimators", {"bc", "mm", "re"}},
      {"grids",
       {{{"instance", "bc-lower-bound"},
         {"horizons", {12}},
         {"n", {60, 200}}}}}}.dump();
}

std::string sweep(const fs::path& config, const fs::path& out, const std::string& flags = "") {
  return "sweep " + quoted(config) + " -q --threads 2 " + flags + " --out " + quoted(out);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The offset of line `line` (1-based) of `text`.
std::size_t line_offset(const std::string& text, int line) {
  std::size_t offset = 0;
  for (int k = 1; k < line; ++k) offset = text.find('\n', offset) + 1;
  return offset;
}

void expect_refusal(const Run& run, const std::vector<std::string>& parts) {
  INFO(run.err);
  CHECK(run.exit_code == 2);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  for (const auto& part : parts) CHECK_THAT(run.err, Contains(part));
}

// `ilgap walker experiment` with `preset_and_flags`, no figures, quiet, into
// `out`, and `flag` if any: as words for spawn_ilgap ...
std::vector<std::string> walker_words(std::vector<std::string> preset_and_flags,
                                      const fs::path& out, const std::string& flag) {
  std::vector<std::string> words = {"walker", "experiment"};
  words.insert(words.end(), preset_and_flags.begin(), preset_and_flags.end());
  for (const std::string word : {"--no-plot", "--quiet", "--out"}) words.push_back(word);
  words.push_back(out.string());
  if (!flag.empty()) words.push_back(flag);
  return words;
}

// ... and as run_ilgap's shell text.
std::string shell_text(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += quoted(fs::path(word)) + " ";
  return text;
}

// Waits (up to a minute) until `path` holds at least `lines` lines.
void wait_for_lines(const fs::path& path, std::size_t lines) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (line_count(path) < lines && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

// The exit code, or minus the signal that ended the process.
int wait_exit(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

TEST_CASE("a second writer of a result directory is refused, a killed writer's lock is not",
          "[hostile][lock]") {
  TempDir dir("lock");
  const auto config = dir / "config.json";
  write_config(config, 400);
  const auto out = dir / "out";
  const pid_t first = spawn_ilgap(
      {"sweep", config.string(), "-q", "--threads", "1", "--out", out.string()}, dir / "first.err");
  REQUIRE(first > 0);
  wait_for_lines(out / "trials.csv", 4);
  // Two processes at once: the second, resuming the same directory, is refused.
  const auto second = run_ilgap(sweep(config, out, "--resume"));
  expect_refusal(second, {out.string(), fmt::format("PID {}", first), "another ilgap process"});
  const auto fresh = run_ilgap(sweep(config, out));
  expect_refusal(fresh, {fmt::format("PID {}", first)});
  // The first is killed, as by a crash: its lock goes with it.
  REQUIRE(::kill(first, SIGKILL) == 0);
  CHECK(wait_exit(first) == -SIGKILL);
  CHECK(fs::exists(out / "lock"));
  REQUIRE(run_ilgap(sweep(config, out, "--resume")).exit_code == 0);
  REQUIRE(run_ilgap(sweep(config, dir / "whole")).exit_code == 0);
  CHECK(slurp(out / "trials.csv") == slurp(dir / "whole" / "trials.csv"));
}

TEST_CASE("an edited, non-finite or added row is refused by resume, plot and merge",
          "[hostile][integrity]") {
  TempDir dir("integrity");
  const auto config = dir / "config.json";
  write_config(config, 4);
  const auto full = dir / "full";
  REQUIRE(run_ilgap(sweep(config, full)).exit_code == 0);
  const std::string trials = slurp(full / "trials.csv");
  const auto row3 = line_offset(trials, 3), row4 = line_offset(trials, 4);
  const std::string line3 = trials.substr(row3, row4 - row3);
  // Field 8 (gap) of line 3, as a text span.
  std::size_t gap = row3;
  for (int comma = 0; comma < 7; ++comma) gap = trials.find(',', gap) + 1;
  const std::size_t gap_end = trials.find(',', gap);

  struct Case {
    std::string name, text;
    std::vector<std::string> expected;
  };
  std::string edited = trials;
  edited[gap_end - 1] = edited[gap_end - 1] == '1' ? '2' : '1';  // the last digit of the gap
  std::string nan = trials;
  nan.replace(gap, gap_end - gap, "nan");
  std::string inf = trials;
  inf.replace(gap, gap_end - gap, "inf");
  const std::vector<Case> cases = {
      {"edited", edited, {"line 3", "differs from the one ilgap wrote"}},
      {"nan", nan, {"line 3", "field 8 is nan"}},
      {"inf", inf, {"line 3", "field 8 is inf"}},
      {"appended",
       trials + line3,
       {fmt::format("line {}", line_count(full / "trials.csv") + 1), "did not write"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const auto out = dir / c.name;
    fs::copy(full, out);
    write_text(out / "trials.csv", c.text);
    expect_refusal(run_ilgap(sweep(config, out, "--resume")), c.expected);
    CHECK(slurp(out / "trials.csv") == c.text);  // refused, not cut or rewritten
    expect_refusal(run_ilgap("plot " + quoted(out) + " --out " + quoted(dir / "figures")),
                   c.expected);
  }
  // A shard with an edited row does not merge.
  for (int k = 0; k < 2; ++k)
    REQUIRE(run_ilgap(sweep(config, dir / fmt::format("s{}", k), fmt::format("--shard {}/2", k)))
                .exit_code == 0);
  std::string shard = slurp(dir / "s1" / "trials.csv");
  const auto last_digit = shard.find(',', line_offset(shard, 2) + 1) - 1;
  shard[last_digit] = shard[last_digit] == '1' ? '2' : '1';
  write_text(dir / "s1" / "trials.csv", shard);
  expect_refusal(run_ilgap("merge " + quoted(dir / "s0") + " " + quoted(dir / "s1") + " --out " +
                           quoted(dir / "merged")),
                 {(dir / "s1" / "trials.csv").string(), "line 2"});
}

TEST_CASE("a resume needs sweep.json: another seed cannot continue a directory without it",
          "[hostile][integrity]") {
  TempDir dir("stamp");
  const auto config = dir / "config.json", other = dir / "other.json";
  write_config(config, 4);
  write_config(other, 4, 9);
  const auto out = dir / "out";
  REQUIRE(run_ilgap(sweep(config, out)).exit_code == 0);
  const std::string trials = slurp(out / "trials.csv");
  fs::remove(out / "sweep.json");
  expect_refusal(run_ilgap(sweep(other, out, "--resume")),
                 {(out / "sweep.json").string(), "missing", "seed"});
  expect_refusal(run_ilgap(sweep(config, out, "--resume")), {"missing"});
  CHECK(slurp(out / "trials.csv") == trials);
}

TEST_CASE("duplicate grid values, estimators and JSON keys are configuration errors",
          "[hostile][config]") {
  TempDir dir("duplicates");
  const std::string grid = R"("grids": [{"instance": "bc-lower-bound", "horizons": [12], )";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {R"({"name": "d", "seed": 1, "trials": 2, "estimators": ["bc"], )" + grid +
           R"("n": [100, 100]}]})",
       {"grids[0].n[1]", "repeats grids[0].n[0]"}},
      {R"({"name": "d", "seed": 1, "trials": 2, "estimators": ["bc", "mm", "bc"], )" + grid +
           R"("n": [100]}]})",
       {"estimators[2]", "repeats estimators[0]"}},
      {R"({"name": "d", "seed": 1, "seed": 2, "trials": 2, "estimators": ["bc"], )" + grid +
           R"("n": [100]}]})",
       {"names the key \"seed\" twice"}},
      {R"({"name": "d", "seed": 1, "trials": 2, "estimators": ["bc"], )" + grid +
           R"("n": [100], "n": [200]}]})",
       {"the object at \"/grids/0\" names the key \"n\" twice"}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    INFO(cases[k].first);
    const auto config = dir / fmt::format("c{}.json", k), out = dir / fmt::format("out{}", k);
    write_text(config, cases[k].first);
    expect_refusal(run_ilgap("sweep " + quoted(config) + " -q --out " + quoted(out)),
                   cases[k].second);
    CHECK_FALSE(fs::exists(out));
  }
  // Every JSON input: an instance too.
  const auto instance = dir / "instance.json";
  REQUIRE(run_ilgap("instance mm-lower-bound -H 4 --out " + quoted(instance)).exit_code == 0);
  std::string text = slurp(instance);
  text.insert(text.find('{') + 1, R"("horizon": 5, )");
  write_text(instance, text);
  expect_refusal(run_ilgap("sample --instance " + quoted(instance) + " --n 3 --out " +
                           quoted(dir / "data.csv")),
                 {"names the key \"horizon\" twice"});
  CHECK_FALSE(fs::exists(dir / "data.csv"));
}

TEST_CASE("sizes beyond memory are refused with their estimate, before any output",
          "[hostile][sizes]") {
  TempDir dir("sizes");
  const auto instance = dir / "mm.json", data = dir / "mm.csv";
  REQUIRE(run_ilgap("instance mm-lower-bound -H 10 --out " + quoted(instance)).exit_code == 0);
  REQUIRE(run_ilgap("sample --instance " + quoted(instance) + " --n 20 --out " + quoted(data))
              .exit_code == 0);
  const auto config = dir / "config.json";
  write_config(config, 2);
  const auto linear = dir / "linear.json";
  write_text(linear, R"({"name": "long", "seed": 5, "trials": 1,
    "instance": {"family": "sphere", "states": 300, "dynamics": "absorbing", "expert": "per-step"},
    "grids": [{"dimensions": [2], "horizons": [2000000000], "n": [64]}]})");
  const auto out = dir / "out";
  struct Case {
    std::string arguments;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"sample --instance " + quoted(instance) + " --n 2000000000 --out " + quoted(out),
       {"N = 2000000000 trajectories x H = 10 steps needs 149 GiB", "8 GiB limit"}},
      {"solve --instance " + quoted(instance) + " --data " + quoted(data) + " --replay 2000000000",
       {"rollouts = 2000000000 trajectories x H = 10 steps needs 149 GiB"}},
      {"instance random -S 100000 -A 1000 -H 10 --out " + quoted(out),
       {"9 x 100000 x 1000 x 100000 transition entries needs", "GiB"}},
      {sweep(config, out, "--trials 2000000000"), {"result rows", "GiB", "8 GiB limit"}},
      {"linear sweep " + quoted(linear) + " -q --out " + quoted(out),
       {"horizon x states x (2 + dimension) = 2000000000 x 300 x 4", "GiB"}},
      {"search two-state --n 100000 -H 100000 --evaluations 1 -q --out " + quoted(out),
       {"trajectories x H = 100000 steps needs", "GiB"}},
  };
  for (const Case& c : cases) {
    INFO(c.arguments);
    // Under a time limit: before the checks, some of these ran until memory ran out.
    expect_refusal(run_ilgap(c.arguments), c.expected);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("meaningless option values are refused, each naming its valid range",
          "[hostile][options]") {
  TempDir dir("options");
  const auto instance = dir / "mm.json";
  REQUIRE(run_ilgap("instance mm-lower-bound -H 6 --out " + quoted(instance)).exit_code == 0);
  const auto out = dir / "out";
  const std::string sample =
      "sample --instance " + quoted(instance) + " --n 5 --out " + quoted(out);
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases = {
      {sample + " --seed -1",
       "--seed: '-1' is not a seed, an integer in [0, 18446744073709551615]"},
      {sample + " --seed 18446744073709551616", "is not a seed"},
      {"sweep quick -q --threads 1000000 --out " + quoted(out),
       "--threads: '1000000' is not an "
       "integer in [1, 1024]"},
      {"bounds rates -S 2 -H 1.5 --n 10", "--horizon: '1.5' is not an integer in [1, "},
      {"bounds rates -S 2 -H 10 --n inf", "--n: 'inf' is not an integer in [1, "},
      {"bounds rates -S 2 -H 10 --n 10 --delta nan", "--delta: 'nan' is not a finite number"},
      {"bounds l1-error -S 3 --n 2.5", "--n: '2.5' is not an integer"},
      {"instance random -S -4 --out " + quoted(out), "--states: '-4' is not an integer in [0, "},
      {"walker eval --episodes -1", "--episodes: -1 must be positive"},
      {"walker eval --episodes 0", "--episodes: 0 must be positive"},
      {"walker train-expert --shift nan --out " + quoted(out), "--shift: 'nan' is not a finite"},
      {"walker experiment quick --ns 4,4 --no-plot --out " + quoted(out),
       "--ns: [1]: 4 repeats [0]"},
  };
  for (const Case& c : cases) {
    INFO(c.arguments);
    const auto run = run_ilgap(c.arguments);
    expect_refusal(run, {c.expected});
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("a gnuplot that never exits is stopped at the time limit: exit 4", "[hostile][plots]") {
  TempDir dir("gnuplot-hang");
  const auto config = dir / "config.json";
  write_config(config, 2);
  REQUIRE(run_ilgap(sweep(config, dir / "results")).exit_code == 0);
  const auto hang = dir / "gnuplot";
  write_text(hang, "#!/bin/sh\nexec sleep 600\n");
  fs::permissions(hang, fs::perms::owner_all);
  ::setenv("ILGAP_GNUPLOT", hang.c_str(), 1);
  ::setenv("ILGAP_GNUPLOT_TIMEOUT", "1", 1);
  const pid_t pid = spawn_ilgap(
      {"plot", (dir / "results").string(), "--out", (dir / "figures").string()}, dir / "err");
  ::unsetenv("ILGAP_GNUPLOT");
  ::unsetenv("ILGAP_GNUPLOT_TIMEOUT");
  REQUIRE(pid > 0);
  // Without the limit the plot would wait for ever: give it 30 s.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      FAIL("ilgap plot still waiting for gnuplot after 30 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string err = slurp(dir / "err");
  INFO(err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 4);
  CHECK_THAT(err, Contains("within the time limit of 1 s"));
}

TEST_CASE("SIGINT at seeded random moments, then --resume: the uninterrupted trials.csv",
          "[hostile][signals]") {
  TempDir dir("sigint-random");
  const auto config = dir / "config.json";
  write_config(config, 100);
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap(sweep(config, dir / "full")).exit_code == 0);
  const double full_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string full = slurp(dir / "full" / "trials.csv");
  // A run with nothing left to do: start-up, recovery and summaries.
  const auto idle_started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap(sweep(config, dir / "full", "--resume")).exit_code == 0);
  const double idle_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_started).count();
  // Delays from a fixed seed, scaled to this build's speed: each run lives
  // for half its start-up plus up to a tenth of a full run, so the signals
  // land in the start-up, between trials and in the summaries.
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> delay(0.5 * idle_seconds,
                                               0.5 * idle_seconds + full_seconds / 10);
  const auto out = dir / "interrupted";
  int interrupted = 0;
  for (int k = 0; k < 10; ++k) {
    const double seconds = delay(rng);
    INFO("SIGINT " << k << " after " << seconds << " s");
    const pid_t pid = spawn_ilgap({"sweep", config.string(), "-q", "--resume", "--threads",
                                   k % 2 ? "1" : "2", "--out", out.string()},
                                  dir / "err");
    REQUIRE(pid > 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    ::kill(pid, SIGINT);
    const int code = wait_exit(pid);
    INFO(slurp(dir / "err"));
    // 130: stopped between trials; 0: finished before the signal; killed by
    // it: it came before ilgap's handler was installed, and nothing was written.
    CHECK((code == 130 || code == 0 || code == -SIGINT));
    interrupted += code == 130;
    if (fs::exists(out / "trials.csv")) {
      const std::string part = slurp(out / "trials.csv");
      CHECK(full.compare(0, part.size(), part) == 0);  // a prefix, always
    }
  }
  CHECK(interrupted >= 3);
  REQUIRE(run_ilgap(sweep(config, out, "--resume")).exit_code == 0);
  CHECK(slurp(out / "trials.csv") == full);
  CHECK(slurp(out / "summary.json") == slurp(dir / "full" / "summary.json"));
}

TEST_CASE("SIGINT stops a walker experiment between trials, --resume completes it",
          "[hostile][signals][walkers]") {
  TempDir dir("sigint-walker");
  const auto quick = [](const fs::path& out, const std::string& flag) {
    return walker_words({"quick", "--seeds", "3", "--ns", "4,6", "--threads", "2"}, out, flag);
  };
  const auto shell = [&](const fs::path& out, const std::string& flag) {
    return shell_text(quick(out, flag));
  };
  REQUIRE(run_ilgap(shell(dir / "full", "")).exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  const auto out = dir / "out";
  const pid_t pid = spawn_ilgap(quick(out, ""), dir / "err");
  REQUIRE(pid > 0);
  wait_for_lines(out / "trials.csv", 2);
  REQUIRE(::kill(pid, SIGINT) == 0);
  INFO(slurp(dir / "err"));
  CHECK(wait_exit(pid) == 130);
  const std::string part = slurp(out / "trials.csv");
  CHECK(part.size() < full.size());
  CHECK(full.compare(0, part.size(), part) == 0);
  REQUIRE(run_ilgap(shell(out, "--resume")).exit_code == 0);
  CHECK(slurp(out / "trials.csv") == full);
  CHECK(slurp(out / "curves.csv") == slurp(dir / "full" / "curves.csv"));
}

TEST_CASE("a walker trial killed between its games resumes at its next game, to the same files",
          "[hostile][signals][walkers]") {
  TempDir dir("kill-within-trial");
  // One trial of three games of about a second each.
  const auto run = [](const fs::path& out, const std::string& flag) {
    return walker_words({"scratch-quick", "--seeds", "1", "--rounds", "40"}, out, flag);
  };
  const auto shell = [&](const fs::path& out, const std::string& flag) {
    return shell_text(run(out, flag));
  };
  REQUIRE(run_ilgap(shell(dir / "full", "")).exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "full" / "games"));  // a finished run keeps no game
  const auto out = dir / "out";
  const pid_t pid = spawn_ilgap(run(out, ""), dir / "err");
  REQUIRE(pid > 0);
  const fs::path kept = out / "games" / "hopper-standard-n4-seed0" / "mm.json";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (!fs::exists(kept) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(::kill(pid, SIGKILL) == 0);
  CHECK(wait_exit(pid) == -SIGKILL);
  REQUIRE(fs::exists(kept));
  CHECK(line_count(out / "trials.csv") == 1);  // the trial had not finished
  REQUIRE(run_ilgap(shell(out, "--resume")).exit_code == 0);
  CHECK(slurp(out / "trials.csv") == slurp(dir / "full" / "trials.csv"));
  CHECK(slurp(out / "curves.csv") == slurp(dir / "full" / "curves.csv"));
  CHECK_FALSE(fs::exists(out / "games"));
}

TEST_CASE("a diverging MuJoCo simulation ends its episode as a failure and writes no log",
          "[hostile][walkers][mujoco]") {
  using namespace ilgap::walkers;
  TempDir dir("mujoco-diverge");
  const auto previous = fs::current_path();
  fs::current_path(dir.path());
  const WalkerModel model(Task::hopper);
  WalkerEnv env(model, EnvOptions{});
  ilgap::Rng rng(1);
  env.reset(rng);
  const std::vector<double> qpos(env.qpos().begin(), env.qpos().end());
  std::vector<double> qvel(env.qvel().size(), 1e300);  // blows up in the first step
  env.set_state(qpos, qvel);
  const StepResult result = env.step(Eigen::VectorXd::Zero(3), rng);
  fs::current_path(previous);
  CHECK(result.diverged);
  CHECK(result.terminated);
  CHECK(result.reward == 0.0);
  CHECK_FALSE(fs::exists(dir / "MUJOCO_LOG.TXT"));
}
