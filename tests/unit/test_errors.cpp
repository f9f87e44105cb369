// The bad-input catalogue (docs/errors.md), end to end through the `ilgap`
// binary: every class exits with code 2 and one line "ilgap: error: ..." that
// names the file, the field, the step or entry and the value, and no output
// file is created (a fresh name does not appear) or truncated (an existing one
// keeps its content). Also the other reliability checks at library level: the LP
// certificate on corrupted solutions, and prefix weights at H = 10^5.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/certificate.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/instances.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace ilgap::test;

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

constexpr const char* kKeep = "content that must survive\n";

// H = 4, S = 2, A = 2; the expert plays 0; (0, 0) goes to 0 or 1, (1, 0) to 0.
nlohmann::json tiny_instance() {
  return nlohmann::json::parse(R"({
    "name": "tiny", "horizon": 4, "states": 2, "actions": 2, "initial": [0.5, 0.5],
    "transitions": [[[0, 0, 0, 0.5], [0, 0, 1, 0.5], [0, 1, 1, 1.0], [1, 0, 0, 1.0],
                     [1, 1, 1, 1.0]]],
    "rewards": [[[0, 0, 1.0]]],
    "expert": [[0, 0]]})");
}

// Fits tiny_instance: trajectory 0 visits 0,1,0,0 and trajectory 1 visits 0,0,1,0.
const std::vector<std::string> kDatasetRows = {"trajectory,t,state,action",
                                               "0,0,0,0",
                                               "0,1,1,0",
                                               "0,2,0,0",
                                               "0,3,0,0",
                                               "1,0,0,0",
                                               "1,1,0,0",
                                               "1,2,1,0",
                                               "1,3,0,0"};

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// The error contract: exit code 2, exactly one line on stderr starting with
// "ilgap: error: ", containing every expected fragment, nothing on stdout.
void check_rejected(const Run& run, const std::vector<std::string>& expected) {
  INFO("stderr: " << run.err);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, StartsWith("ilgap: error: "));
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK(run.out.empty());
  for (const auto& fragment : expected) CHECK_THAT(run.err, Contains(fragment));
}

// Any failure's contract: `code`, one line on stderr starting with `prefix`
// and containing every fragment.
void check_failed(const Run& run, int code, const std::string& prefix,
                  const std::vector<std::string>& expected) {
  INFO("stderr: " << run.err);
  CHECK(run.exit_code == code);
  CHECK_THAT(run.err, StartsWith(prefix));
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  for (const auto& fragment : expected) CHECK_THAT(run.err, Contains(fragment));
}

// Runs ilgap after `setup` (shell commands: ulimit, export) in the same bash.
Run run_ilgap_after(const std::string& setup, const std::string& arguments) {
  TempDir scratch("run-after");
  const auto out = scratch / "stdout", err = scratch / "stderr";
  std::string script = setup.empty() ? "" : setup + "; ";
  script += "exec " + std::string(ILGAP_BINARY) + " " + arguments;
  std::string quoted_script = "'";
  for (const char c : script) quoted_script += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted_script += '\'';
  const std::string command = "bash -c " + quoted_script + " >" + quoted(out) + " 2>" + quoted(err);
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

bool no_temporaries(const TempDir& dir) {
  for (const auto& entry : fs::directory_iterator(dir.path()))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) return false;
  return true;
}

// Runs `command` (which ends in "--out ") twice: into an existing file, which
// must keep its content, and into a fresh name, which must not appear.
void check_rejected_with_output(const TempDir& dir, const std::string& command,
                                const std::vector<std::string>& expected) {
  const auto existing = dir / "existing.out", fresh = dir / "fresh.out";
  write_text(existing, kKeep);
  check_rejected(run_ilgap(command + quoted(existing)), expected);
  CHECK(slurp(existing) == kKeep);
  check_rejected(run_ilgap(command + quoted(fresh)), expected);
  CHECK_FALSE(fs::exists(fresh));
  // No temporary file is left beside the output either.
  for (const auto& entry : fs::directory_iterator(dir.path()))
    CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
}

struct InstanceCase {
  std::string category, text;
  std::vector<std::string> expected;
};

std::string with(const nlohmann::json::json_pointer& where, const nlohmann::json& value) {
  auto document = tiny_instance();
  document[where] = value;
  return document.dump();
}

std::string without(const std::string& field) {
  auto document = tiny_instance();
  document.erase(field);
  return document.dump();
}

}  // namespace

