// Sweeps beyond one process: shards (--shard i/K) merged by `ilgap merge`, and
// the ranks of an MPI job, give the single-process trials.csv byte for byte
// (tabular, linear and walker sweeps), also after a shard or rank is killed
// and resumed; merge refuses shards that do not make up one sweep; the
// partition is deterministic and balanced.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/sweep_partition.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

namespace {

namespace fs = std::filesystem;

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

bool is_prefix(const std::string& prefix, const std::string& full) {
  return prefix.size() <= full.size() && full.compare(0, prefix.size(), prefix) == 0;
}

// A shard takes about a second on one thread in Release: long enough to be killed mid-run.
void write_kill_config(const fs::path& path) {
  const nlohmann::json config = {
      {"name", "shard-kill-test"},
      {"seed", 13},
      {"trials", 200},
      {"estimators", {"bc", "mm", "re"}},
      {"grids",
       {{{"instance", "bc-lower-bound"}, {"horizons", {10, 30}}, {"n", {50, 400}}},
        {{"instance", "mm-lower-bound"}, {"horizons", {8}}, {"n", {25, 400}}}}}};
  std::ofstream(path) << config.dump(2);
}

ilgap::SweepConfig preset(const std::string& name) {
  return ilgap::load_sweep_config(name, fs::path(ILGAP_SOURCE_DIR) / "benches" / "sweeps");
}

std::string shard_arguments(const std::string& config, int index, int count, const fs::path& out) {
  return fmt::format("sweep {} -q --threads 1 --shard {}/{} --out {}", config, index, count,
                     quoted(out));
}

}  // namespace

TEST_CASE("three shards merged give the single-process trials.csv and summaries",
          "[sweep][shards]") {
  TempDir dir("shards");
  REQUIRE(run_ilgap("sweep quick -q --threads 2 --out " + quoted(dir / "whole")).exit_code == 0);
  std::string shards;
  std::size_t shard_rows = 0;
  for (int k = 0; k < 3; ++k) {
    const auto shard = dir / fmt::format("s{}", k);
    REQUIRE(run_ilgap(shard_arguments("quick", k, 3, shard)).exit_code == 0);
    CHECK_FALSE(fs::exists(shard / "summary.json"));
    const auto report = nlohmann::json::parse(slurp(shard / "shard.json"));
    CHECK(report["shard"]["index"] == k);
    CHECK(report["busy_seconds"].get<double>() > 0.0);
    // One thread: its CPU time in trials cannot exceed the wall time spent in them.
    CHECK(report["cpu_seconds"].get<double>() > 0.0);
    CHECK(report["cpu_seconds"].get<double>() <= report["busy_seconds"].get<double>() + 1e-3);
    const auto rows = count_lines(slurp(shard / "trials.csv")) - 1;
    CHECK(rows > 0);
    shard_rows += rows;
    shards = quoted(shard) + " " + shards;  // any order
  }
  const auto merged = run_ilgap("merge " + shards + "--out " + quoted(dir / "merged"));
  REQUIRE(merged.exit_code == 0);
  CHECK_THAT(merged.err, Contains("imbalance"));
  const std::string whole = slurp(dir / "whole" / "trials.csv");
  CHECK(count_lines(whole) == shard_rows + 1);  // disjoint: no trial twice
  CHECK(slurp(dir / "merged" / "trials.csv") == whole);
  for (const char* file : {"failures.csv", "summary.json", "summary.md", "sweep.json"}) {
    INFO(file);
    CHECK(slurp(dir / "merged" / file) == slurp(dir / "whole" / file));
  }
  CHECK(count_lines(slurp(dir / "merged" / "timings.csv")) == count_lines(whole));
  CHECK(merged.out == slurp(dir / "whole" / "summary.md"));
}

TEST_CASE("a shard killed with SIGKILL and resumed merges to the single-process file",
          "[sweep][shards][crash]") {
  TempDir dir("shardkill");
  const auto config = dir / "config.json";
  write_kill_config(config);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "whole"))
              .exit_code == 0);
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap(shard_arguments(quoted(config), 1, 2, dir / "clean")).exit_code == 0);
  const double shard_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string clean = slurp(dir / "clean" / "trials.csv");
  REQUIRE(run_ilgap(shard_arguments(quoted(config), 0, 2, dir / "s0")).exit_code == 0);
  // Kill points scaled to this build's speed, within the shard's run.
  const auto killed = dir / "s1";
  bool mid_run = false;
  for (const double fraction : {0.15, 0.3, 0.5, 0.7, 0.85}) {
    ilgap::test::run_ilgap_killed_after(
        fraction * shard_seconds, shard_arguments(quoted(config), 1, 2, killed) + " --resume");
    if (!fs::exists(killed / "trials.csv")) continue;
    const std::string partial = slurp(killed / "trials.csv");
    CHECK(is_prefix(partial, clean));
    if (partial.size() > clean.find('\n') + 1 && partial.size() < clean.size()) mid_run = true;
    if (mid_run) break;
  }
  CHECK(mid_run);
  const auto early = run_ilgap("merge " + quoted(dir / "s0") + " " + quoted(killed) + " --out " +
                               quoted(dir / "early"));
  CHECK(early.exit_code == 2);
  CHECK_THAT(early.err, Contains("--shard 1/2 --resume"));
  CHECK_FALSE(fs::exists(dir / "early" / "trials.csv"));
  const auto resumed = run_ilgap(shard_arguments(quoted(config), 1, 2, killed) + " --resume");
  REQUIRE(resumed.exit_code == 0);
  CHECK(slurp(killed / "trials.csv") == clean);
  REQUIRE(run_ilgap("merge " + quoted(dir / "s0") + " " + quoted(killed) + " --out " +
                    quoted(dir / "merged"))
              .exit_code == 0);
  CHECK(slurp(dir / "merged" / "trials.csv") == slurp(dir / "whole" / "trials.csv"));
}