TEST_CASE("catalogue: a bad instance file is rejected by field, step, entry and value",
          "[errors][cli]") {
  TempDir dir("errors-instance");
  using P = nlohmann::json::json_pointer;
  const std::string valid = tiny_instance().dump();
  // A JSON writer renders an infinite or NaN double as an overflowing literal
  // (printf-style), null (nlohmann, JavaScript) or NaN (Python's json.dumps).
  std::string overflow = valid;
  overflow.replace(overflow.find("0.5"), 3, "1e400");
  std::string python_nan = valid;
  python_nan.replace(python_nan.find("0.5"), 3, "NaN");
  auto huge = tiny_instance();
  huge["horizon"] = 100000;
  huge["states"] = 100000;  // the size check comes before the check of `initial`
  const std::string too_large = huge.dump();

  const std::vector<InstanceCase> cases = {
      {"missing field", without("rewards"), {"bad.json", "rewards", "missing required field"}},
      {"mistyped field (string)",
       with(P("/horizon"), "4"),
       {"bad.json", "horizon", "expected an integer", "\"4\""}},
      {"mistyped field (fraction)",
       with(P("/horizon"), 4.5),
       {"bad.json", "horizon", "expected an integer, got 4.5"}},
      {"unknown field", with(P("/horizion"), 4), {"bad.json", "horizion", "unknown field"}},
      {"not an object", "[1, 2]", {"bad.json", "expected an instance object", "[1,2]"}},
      {"negative probability",
       with(P("/transitions/0/0/3"), -0.5),
       {"bad.json", "transitions[0][0]", "probability -0.5 is not in [0, 1]"}},
      {"probability above 1",
       with(P("/initial/1"), 1.5),
       {"bad.json", "initial[1]", "probability 1.5 is not in [0, 1]"}},
      {"infinite probability (overflowing literal)",
       overflow,
       {"bad.json", "number 1e400 at line 1, column 54", "does not fit in a double"}},
      {"NaN probability (null)",
       with(P("/transitions/0/1/3"), nullptr),
       {"bad.json", "transitions[0][1][3]", "expected a number, got null"}},
      {"NaN probability (Python's NaN)", python_nan, {"bad.json", "invalid JSON", "line 1"}},
      {"row not summing to 1",
       with(P("/transitions/0/1/3"), 0.4999999),
       {"bad.json", "transitions[0]", "row (state 0, action 0)", "sums to 0.99999989999999994",
        "tolerance 1e-9"}},
      {"initial not summing to 1",
       with(P("/initial/1"), 0.25),
       {"bad.json", "initial", "sum to 0.75"}},
      {"next state out of range",
       with(P("/transitions/0/1/2"), 2),
       {"bad.json", "transitions[0][1]", "next state 2 out of range [0, 2)"}},
      {"negative state index",
       with(P("/rewards/0/0/0"), -1),
       {"bad.json", "rewards[0][0]", "state -1 out of range [0, 2)"}},
      {"expert action out of range",
       with(P("/expert/0/1"), 5),
       {"bad.json", "expert[0][1]", "action 5 out of range [0, 2)"}},
      {"duplicate transition entry",
       with(P("/transitions/0/1"), {0, 0, 0, 0.5}),
       {"bad.json", "transitions[0][1]", "duplicate entry for (state 0, action 0, next state 0)"}},
      {"wrong number of transition lists",
       with(P("/transitions"),
            {tiny_instance()["transitions"][0], tiny_instance()["transitions"][0]}),
       {"bad.json", "transitions: has 2 lists, expected 3 (one per step) or 1"}},
      {"wrong number of reward lists",
       with(P("/rewards"),
            {nlohmann::json::array(), nlohmann::json::array(), nlohmann::json::array()}),
       {"bad.json", "rewards: has 3 lists, expected 4"}},
      {"wrong expert list length",
       with(P("/expert/0"), {0}),
       {"bad.json", "expert[0]: has 1 actions, expected states = 2"}},
      {"wrong initial length",
       with(P("/initial"), {1.0}),
       {"bad.json", "initial: has 1 entries, expected states = 2"}},
      {"entry of the wrong shape",
       with(P("/transitions/0/0"), {0, 0, 0.5}),
       {"bad.json", "transitions[0][0]", "expected an entry [s, a, s', p] of 4 numbers",
        "[0,0,0.5]"}},
      {"reward above 1",
       with(P("/rewards/0/0/2"), 1.5),
       {"bad.json", "rewards[0][0]", "reward 1.5 is not in [0, 1]"}},
      {"negative reward",
       with(P("/rewards/0/0/2"), -0.25),
       {"bad.json", "rewards[0][0]", "reward -0.25 is not in [0, 1]"}},
      {"horizon 0", with(P("/horizon"), 0), {"bad.json", "horizon: 0 must be at least 1"}},
      {"states 0", with(P("/states"), 0), {"bad.json", "states: 0 must be at least 1"}},
      {"actions 0", with(P("/actions"), 0), {"bad.json", "actions: 0 must be at least 1"}},
      {"absurdly large horizon",
       with(P("/horizon"), 3000000000LL),
       {"bad.json", "horizon", "expected an integer that fits in int, got 3000000000"}},
      {"instance too large for memory",
       too_large,
       {"bad.json", "horizon x states x actions: 100000 x 100000 x 2",
        "needs 149 GiB per policy table", "8 GiB limit"}},
      {"empty file",
       "",
       {"bad.json", "invalid JSON", "line 1, column 1", "unexpected end of input"}},
      {"truncated file",
       valid.substr(0, 60),
       {"bad.json", "invalid JSON", "unexpected end of input"}},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.category) {
      const auto bad = dir / "bad.json";
      write_text(bad, c.text);
      check_rejected_with_output(dir, "sample --instance " + quoted(bad) + " --n 3 --out ",
                                 c.expected);
    }
  }
  SECTION("the valid instance and a row off by 1e-10 are accepted") {
    for (const auto& text : {valid, with(P("/transitions/0/1/3"), 0.4999999999)}) {
      write_text(dir / "good.json", text);
      const auto run = run_ilgap("sample --instance " + quoted(dir / "good.json") +
                                 " --n 3 --out " + quoted(dir / "good.csv"));
      CHECK(run.exit_code == 0);
      CHECK(fs::exists(dir / "good.csv"));
    }
  }
  SECTION("missing file and directory") {
    check_rejected_with_output(dir,
                               "sample --instance " + quoted(dir / "none.json") + " --n 3 --out ",
                               {"none.json", "cannot open: No such file or directory"});
    fs::create_directories(dir / "adir");
    check_rejected_with_output(dir, "sample --instance " + quoted(dir / "adir") + " --n 3 --out ",
                               {"adir", "cannot read: is a directory"});
  }
}