TEST_CASE("failed trials of the shards merge into the single-process failures.csv",
          "[sweep][shards][solver]") {
  TempDir dir("shardfault");
  // The test seam of the sweep's failure path: that trial's LPs fail.
  const auto faulty = [&](const std::string& arguments) {
    const std::string command =
        fmt::format("ILGAP_TEST_SOLVER_FAULT=16:100:2 {} {} >/dev/null 2>{}", ILGAP_BINARY,
                    arguments, quoted(dir / "err"));
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  REQUIRE(faulty("sweep quick -q --out " + quoted(dir / "whole")) == 3);
  int failed_shards = 0;
  for (int k = 0; k < 2; ++k) {
    const int code = faulty(shard_arguments("quick", k, 2, dir / fmt::format("s{}", k)));
    CHECK((code == 0 || code == 3));
    failed_shards += code == 3;
  }
  CHECK(failed_shards == 1);
  CHECK(faulty("merge " + quoted(dir / "s0") + " " + quoted(dir / "s1") + " --out " +
               quoted(dir / "merged")) == 3);
  CHECK_THAT(slurp(dir / "err"), Contains("1 of 60 trials failed"));
  const std::string failures = slurp(dir / "whole" / "failures.csv");
  CHECK(count_lines(failures) == 2);
  for (const char* file : {"trials.csv", "failures.csv", "summary.json"}) {
    INFO(file);
    CHECK(slurp(dir / "merged" / file) == slurp(dir / "whole" / file));
  }
  // LP times differ from run to run; which rows they time does not.
  const auto timed_rows = [](const std::string& timings) {
    std::string keys;
    for (std::size_t begin = 0, end; (end = timings.find('\n', begin)) != std::string::npos;
         begin = end + 1)
      keys += timings.substr(begin, timings.rfind(',', end) - begin) + "\n";
    return keys;
  };
  CHECK(timed_rows(slurp(dir / "merged" / "timings.csv")) ==
        timed_rows(slurp(dir / "whole" / "timings.csv")));
}

TEST_CASE("merge refuses incomplete, overlapping and mismatched shards", "[sweep][shards]") {
  TempDir dir("mergebad");
  for (int k = 0; k < 2; ++k)
    REQUIRE(run_ilgap(shard_arguments("quick", k, 2, dir / fmt::format("s{}", k))).exit_code == 0);
  REQUIRE(run_ilgap(shard_arguments("quick --seeds 3", 1, 2, dir / "other")).exit_code == 0);
  REQUIRE(run_ilgap(shard_arguments("quick", 1, 3, dir / "third")).exit_code == 0);
  REQUIRE(run_ilgap("sweep quick -q --out " + quoted(dir / "whole")).exit_code == 0);
  // A shard cut inside a trial, as a killed one is left.
  fs::copy(dir / "s1", dir / "cut");
  const std::string full = slurp(dir / "s1" / "trials.csv");
  std::ofstream(dir / "cut" / "trials.csv", std::ios::binary)
      << full.substr(0, full.size() / 2 + 7);
  const std::string s0 = quoted(dir / "s0"), s1 = quoted(dir / "s1");

  struct Case {
    std::string shards, expected;
  };
  const std::vector<Case> cases = {
      {s0 + " " + quoted(dir / "cut"), "holds"},         // incomplete
      {s0, "shard 1/2 ("},                               // a shard missing
      {s0 + " " + s0 + " " + s1, "are both shard 0/2"},  // overlapping
      {s0 + " " + quoted(dir / "other"), "different sweep configuration"},
      {s0 + " " + quoted(dir / "third"), "different partitions"},
      {s0 + " " + quoted(dir / "whole"), "not a shard"},
      {s0 + " " + quoted(dir / "nowhere"), "missing; not a sweep directory"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    INFO(cases[k].shards);
    const auto out = dir / fmt::format("out{}", k);
    const auto run = run_ilgap("merge " + cases[k].shards + " --out " + quoted(out));
    CHECK(run.exit_code == 2);
    CHECK(count_lines(run.err) == 1);
    CHECK_THAT(run.err, Contains(cases[k].expected));
    CHECK_FALSE(fs::exists(out / "trials.csv"));
  }
  // The incomplete shard's message names the first missing trial.
  const auto cut =
      run_ilgap("merge " + s0 + " " + quoted(dir / "cut") + " --out " + quoted(dir / "o"));
  CHECK_THAT(cut.err, Contains("trials missing"));
  CHECK_THAT(cut.err, Contains(", trial "));
  // --out may not be a shard: merging would overwrite it.
  const auto onto = run_ilgap("merge " + s0 + " " + s1 + " --out " + s1);
  CHECK(onto.exit_code == 2);
  CHECK(slurp(dir / "s1" / "trials.csv") == full);
  // A shard refuses to be resumed as another shard or as the whole sweep.
  const auto other_shard = run_ilgap(shard_arguments("quick", 0, 2, dir / "s1") + " --resume");
  CHECK(other_shard.exit_code == 2);
  CHECK_THAT(other_shard.err, Contains("holds shard 1/2 of this configuration, not shard 0/2"));
  const auto as_whole = run_ilgap("sweep quick -q --resume --out " + s1);
  CHECK(as_whole.exit_code == 2);
  CHECK_THAT(as_whole.err, Contains("not the whole sweep"));
  for (const char* bad : {"2/2", "1", "-1/2", "a/b", "0/0"}) {
    INFO(bad);
    const auto run =
        run_ilgap(fmt::format("sweep quick -q --shard {} --out {}", bad, quoted(dir / "badshard")));
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Contains("--shard"));
  }
}

TEST_CASE("the partition is deterministic, complete and balanced by predicted cost",
          "[sweep][shards]") {
  const auto paper = preset("paper");
  const auto cells = ilgap::sweep_cells(paper);
  // Trials differ in cost by orders of magnitude across the paper's cells.
  std::vector<std::uint64_t> cost;
  for (const auto& cell : cells) {
    const auto& grid = paper.grids[static_cast<std::size_t>(cell.grid)];
    const auto spec = ilgap::make_instance(grid.instance, cell.parameters);
    cost.push_back(ilgap::predicted_trial_cost(paper, spec.states, spec.actions, spec.horizon,
                                               cell.parameters.n));
  }
  CHECK(*std::max_element(cost.begin(), cost.end()) >
        20 * *std::min_element(cost.begin(), cost.end()));
  // More steps or a longer horizon never cost less.
  CHECK(ilgap::predicted_trial_cost(paper, 6, 2, 80, 100) >
        ilgap::predicted_trial_cost(paper, 6, 2, 40, 100));
  CHECK(ilgap::predicted_trial_cost(paper, 6, 2, 40, 800) >
        ilgap::predicted_trial_cost(paper, 6, 2, 40, 100));

  for (const int shards : {1, 2, 3, 7}) {
    INFO(shards << " shards");
    const auto partition = ilgap::partition_sweep(paper, shards);
    REQUIRE(partition.owner.size() == cells.size() * static_cast<std::size_t>(paper.trials));
    CHECK(partition.owner == ilgap::partition_sweep(paper, shards).owner);
    REQUIRE(std::all_of(partition.owner.begin(), partition.owner.end(),
                        [&](int owner) { return owner >= 0 && owner < shards; }));
    std::vector<std::uint64_t> load(static_cast<std::size_t>(shards), 0);
    for (std::size_t task = 0; task < partition.owner.size(); ++task)
      load[static_cast<std::size_t>(partition.owner[task])] +=
          cost[task / static_cast<std::size_t>(paper.trials)];
    CHECK(load == partition.load);
    // LPT ends within the cheapest trial's cost of perfect balance here.
    const auto [least, most] = std::minmax_element(load.begin(), load.end());
    CHECK(*most - *least <= *std::min_element(cost.begin(), cost.end()));
    CHECK(partition.predicted_imbalance() < 1e-3);
  }
  // Few trials and many shards: still every task placed, imbalance reported.
  const auto quick = preset("quick");
  const auto sparse = ilgap::partition_sweep(quick, 50);
  CHECK(sparse.owner.size() == ilgap::sweep_cells(quick).size() * 6);
  CHECK(sparse.predicted_imbalance() > 0.0);

  CHECK(ilgap::parse_shard("3/4", "--shard") == ilgap::Shard{3, 4});
  CHECK_THROWS_AS(ilgap::parse_shard("4/4", "--shard"), ilgap::InputError);
  CHECK(ilgap::shard_directory_name({1, 2}) == "shard-1-of-2");
}

TEST_CASE("the SLURM job-array script runs shards and merges them as one process would",
          "[sweep][shards]") {
  TempDir dir("slurm");
  REQUIRE(run_ilgap("sweep quick -q --out " + quoted(dir / "whole")).exit_code == 0);
  const std::string script =
      quoted(fs::path(ILGAP_SOURCE_DIR) / "benches" / "sweeps" / "slurm-array.sh");
  const std::string env = fmt::format("ILGAP={} ", ILGAP_BINARY);
  const auto out = dir / "array";
  for (int task = 0; task < 2; ++task) {
    const std::string command = fmt::format(
        "SLURM_ARRAY_TASK_ID={} {}bash {} quick {} 2 2>/dev/null", task, env, script, quoted(out));
    REQUIRE(std::system(command.c_str()) == 0);
  }
  CHECK(fs::exists(out / "shards" / "shard-1-of-2" / "shard.json"));
  const std::string merge = fmt::format(
      "ILGAP_SLURM_STEP=merge {}bash {} quick {} 2 >/dev/null 2>&1", env, script, quoted(out));
  REQUIRE(std::system(merge.c_str()) == 0);
  CHECK(slurp(out / "trials.csv") == slurp(dir / "whole" / "trials.csv"));
  // Submission: a stand-in sbatch records what would be queued.
  fs::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "sbatch")
      << "#!/bin/sh\necho \"$@\" >>" << quoted(dir / "sbatch.log") << "\necho 4242\n";
  fs::permissions(dir / "bin" / "sbatch", fs::perms::owner_all);
  const std::string submit = fmt::format("PATH={}:$PATH bash {} quick {} 3 --seeds 2 >/dev/null",
                                         quoted(dir / "bin"), script, quoted(dir / "queued"));
  REQUIRE(std::system(submit.c_str()) == 0);
  const std::string log = slurp(dir / "sbatch.log");
  CHECK(count_lines(log) == 2);
  CHECK_THAT(log, Contains("--array=0-2"));
  CHECK_THAT(log, Contains("quick " + (dir / "queued").string() + " 3 --seeds 2"));
  CHECK_THAT(log, Contains("--dependency=afterok:4242"));
  CHECK_THAT(log, Contains("ILGAP_SLURM_STEP=merge"));
}


namespace {

// The row keys of a timings.csv (its lines without the times, which differ
// from run to run): `keys` leading fields per line.
std::string timing_keys(const std::string& timings, int keys) {
  std::string out;
  for (std::size_t begin = 0, end; (end = timings.find('\n', begin)) != std::string::npos;
       begin = end + 1) {
    std::size_t cut = begin;
    for (int k = 0; k < keys; ++k) cut = timings.find(',', cut) + 1;
    out += timings.substr(begin, cut - begin) + "\n";
  }
  return out;
}

// A shard directory's copy cut inside its trials.csv, as a killed run leaves it.
void cut_copy(const fs::path& from, const fs::path& to) {
  fs::copy(from, to);
  const std::string full = slurp(from / "trials.csv");
  std::ofstream(to / "trials.csv", std::ios::binary) << full.substr(0, full.size() / 2 + 7);
}

// Runs `command` (with its own --out) as shards 0..K-1 into dir/sK.
void run_shards(const fs::path& dir, const std::string& command, int count) {
  for (int k = 0; k < count; ++k) {
    INFO(command << " shard " << k);
    REQUIRE(run_ilgap(fmt::format("{} --shard {}/{} --out {}", command, k, count,
                                  quoted(dir / fmt::format("s{}", k))))
                .exit_code == 0);
  }
}

// A one-line refusal (exit 2) naming `expected`, with nothing written.
void check_refused(const std::string& shards, const fs::path& out, const std::string& expected) {
  INFO(shards);
  const auto run = run_ilgap("merge " + shards + " --out " + quoted(out));
  CHECK(run.exit_code == 2);
  CHECK(count_lines(run.err) == 1);
  CHECK_THAT(run.err, Contains(expected));
  CHECK_FALSE(fs::exists(out / "trials.csv"));
}

const std::string kLinearBase = "linear sweep linear-quick -q --threads 1",
                  kLinearQuick = kLinearBase + " --trials 2";

}  // namespace