TEST_CASE("catalogue: the size check runs before any allocation", "[errors][cli]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("skipped: AddressSanitizer reserves terabytes of address space, so ulimit -v cannot apply");
#else
  TempDir dir("errors-size");
  auto document = tiny_instance();
  document["horizon"] = 2000000;
  document["states"] = 2000000;
  document["actions"] = 200;  // 6.4e15 bytes, 5.8 PiB
  write_text(dir / "huge.json", document.dump());
  // 256 MiB of address space: allocating even one table would fail (bad_alloc
  // would escape as an abort, not exit code 2).
  const std::string command = "bash -c 'ulimit -v 262144; exec " + std::string(ILGAP_BINARY) +
                              " sample --instance " + (dir / "huge.json").string() +
                              " --n 3 --out " + (dir / "out.csv").string() + "' 2>" +
                              (dir / "err").string();
  const int status = std::system(command.c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  CHECK_THAT(slurp(dir / "err"), Contains("needs 5.96e+06 GiB per policy table"));
  CHECK_FALSE(fs::exists(dir / "out.csv"));
#endif
}

TEST_CASE("catalogue: a dataset that does not fit is rejected by line, trajectory and t",
          "[errors][cli]") {
  TempDir dir("errors-data");
  const auto instance = dir / "tiny.json";
  write_text(instance, tiny_instance().dump());
  struct Case {
    std::string category;
    std::vector<std::string> lines;
    std::vector<std::string> expected;
  };
  auto edited = [](std::size_t index, const std::string& replacement) {
    auto lines = kDatasetRows;
    lines[index] = replacement;
    return lines;
  };
  auto dropped = [](std::size_t index) {
    auto lines = kDatasetRows;
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(index));
    return lines;
  };
  auto duplicated = [](std::size_t index) {
    auto lines = kDatasetRows;
    lines.push_back(lines[index]);
    return lines;
  };
  const std::vector<Case> cases = {
      {"t out of range", edited(4, "0,4,0,0"), {"bad.csv", "line 5", "t 4 out of range [0, 4)"}},
      {"state out of range",
       edited(3, "0,2,5,0"),
       {"bad.csv", "trajectory 0, t 2", "state 5 out of range [0, 2)"}},
      {"action out of range",
       edited(3, "0,2,0,9"),
       {"bad.csv", "trajectory 0, t 2", "action 9 out of range [0, 2)"}},
      {"action not the expert's",
       edited(4, "0,3,0,1"),
       {"bad.csv", "trajectory 0, t 3", "action 1 is not the expert's action 0 at state 0"}},
      {"impossible step",
       edited(3, "0,2,1,0"),
       {"bad.csv", "trajectory 0, t 2", "state 1 cannot follow (state 1, action 0) at t 1"}},
      {"missing row", dropped(7), {"bad.csv", "trajectory 1 has no row for t 2"}},
      {"duplicated row",
       duplicated(2),
       {"bad.csv", "line 10", "duplicate row for trajectory 0, t 1 (first at line 3)"}},
      {"trajectories not numbered 0..N-1",
       {kDatasetRows[0], "0,0,0,0", "0,1,1,0", "0,2,0,0", "0,3,0,0", "2,0,0,0", "2,1,0,0",
        "2,2,1,0", "2,3,0,0"},
       {"bad.csv", "line 6", "trajectory 2 appears but trajectory 1 has no rows"}},
      {"negative cell",
       edited(2, "0,1,-1,0"),
       {"bad.csv", "line 3", "state: expected a non-negative integer, got \"-1\""}},
      {"non-numeric cell",
       edited(2, "0,1,one,0"),
       {"bad.csv", "line 3", "state: expected a non-negative integer, got \"one\""}},
      {"truncated file", edited(8, "1,3"), {"bad.csv", "line 9", "expected 4 fields", "got 2"}},
      {"wrong header",
       edited(0, "traj,t,s,a"),
       {"bad.csv", "line 1", "expected the header \"trajectory,t,state,action\"", "traj,t,s,a"}},
      {"empty file", {}, {"bad.csv", "empty file"}},
      {"header only", {kDatasetRows[0]}, {"bad.csv", "no data rows"}},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.category) {
      write_text(dir / "bad.csv", join_lines(c.lines));
      check_rejected(run_ilgap("solve --instance " + quoted(instance) + " --data " +
                               quoted(dir / "bad.csv") + " --json"),
                     c.expected);
    }
  }
  SECTION("the valid dataset is accepted") {
    write_text(dir / "good.csv", join_lines(kDatasetRows));
    CHECK(run_ilgap("solve --instance " + quoted(instance) + " --data " + quoted(dir / "good.csv") +
                    " --json")
              .exit_code == 0);
  }
}

TEST_CASE("catalogue: unknown names and conflicting options", "[errors][cli]") {
  TempDir dir("errors-options");
  const auto instance = dir / "tiny.json", data = dir / "tiny.csv";
  write_text(instance, tiny_instance().dump());
  write_text(data, join_lines(kDatasetRows));
  const std::string solve = "solve --instance " + quoted(instance) + " --data " + quoted(data);

  SECTION("unknown instance name") {
    check_rejected_with_output(
        dir, "instance no-such-instance --out ",
        {"instance: name = \"no-such-instance\" is unknown; known instances:", "mm-lower-bound"});
  }
  SECTION("unknown preset name") {
    const auto out = dir / "sweep-out";
    check_rejected(run_ilgap("sweep no-such-preset -q --out " + quoted(out)),
                   {"unknown preset 'no-such-preset'", "quick"});
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("unknown estimator name") {
    check_rejected(
        run_ilgap(solve + " --algos bc,gail"),
        {"unknown algorithm 'gail' (known: bc, mm, re, re-exp, re-rnd, re-var, re-max, select)"});
  }
  SECTION("a fallback action the instance does not have") {
    check_rejected(run_ilgap(solve + " --bc-fallback 7"),
                   {"--bc-fallback: action 7 out of range [0, 2)"});
  }
  SECTION("a split outside (0, 1)") {
    check_rejected(run_ilgap(solve + " --split 1.5"), {"--split: 1.5 is not in (0, 1)"});
    check_rejected(run_ilgap(solve + " --split 0"), {"--split: 0 is not in (0, 1)"});
  }
  SECTION("zero replay rollouts") {
    check_rejected(run_ilgap(solve + " --replay 0"), {"--replay", "not 0"});
  }
  SECTION("a replay seed with exact replay is harmless") {
    const auto with_seed = run_ilgap(solve + " --replay exact --replay-seed 3 --json");
    const auto without_seed = run_ilgap(solve + " --json");
    REQUIRE(with_seed.exit_code == 0);
    REQUIRE(without_seed.exit_code == 0);
    // Identical but for the LP wall times.
    auto strip_times = [](const std::string& text) {
      auto json = nlohmann::json::parse(text);
      for (auto& [algorithm, result] : json.items()) result.erase("lp_seconds");
      return json;
    };
    CHECK(strip_times(with_seed.out) == strip_times(without_seed.out));
  }
  SECTION("sweep --resume on a directory of another configuration") {
    const auto out = dir / "sweep";
    REQUIRE(run_ilgap("sweep quick -q --seeds 1 --out " + quoted(out)).exit_code == 0);
    const std::string before = slurp(out / "trials.csv");
    nlohmann::json other =
        nlohmann::json::parse(slurp(ILGAP_SOURCE_DIR "/benches/sweeps/quick.json"));
    other["seed"] = 8;
    write_text(dir / "other.json", other.dump());
    check_rejected(
        run_ilgap("sweep " + quoted(dir / "other.json") + " -q --resume --out " + quoted(out)),
        {"sweep.json", "different sweep configuration"});
    check_rejected(run_ilgap("sweep quick -q --seeds 1 --out " + quoted(out)),
                   {"trials.csv", "exists; pass --resume"});
    CHECK(slurp(out / "trials.csv") == before);
  }
  SECTION("command-line usage errors name the command in one line") {
    check_rejected(run_ilgap(solve + " --bogus"),
                   {"ilgap: error: solve: The following argument was not expected: --bogus",
                    "(see 'ilgap solve --help')"});
    check_rejected(run_ilgap("solve --data " + quoted(data)),
                   {"ilgap: error: solve: --instance is required"});
    // The value and what is wrong with it, not CLI11 2.1's range up to DBL_MAX.
    check_rejected(run_ilgap("sample --instance " + quoted(instance) + " --n 0 --out " +
                             quoted(dir / "never.csv")),
                   {"ilgap: error: sample: --n: 0 must be positive (see 'ilgap sample --help')"});
    CHECK_FALSE(fs::exists(dir / "never.csv"));
    check_rejected(run_ilgap("sample --instance " + quoted(instance) + " --n 2 --trial -1 --out " +
                             quoted(dir / "never.csv")),
                   {"sample: --trial: -1 must be non-negative"});
    check_rejected(run_ilgap("no-such-command"),
                   {"unknown command 'no-such-command' (known: instance, sample, solve,",
                    "see 'ilgap --help'"});
  }
  SECTION("a sweep configuration whose horizon cannot fit is refused before building it") {
    auto config = nlohmann::json::parse(slurp(ILGAP_SOURCE_DIR "/benches/sweeps/quick.json"));
    // bc-lower-bound (S = 6, A = 2) at H = 10^9: 89 GiB per policy table. Building
    // the instance first would need its H x S per-step good actions (24 GB).
    config["grids"][1]["horizons"][0] = 1000000000;
    write_text(dir / "huge-sweep.json", config.dump());
    const auto out = dir / "huge-sweep";
    check_rejected(
        run_ilgap("sweep " + quoted(dir / "huge-sweep.json") + " -q --out " + quoted(out)),
        {"huge-sweep.json", "grids[1]", "H = 1000000000",
         "needs 89.4 GiB per policy table, more than the 8 GiB limit"});
    CHECK_FALSE(fs::exists(out / "trials.csv"));
  }
  SECTION("a bad sweep configuration") {
    auto config = nlohmann::json::parse(slurp(ILGAP_SOURCE_DIR "/benches/sweeps/quick.json"));
    config["grids"][1]["n"][1] = -4;
    write_text(dir / "bad-sweep.json", config.dump());
    const auto out = dir / "bad-sweep";
    check_rejected(
        run_ilgap("sweep " + quoted(dir / "bad-sweep.json") + " -q --out " + quoted(out)),
        {"bad-sweep.json", "grids[1].n[1]", "-4 must be at least 1"});
    CHECK_FALSE(fs::exists(out / "trials.csv"));
  }
}

TEST_CASE("catalogue: unwritable outputs and a full disk", "[errors][cli]") {
  TempDir dir("errors-write");
  const auto instance = dir / "tiny.json";
  write_text(instance, tiny_instance().dump());
  // Tests run as root, so permissions cannot make a path unwritable; a path
  // through a regular file cannot be created by anyone.
  const auto file = dir / "plain-file";
  write_text(file, kKeep);

  SECTION("an output under a regular file") {
    check_failed(run_ilgap("sample --instance " + quoted(instance) + " --n 3 --out " +
                           quoted(file / "sub" / "out.csv")),
                 4, "ilgap: I/O error: ",
                 {(file / "sub" / "out.csv").string(), "cannot write", "Not a directory"});
    check_rejected(
        run_ilgap("sweep quick -q --out " + quoted(file / "sub")),
        {(file / "sub").string(), "cannot create the output directory", "Not a directory"});
    CHECK(slurp(file) == kKeep);
  }
  SECTION("an output in a directory that does not exist") {
    const auto out = dir / "missing" / "out.csv";
    check_failed(run_ilgap("sample --instance " + quoted(instance) + " --n 3 --out " + quoted(out)),
                 4, "ilgap: I/O error: ",
                 {out.string(), "cannot write: cannot create", "No such file or directory"});
    CHECK_FALSE(fs::exists(dir / "missing"));
  }
  SECTION("an output that is a directory") {
    fs::create_directories(dir / "adir");
    check_rejected(run_ilgap("instance fig2 --out " + quoted(dir / "adir")),
                   {(dir / "adir").string() + ": is a directory; ilgap writes only regular files"});
    CHECK(fs::is_directory(dir / "adir"));
    CHECK(no_temporaries(dir));
  }
  SECTION("a full disk (RLIMIT_FSIZE of 1 KiB, SIGXFSZ ignored)") {
    const auto out = dir / "out.csv";
    write_text(out, kKeep);
    // bash's ulimit -f counts 1024-byte blocks; an ignored signal stays ignored across exec.
    const auto run =
        run_ilgap_after("trap '' XFSZ; ulimit -f 1",
                        "sample --instance " + quoted(instance) + " --n 400 --out " + quoted(out));
    check_failed(run, 4, "ilgap: I/O error: " + out.string() + ": cannot write: writing",
                 {"File too large"});
    CHECK(slurp(out) == kKeep);
    CHECK(no_temporaries(dir));
  }
  SECTION("standard output on a full disk") {
    const auto run = run_ilgap_after("", "bounds rates -S 10 -H 10 --n 100 >/dev/full");
    check_failed(run, 4, "ilgap: I/O error: ", {"standard output: write failed"});
  }
}

TEST_CASE("exit codes: gnuplot failures are I/O errors and leave no file behind", "[errors][cli]") {
  TempDir dir("errors-gnuplot");
  const auto scratch = dir / "tmp", figures = dir / "figures";
  fs::create_directories(scratch);
  const auto failing = dir / "failing-gnuplot";
  write_text(failing, "#!/bin/sh\necho 'line 3: error: no such terminal' >&2\nexit 1\n");
  fs::permissions(failing, fs::perms::owner_all);
  // TMPDIR: the renderer's scratch directory must be gone afterwards too.
  for (const std::string& gnuplot : {std::string("false"), failing.string()}) {
    INFO(gnuplot);
    const auto run = run_ilgap_after(
        "export TMPDIR=" + quoted(scratch) + " ILGAP_GNUPLOT=" + quoted(fs::path(gnuplot)),
        "plot --out " + quoted(figures));
    check_failed(run, 4, "ilgap: I/O error: gnuplot (", {"failed drawing", "exit status 1"});
    if (gnuplot != "false") CHECK_THAT(run.err, Contains("line 3: error: no such terminal"));
    CHECK(fs::is_empty(figures));
    CHECK(fs::is_empty(scratch));
  }
}

TEST_CASE("exit codes: a figure without values is bad input, not an abort", "[errors][cli]") {
  TempDir dir("errors-empty-figure");
  const auto results = dir / "walker-results", figures = dir / "figures";
  fs::create_directories(results);
  // A walker experiment's summary whose only cell has no returns at any N.
  write_text(results / "summary.json", R"({"kind": "walker-experiment", "estimators": ["bc"],
    "config": {"preset": "p", "seed": 1, "seeds": 1, "eval_episodes": 1, "ns": [4]},
    "cells": [{"env": "hopper", "variant": "plain", "horizon": 10, "returns": {"bc": []},
               "expert_return": {"mean": 1.0}}]})");
  const auto run = run_ilgap_after("export ILGAP_GNUPLOT=true",
                                   "plot " + quoted(results) + " --out " + quoted(figures));
  check_failed(run, 2, "ilgap: error: ",
               {"walker-returns-hopper.png", "the results hold no values", "panel plain"});
  CHECK(fs::is_empty(figures));
}