TEST_CASE("linear shards merged give the single-process files, and merge refuses a mix of shards",
          "[linear][shards]") {
  TempDir dir("linearshards");
  REQUIRE(run_ilgap(kLinearQuick + " --out " + quoted(dir / "whole")).exit_code == 0);
  run_shards(dir.path(), kLinearQuick, 3);
  const std::string whole = slurp(dir / "whole" / "trials.csv");
  std::size_t shard_rows = 0;
  for (int k = 0; k < 3; ++k) {
    const auto shard = dir / fmt::format("s{}", k);
    CHECK_FALSE(fs::exists(shard / "summary.json"));
    const auto stamp = nlohmann::json::parse(slurp(shard / "sweep.json"));
    CHECK(stamp["kind"] == "linear");
    CHECK(stamp["shard"]["index"] == k);
    CHECK(nlohmann::json::parse(slurp(shard / "shard.json"))["trials"] ==
          count_lines(slurp(shard / "trials.csv")) - 1);
    shard_rows += count_lines(slurp(shard / "trials.csv")) - 1;
  }
  CHECK(count_lines(whole) == shard_rows + 1);  // disjoint: no trial twice
  // A whole run's stamp has no shard fields.
  CHECK_FALSE(nlohmann::json::parse(slurp(dir / "whole" / "sweep.json")).contains("kind"));
  const std::string s0 = quoted(dir / "s0"), s1 = quoted(dir / "s1"), s2 = quoted(dir / "s2");
  const auto merged = run_ilgap("merge " + s2 + " " + s0 + " " + s1 + " --out " +
                                quoted(dir / "merged"));
  REQUIRE(merged.exit_code == 0);
  CHECK_THAT(merged.err, Contains("imbalance"));
  for (const char* file : {"trials.csv", "trials.digest", "summary.json", "summary.md",
                           "sweep.json"}) {
    INFO(file);
    CHECK(slurp(dir / "merged" / file) == slurp(dir / "whole" / file));
  }
  CHECK(timing_keys(slurp(dir / "merged" / "timings.csv"), 4) ==
        timing_keys(slurp(dir / "whole" / "timings.csv"), 4));
  CHECK(merged.out == slurp(dir / "whole" / "summary.md"));

  // A shard cut mid-run: the merge names it, --resume completes it.
  cut_copy(dir / "s1", dir / "cut");
  check_refused(s0 + " " + quoted(dir / "cut") + " " + s2, dir / "o1",
                "--shard 1/3 --resume --out");
  check_refused(s0 + " " + s2, dir / "o2", "shard 1/3 (");
  check_refused(s0 + " " + s0 + " " + s1 + " " + s2, dir / "o3", "are both shard 0/3");
  REQUIRE(run_ilgap(kLinearBase + " --trials 3 --shard 1/3 --out " + quoted(dir / "other"))
              .exit_code == 0);
  check_refused(s0 + " " + quoted(dir / "other") + " " + s2, dir / "o4",
                "different sweep configuration");
  REQUIRE(run_ilgap(shard_arguments("quick", 1, 3, dir / "tabular")).exit_code == 0);
  check_refused(s0 + " " + quoted(dir / "tabular") + " " + s2, dir / "o5", "different kinds");
  const auto resumed =
      run_ilgap(kLinearQuick + " --shard 1/3 --resume --out " + quoted(dir / "cut"));
  REQUIRE(resumed.exit_code == 0);
  CHECK(slurp(dir / "cut" / "trials.csv") == slurp(dir / "s1" / "trials.csv"));
  REQUIRE(run_ilgap("merge " + s0 + " " + quoted(dir / "cut") + " " + s2 + " --out " +
                    quoted(dir / "again"))
              .exit_code == 0);
  CHECK(slurp(dir / "again" / "trials.csv") == whole);
  // A shard refuses to be resumed as another shard.
  const auto other_shard =
      run_ilgap(kLinearQuick + " --shard 0/3 --resume --out " + quoted(dir / "s1"));
  CHECK(other_shard.exit_code == 2);
  CHECK_THAT(other_shard.err, Contains("holds shard 1/3"));
}