TEST_CASE("exit codes: every other failure has its own documented code", "[errors][cli]") {
  TempDir dir("errors-codes");
  SECTION("a filesystem error (a symbolic link that loops) is an I/O error") {
    fs::create_symlink(dir / "loop", dir / "loop");
    const auto run =
        run_ilgap_after("export ILGAP_GNUPLOT=true",
                        "plot " + quoted(dir / "loop") + " --out " + quoted(dir / "f"));
    check_failed(run, 4, "ilgap: I/O error: ", {"loop", "Too many levels of symbolic links"});
  }
  SECTION("an exception nothing expects is an internal error (70)") {
    check_failed(
        run_ilgap_after("export ILGAP_TEST_FAULT=internal", "bounds rates -S 2 -H 2 --n 4"), 70,
        "ilgap: internal error: ", {"ILGAP_TEST_FAULT"});
    check_failed(run_ilgap_after("export ILGAP_TEST_FAULT=unknown", "bounds rates -S 2 -H 2 --n 4"),
                 70, "ilgap: internal error: ", {"unknown type"});
  }
  SECTION("an exception that escapes a worker thread keeps its code") {
    check_failed(run_ilgap_after("export ILGAP_TEST_FAULT=thread", "bounds rates -S 2 -H 2 --n 4"),
                 4, "ilgap: I/O error: ", {"ILGAP_TEST_FAULT", "worker thread"});
  }
  SECTION("running out of memory") {
#if defined(__SANITIZE_ADDRESS__)
    WARN(
        "skipped: AddressSanitizer reserves terabytes of address space, so ulimit -v cannot apply");
#else
    // About 5 GB of transition entries (999 steps x 200,000), with policy tables
    // (0.8 GB) inside the 8 GiB size check, under 256 MiB of address space.
    const auto out = dir / "big.json";
    check_failed(run_ilgap_after("ulimit -v 262144",
                                 "instance random -H 1000 -S 1000 -A 100 "
                                 "--successors 2 --out " +
                                     quoted(out)),
                 5, "ilgap: out of memory", {});
    CHECK_FALSE(fs::exists(out));
#endif
  }
}