namespace {

// The walker grid's quick preset with 3 seeds x 2 N (6 trials, a second or two).
const std::string kWalkerQuick =
    "walker experiment quick --seeds 3 --ns 4,6 --no-plot --quiet --threads 1";

}  // namespace

TEST_CASE("walker grid shards merged give the single-process trials, curves and summary",
          "[walkers][shards][mujoco]") {
  TempDir dir("walkershards");
  REQUIRE(run_ilgap(kWalkerQuick + " --out " + quoted(dir / "whole")).exit_code == 0);
  run_shards(dir.path(), kWalkerQuick, 3);
  for (int k = 0; k < 3; ++k) {
    const auto shard = dir / fmt::format("s{}", k);
    CHECK_FALSE(fs::exists(shard / "summary.json"));
    CHECK(count_lines(slurp(shard / "trials.csv")) == 1 + 2);  // 6 trials, 2 per shard
    const auto stamp = nlohmann::json::parse(slurp(shard / "sweep.json"));
    CHECK(stamp["kind"] == "walker");
    CHECK(stamp["setup"]["preset"] == "quick");
    CHECK(stamp["setup"]["overrides"]["seeds"] == 3);
  }
  const std::string s0 = quoted(dir / "s0"), s1 = quoted(dir / "s1"), s2 = quoted(dir / "s2");
  const auto merged = run_ilgap("merge --threads 2 " + s1 + " " + s2 + " " + s0 + " --out " +
                                quoted(dir / "merged"));
  REQUIRE(merged.exit_code == 0);
  CHECK_THAT(merged.err, Contains("6 trials from 3 shards"));
  for (const char* file :
       {"trials.csv", "trials.digest", "curves.csv", "summary.json", "sweep.json"}) {
    INFO(file);
    CHECK(slurp(dir / "merged" / file) == slurp(dir / "whole" / file));
  }
  // Wall times differ from run to run; the trials they time do not.
  CHECK(timing_keys(slurp(dir / "merged" / "timings.csv"), 4) ==
        timing_keys(slurp(dir / "whole" / "timings.csv"), 4));

  cut_copy(dir / "s2", dir / "cut");
  check_refused(s0 + " " + s1 + " " + quoted(dir / "cut"), dir / "o1",
                "`ilgap walker experiment ... --shard 2/3 --resume --out");
  check_refused(s0 + " " + s1, dir / "o2", "shard 2/3 (2 trials, the first (env,variant,n,seed)");
  check_refused(s0 + " " + s1 + " " + s1 + " " + s2, dir / "o3", "are both shard 1/3");
  REQUIRE(run_ilgap(fmt::format("walker experiment quick --seeds 2 --ns 4,6 --no-plot --quiet "
                                "--shard 2/3 --out {}",
                                quoted(dir / "other")))
              .exit_code == 0);
  check_refused(s0 + " " + s1 + " " + quoted(dir / "other"), dir / "o4",
                "different sweep configuration");
  // The cut shard, resumed, completes the merge.
  REQUIRE(run_ilgap(kWalkerQuick + " --shard 2/3 --resume --out " + quoted(dir / "cut"))
              .exit_code == 0);
  CHECK(slurp(dir / "cut" / "curves.csv") == slurp(dir / "s2" / "curves.csv"));
  REQUIRE(run_ilgap("merge " + s0 + " " + s1 + " " + quoted(dir / "cut") + " --out " +
                    quoted(dir / "again"))
              .exit_code == 0);
  CHECK(slurp(dir / "again" / "trials.csv") == slurp(dir / "whole" / "trials.csv"));
  CHECK(slurp(dir / "again" / "curves.csv") == slurp(dir / "whole" / "curves.csv"));
}