// ---- solver faults: the certificate catches a corrupted solution -------------

TEST_CASE("the certificate accepts a TV-matching solution and rejects corrupted ones",
          "[errors][certificate]") {
  using namespace ilgap;
  InstanceParameters parameters;
  parameters.n = 16;
  parameters.horizon = 6;
  const TabularMDP mdp = build_mdp(mm_lower_bound(parameters));
  Rng rng(trial_seed(3, mdp.name(), 16, 6, 0));
  const Dataset data = sample_dataset(mdp, 16, rng);
  const Occupancy target = empirical_occupancy(mdp, data);
  const Policy fallback = behavioural_cloning(mdp, data, BcFallback{});
  TvMatchingLp lp(mdp);
  const TvMatchingSolution solved = lp.solve(target, fallback);

  // The primal vector of that optimum: d, then the slacks w = (τ − d)^+.
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  std::vector<double> primal(static_cast<std::size_t>(2 * H * S * A), 0.0);
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        const auto column = static_cast<std::size_t>(tv_matching_occupancy_column(mdp, t, s, a));
        primal[column] = solved.occupancy(t, s, a);
        primal[column + static_cast<std::size_t>(H * S * A)] =
            std::max(0.0, target(t, s, a) - solved.occupancy(t, s, a));
      }
  const auto good = certify_tv_matching(mdp, target, fallback, primal, solved.lp_objective);
  CHECK(certificate_holds(good));
  CHECK(good.objective == Approx(solved.objective).margin(1e-12));

  SECTION("mass moved to an action the data never shows") {
    auto corrupted = primal;
    // s_0 = 0 has ρ(0) = 1 − 1/√N > 0; the expert (and the data) play action 0.
    corrupted[static_cast<std::size_t>(tv_matching_occupancy_column(mdp, 0, 0, 1))] += 0.25;
    const auto bad = certify_tv_matching(mdp, target, fallback, corrupted, solved.lp_objective);
    CHECK_FALSE(certificate_holds(bad));
    CHECK(bad.certificate_residual > 1e-3);
  }
  SECTION("a claimed optimum off by 1e-6") {
    CHECK_FALSE(certificate_holds(
        certify_tv_matching(mdp, target, fallback, primal, solved.lp_objective - 1e-6)));
  }
  SECTION("a NaN objective") {
    CHECK_FALSE(
        certificate_holds(certify_tv_matching(mdp, target, fallback, primal, std::nan(""))));
  }
  SECTION("a primal vector of the wrong size") {
    CHECK_THROWS_AS(
        certify_tv_matching(mdp, target, fallback, std::span<const double>(primal.data(), 3),
                            solved.lp_objective),
        InputError);
  }
}