TEST_CASE("the SLURM job-array script runs a walker grid's shards and merges them",
          "[walkers][shards][mujoco]") {
  TempDir dir("slurmwalker");
  const std::string options = "--seeds 3 --ns 4,6 --no-plot";
  REQUIRE(run_ilgap(kWalkerQuick + " --out " + quoted(dir / "whole")).exit_code == 0);
  const std::string script =
      quoted(fs::path(ILGAP_SOURCE_DIR) / "benches" / "sweeps" / "slurm-array.sh");
  const std::string env = fmt::format("ILGAP={} ", ILGAP_BINARY);
  const auto out = dir / "array";
  for (int task = 0; task < 2; ++task) {
    const std::string command =
        fmt::format("SLURM_ARRAY_TASK_ID={} {}bash {} --walker quick {} 2 {} >/dev/null 2>&1",
                    task, env, script, quoted(out), options);
    REQUIRE(std::system(command.c_str()) == 0);
  }
  const std::string merge = fmt::format(
      "ILGAP_SLURM_STEP=merge {}bash {} --walker quick {} 2 >/dev/null 2>&1", env, script,
      quoted(out));
  REQUIRE(std::system(merge.c_str()) == 0);
  for (const char* file : {"trials.csv", "curves.csv", "summary.json"}) {
    INFO(file);
    CHECK(slurp(out / file) == slurp(dir / "whole" / file));
  }
  // Submission passes the kind on to both jobs.
  fs::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "sbatch")
      << "#!/bin/sh\necho \"$@\" >>" << quoted(dir / "sbatch.log") << "\necho 4242\n";
  fs::permissions(dir / "bin" / "sbatch", fs::perms::owner_all);
  const std::string submit =
      fmt::format("PATH={}:$PATH bash {} --walker quick {} 3 {} >/dev/null", quoted(dir / "bin"),
                  script, quoted(dir / "queued"), options);
  REQUIRE(std::system(submit.c_str()) == 0);
  const std::string log = slurp(dir / "sbatch.log");
  CHECK(count_lines(log) == 2);
  CHECK_THAT(log, Contains("--walker quick " + (dir / "queued").string() + " 3 " + options));
  CHECK_THAT(log, Contains("--walker quick " + (dir / "queued").string() + " 3\n"));
}

#ifdef ILGAP_MPIEXEC
namespace {

// Bounded in time: OpenMPI's mpirun can hang when a rank dies inside
// MPI_Init; then TERM (which mpirun passes on to its ranks), KILL 5 s later.
std::string mpirun(int ranks, const std::string& program) {
  return fmt::format("timeout -k 5 60 {} --allow-run-as-root --oversubscribe -np {} {}",
                     ILGAP_MPIEXEC, ranks, program);
}

}  // namespace

TEST_CASE("mpirun -np 2 gives the single-process trials.csv and summaries", "[sweep][mpi]") {
  TempDir dir("mpi");
  REQUIRE(run_ilgap("sweep quick -q --threads 2 --out " + quoted(dir / "whole")).exit_code == 0);
  const auto out = dir / "ranks";
  const std::string command =
      mpirun(2, fmt::format("{} sweep quick -q --out {}", ILGAP_BINARY, quoted(out))) + " >" +
      quoted(dir / "stdout") + " 2>" + quoted(dir / "stderr");
  REQUIRE(std::system(command.c_str()) == 0);
  for (const char* file :
       {"trials.csv", "failures.csv", "summary.json", "summary.md", "sweep.json"}) {
    INFO(file);
    CHECK(slurp(out / file) == slurp(dir / "whole" / file));
  }
  CHECK(fs::exists(out / "shards" / "shard-0-of-2" / "shard.json"));
  CHECK(fs::exists(out / "shards" / "shard-1-of-2" / "shard.json"));
  // Rank 0 alone prints the summary and the balance.
  CHECK(slurp(dir / "stdout") == slurp(out / "summary.md"));
  const std::string err = slurp(dir / "stderr");
  CHECK_THAT(err, Contains("on 2 ranks"));
  CHECK_THAT(err, Contains("imbalance"));
}