// ---- long horizons: prefix weights without underflow ------------------------

TEST_CASE("prefix weights of soft oracles at H = 10^5 neither underflow nor stick",
          "[errors][re][long-horizon]") {
  using namespace ilgap;
  constexpr int H = 100000;
  const Dataset data(H, std::vector<int>(H, 0), std::vector<int>(H, 0));
  for (const double weight : {0.9999, 0.99}) {
    INFO("M = " << weight);
    Membership m(H, 1);
    for (int t = 0; t < H; ++t) m.at(t, 0) = weight;
    const auto p = prefix_weights(m, data, 0);
    // Reference in long double (x87: 64-bit mantissa, exponent down to -16445).
    const long double log_weight = std::log(static_cast<long double>(weight));
    double worst = 0.0;
    for (int t = 0; t < H; ++t) {
      const auto exact = static_cast<double>(std::exp((t + 1) * log_weight));
      const double error = std::abs(p[static_cast<std::size_t>(t)] - exact);
      // Relative 1e-10 where P_t is normal; one subnormal step below.
      const double allowed = std::max(1e-10 * exact, std::numeric_limits<double>::denorm_min());
      worst = std::max(worst, error / allowed);
    }
    CHECK(worst <= 1.0);
    if (weight == 0.9999) CHECK(p.back() == Approx(4.5377e-5).epsilon(1e-4));
    // 0.99^(10^5) = e^-1005 is below the smallest subnormal: exactly 0, where a
    // plain running product sticks at 50 · 2^-1074.
    if (weight == 0.99) CHECK(p.back() == 0.0);
  }
  SECTION("products that are exact in binary stay exact") {
    Membership m(H, 1);
    for (int t = 0; t < H; ++t) m.at(t, 0) = t < 1074 ? 0.5 : 1.0;
    const auto p = prefix_weights(m, data, 0);
    CHECK(p[0] == 0.5);
    CHECK(p[1021] == std::ldexp(1.0, -1022));  // smallest normal
    CHECK(p[1073] == std::numeric_limits<double>::denorm_min());
    CHECK(p.back() == std::numeric_limits<double>::denorm_min());
  }
}

// ---- hostile conditions: outputs that are not plain files, hostile inputs ----

TEST_CASE("hostile outputs: only regular files are written, and never the input",
          "[errors][cli][hostile]") {
  TempDir dir("hostile-out");
  const auto instance = dir / "tiny.json";
  write_text(instance, tiny_instance().dump());
  const std::string sample = "sample --instance " + quoted(instance) + " --n 3 --out ";

  SECTION("a FIFO and a device stay what they are") {
    const auto fifo = dir / "fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
    check_rejected(run_ilgap(sample + quoted(fifo)),
                   {fifo.string() + ": is a FIFO; ilgap writes only regular files"});
    CHECK(fs::is_fifo(fifo));
    const auto device = dir / "null";  // /dev/null's numbers, in the test's own directory
    REQUIRE(::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0);
    check_rejected(run_ilgap(sample + quoted(device)),
                   {device.string() + ": is a character device; ilgap writes only regular files"});
    CHECK(fs::is_character_file(device));
    CHECK(no_temporaries(dir));
  }
  SECTION("a symbolic link is written through and stays a link") {
    const auto real = dir / "real.csv", link = dir / "link.csv";
    write_text(real, kKeep);
    fs::create_symlink(real, link);
    REQUIRE(run_ilgap(sample + quoted(link)).exit_code == 0);
    CHECK(fs::is_symlink(link));
    CHECK_THAT(slurp(real), StartsWith("trajectory,t,state,action\n"));
    const auto dangling = dir / "dangling.csv";
    fs::create_symlink(dir / "nowhere.csv", dangling);
    check_rejected(run_ilgap(sample + quoted(dangling)),
                   {dangling.string() + ": is a symbolic link to a missing file"});
    CHECK_FALSE(fs::exists(dir / "nowhere.csv"));
  }
  SECTION("the output is the input, by name or through a link") {
    const std::string before = slurp(instance);
    check_rejected(run_ilgap(sample + quoted(instance)),
                   {instance.string() + ": is the input " + instance.string() + " itself"});
    const auto alias = dir / "alias.json";
    fs::create_symlink(instance, alias);
    check_rejected(run_ilgap(sample + quoted(alias)), {alias.string() + ": is the input"});
    CHECK(slurp(instance) == before);
  }
  SECTION("a replaced file keeps its mode; a read-only file is not replaced") {
    const auto owner_only = fs::perms::owner_read | fs::perms::owner_write;
    const auto private_file = dir / "private.csv";
    write_text(private_file, kKeep);
    fs::permissions(private_file, owner_only);
    REQUIRE(run_ilgap(sample + quoted(private_file)).exit_code == 0);
    CHECK(fs::status(private_file).permissions() == owner_only);
    CHECK_THAT(slurp(private_file), StartsWith("trajectory,t,state,action\n"));
    const auto read_only = dir / "read-only.csv";
    write_text(read_only, kKeep);
    fs::permissions(read_only,
                    fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    check_failed(run_ilgap(sample + quoted(read_only)), 4, "ilgap: I/O error: ",
                 {read_only.string() + ": cannot write: the file is read-only (mode 0444)"});
    CHECK(slurp(read_only) == kKeep);
  }
}

TEST_CASE("hostile inputs: deep nesting, oversized files and devices are refused",
          "[errors][cli][hostile]") {
  TempDir dir("hostile-in");
  const std::string out = " --n 3 --out " + quoted(dir / "out.csv");
  SECTION("120 KB nested 60,000 deep (printing it into a message overflowed the stack)") {
    write_text(dir / "deep.json", std::string(60000, '[') + std::string(60000, ']'));
    check_rejected(
        run_ilgap("sample --instance " + quoted(dir / "deep.json") + out),
        {"deep.json: invalid JSON: nested deeper than 256 levels at line 1, column 257"});
  }
  SECTION("256 levels are within the limit") {
    write_text(dir / "nested.json", std::string(256, '[') + std::string(256, ']'));
    check_rejected(run_ilgap("sample --instance " + quoted(dir / "nested.json") + out),
                   {"nested.json: expected an instance object"});
  }
  SECTION("a JSON file over 1 GiB (sparse) is refused before it is read") {
    write_text(dir / "big.json", "{");
    fs::resize_file(dir / "big.json", (std::uintmax_t{1} << 30) + 1);
    check_rejected(run_ilgap("sample --instance " + quoted(dir / "big.json") + out),
                   {"big.json: more than 1073741824 bytes, the limit for this input"});
  }
  SECTION("a device that never ends") {
    check_rejected(run_ilgap("sample --instance /dev/zero" + out),
                   {"/dev/zero: cannot read: is a character device, not a regular file or a pipe"});
  }
  SECTION("a pipe is read") {
    write_text(dir / "tiny.json", tiny_instance().dump());
    const auto run =
        run_ilgap_after("", "sample --instance <(cat " + quoted(dir / "tiny.json") + ")" + out);
    CHECK(run.exit_code == 0);
    CHECK_THAT(slurp(dir / "out.csv"), StartsWith("trajectory,t,state,action\n"));
  }
}

TEST_CASE("no solver keeps a SIGINT handler of its own while it solves", "[errors][signals]") {
  using namespace ilgap;
  static std::atomic<int> caught{0};
  struct sigaction ours {
  }, previous{};
  ours.sa_handler = [](int) { caught.fetch_add(1); };
  sigemptyset(&ours.sa_mask);
  sigaction(SIGINT, &ours, &previous);

  InstanceParameters parameters;
  parameters.n = 200;
  parameters.horizon = 30;
  const TabularMDP mdp = build_mdp(bc_lower_bound(parameters));
  const auto solve = [&](int trial) {
    Rng rng(trial_seed(5, mdp.name(), 200, 30, trial));
    const Dataset data = sample_dataset(mdp, 200, rng);
    TvMatchingLp lp(mdp);  // cold: CLP's initialSolve every time
    return lp.solve(empirical_occupancy(mdp, data), behavioural_cloning(mdp, data, BcFallback{}))
        .lp_objective;
  };
  std::vector<double> reference;
  for (int trial = 0; trial < 40; ++trial) reference.push_back(solve(trial));

  // While the same solves run again, one thread watches the SIGINT disposition
  // and another sends SIGINT: each must reach our handler and change nothing.
  std::atomic<bool> done{false};
  std::atomic<int> foreign{0};
  std::thread watcher([&] {
    while (!done) {
      struct sigaction now {};
      sigaction(SIGINT, nullptr, &now);
      if (now.sa_handler != ours.sa_handler) ++foreign;
    }
  });
  std::thread sender([&] {
    for (int k = 0; !done && k < 2000; ++k) {
      ::kill(::getpid(), SIGINT);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::vector<double> again;
  for (int trial = 0; trial < 40; ++trial) again.push_back(solve(trial));
  done = true;
  watcher.join();
  sender.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a signal still on its way
  sigaction(SIGINT, &previous, nullptr);
  CHECK(foreign == 0);
  CHECK(caught > 0);
  CHECK(again == reference);
}