TEST_CASE("an MPI rank killed mid-run and then resumed ends identical", "[sweep][mpi][crash]") {
  TempDir dir("mpikill");
  const auto config = dir / "config.json";
  write_kill_config(config);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "whole"))
              .exit_code == 0);
  const std::string whole = slurp(dir / "whole" / "trials.csv");
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(run_ilgap(shard_arguments(quoted(config), 1, 2, dir / "clean")).exit_code == 0);
  const double shard_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string clean = slurp(dir / "clean" / "trials.csv");
  // MPI's start-up: rank 1 is killed after it, inside its shard.
  const auto mpi_started = std::chrono::steady_clock::now();
  REQUIRE(std::system(
              (mpirun(2, std::string(ILGAP_BINARY) + " --version") + " >/dev/null 2>&1").c_str()) ==
          0);
  const double startup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - mpi_started).count();
  const auto out = dir / "ranks";
  const auto shard1 = out / "shards" / "shard-1-of-2" / "trials.csv";
  const std::string sweep = fmt::format("{} sweep {} -q --threads 1 --resume --out {}",
                                        ILGAP_BINARY, quoted(config), quoted(out));
  // Rank 1 is killed after a share of its shard's time (plus MPI's start-up);
  // mpirun then ends the job.
  bool mid_run = false;
  for (const double fraction : {0.15, 0.3, 0.5, 0.7}) {
    const std::string rank_program = fmt::format(
        "bash -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then exec timeout -s KILL {:.3f} {}; "
        "else exec {}; fi'",
        startup_seconds + fraction * shard_seconds, sweep, sweep);
    const int status = std::system((mpirun(2, rank_program) + " >/dev/null 2>&1").c_str());
    CHECK(status != 0);
    if (!fs::exists(shard1)) continue;
    const std::string partial = slurp(shard1);
    CHECK(is_prefix(partial, clean));
    CHECK_FALSE(fs::exists(out / "trials.csv"));
    if (partial.size() > clean.find('\n') + 1 && partial.size() < clean.size()) mid_run = true;
    if (mid_run) break;
  }
  CHECK(mid_run);
  REQUIRE(std::system((mpirun(2, sweep) + " >/dev/null 2>&1").c_str()) == 0);
  CHECK(slurp(out / "trials.csv") == whole);
  CHECK(slurp(out / "summary.json") == slurp(dir / "whole" / "summary.json"));
}
TEST_CASE("mpirun -np 2 of a linear sweep and a walker grid gives the single-process files",
          "[sweep][mpi][linear][walkers][mujoco]") {
  TempDir dir("mpikinds");
  struct Kind {
    std::string command;
    std::vector<const char*> files;
  };
  const std::vector<Kind> kinds = {
      {kLinearQuick, {"trials.csv", "summary.json", "summary.md", "sweep.json"}},
      {kWalkerQuick, {"trials.csv", "curves.csv", "summary.json", "sweep.json"}}};
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    INFO(kinds[k].command);
    const auto whole = dir / fmt::format("whole{}", k), out = dir / fmt::format("ranks{}", k);
    REQUIRE(run_ilgap(kinds[k].command + " --out " + quoted(whole)).exit_code == 0);
    const std::string command =
        mpirun(2, fmt::format("{} {} --out {}", ILGAP_BINARY, kinds[k].command, quoted(out))) +
        " >/dev/null 2>" + quoted(dir / "stderr");
    REQUIRE(std::system(command.c_str()) == 0);
    for (const char* file : kinds[k].files) {
      INFO(file);
      CHECK(slurp(out / file) == slurp(whole / file));
    }
    CHECK(fs::exists(out / "shards" / "shard-1-of-2" / "shard.json"));
    CHECK_THAT(slurp(dir / "stderr"), Contains("on 2 ranks"));
  }
}
#endif
