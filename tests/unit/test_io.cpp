// Instance JSON, dataset CSV and atomic writes (core/src/io.cpp).

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <catch2/catch.hpp>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using ilgap::InputError;
using nlohmann::json;

// A fresh directory for one test, removed afterwards.
struct ScratchDirectory {
  fs::path path;
  ScratchDirectory() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() / fmt::format("ilgap-test-io-{}-{}", ::getpid(), counter++);
    fs::create_directories(path);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), {}));
  }
};

void write_raw(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The message of the InputError that `action` throws; any other outcome fails.
template <class Action>
std::string input_error(Action action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  FAIL("expected an ilgap::InputError");
  return {};
}

// Likewise for an IoError (the system failed, not the input).
template <class Action>
std::string io_error(Action action) {
  try {
    action();
  } catch (const ilgap::IoError& error) {
    return error.what();
  }
  FAIL("expected an ilgap::IoError");
  return {};
}

// Rows of (s, a) -> successors, written out as [s, a, s', p] entries.
void add_row(std::vector<ilgap::TransitionEntry>& list, int s, int a,
             std::vector<std::pair<int, double>> successors) {
  for (const auto& [next, p] : successors) list.push_back({s, a, next, p});
}

// H = 3, S = 3, A = 2, a different list at every step, awkward doubles.
ilgap::InstanceSpec non_stationary_spec() {
  ilgap::InstanceSpec spec;
  spec.name = "hand-non-stationary";
  spec.horizon = 3;
  spec.states = 3;
  spec.actions = 2;
  spec.initial = {0.2, 0.3, 0.5};
  auto& step0 = spec.transitions.emplace_back();
  add_row(step0, 0, 0, {{0, 0.1}, {1, 0.9}});
  add_row(step0, 0, 1, {{2, 1.0}});
  add_row(step0, 1, 0, {{0, 1.0 / 3.0}, {1, 2.0 / 3.0}});
  add_row(step0, 1, 1, {{1, 0.7}, {2, 0.3}});
  add_row(step0, 2, 0, {{2, 1.0}});
  add_row(step0, 2, 1, {{0, 0.2}, {1, 0.3}, {2, 0.5}});
  auto& step1 = spec.transitions.emplace_back();
  add_row(step1, 0, 0, {{1, 1.0}});
  add_row(step1, 0, 1, {{0, 0.6}, {2, 0.4}});
  add_row(step1, 1, 0, {{1, 0.05}, {2, 0.95}});
  add_row(step1, 1, 1, {{0, 1.0}});
  add_row(step1, 2, 0, {{0, 0.125}, {1, 0.875}});
  add_row(step1, 2, 1, {{2, 1.0}});
  spec.rewards = {{{0, 0, 1.0}, {1, 1, 0.123456789012345678}}, {{2, 1, 1.0 / 7.0}}, {}};
  spec.expert = {{0, 1, 1}, {1, 0, 1}, {0, 0, 0}};
  spec.parameters = {{"n", 100.0}, {"seed", 7.0}};
  return spec;
}

// H = 3, S = 2, A = 2, one shared list each. The expert plays a = s and, from
// either state, reaches both states.
ilgap::InstanceSpec stationary_spec() {
  ilgap::InstanceSpec spec;
  spec.name = "hand-stationary";
  spec.horizon = 3;
  spec.states = 2;
  spec.actions = 2;
  spec.initial = {0.5, 0.5};
  auto& step = spec.transitions.emplace_back();
  add_row(step, 0, 0, {{0, 0.5}, {1, 0.5}});
  add_row(step, 0, 1, {{1, 1.0}});
  add_row(step, 1, 0, {{0, 1.0}});
  add_row(step, 1, 1, {{0, 1.0 / 3.0}, {1, 2.0 / 3.0}});
  spec.rewards = {{{0, 0, 1.0}, {1, 1, 0.25}}};
  spec.expert = {{0, 1}};
  return spec;
}

// Specs as comparable values; doubles by their bits, so equality is exact.
auto bits(double x) { return std::bit_cast<std::uint64_t>(x); }
auto key(const ilgap::TransitionEntry& e) {
  return std::tuple(e.state, e.action, e.next_state, bits(e.probability));
}
auto key(const ilgap::RewardEntry& e) { return std::tuple(e.state, e.action, bits(e.reward)); }
template <class Entry>
auto keys(const std::vector<std::vector<Entry>>& lists) {
  std::vector<std::vector<decltype(key(Entry{}))>> result;
  for (const auto& list : lists) {
    auto& out = result.emplace_back();
    for (const auto& entry : list) out.push_back(key(entry));
  }
  return result;
}
std::vector<std::uint64_t> keys(const std::vector<double>& values) {
  std::vector<std::uint64_t> result;
  for (double x : values) result.push_back(bits(x));
  return result;
}

void require_same_spec(const ilgap::InstanceSpec& a, const ilgap::InstanceSpec& b) {
  CHECK(a.name == b.name);
  CHECK(a.horizon == b.horizon);
  CHECK(a.states == b.states);
  CHECK(a.actions == b.actions);
  CHECK(keys(a.initial) == keys(b.initial));
  CHECK(keys(a.transitions) == keys(b.transitions));
  CHECK(keys(a.rewards) == keys(b.rewards));
  CHECK(a.expert == b.expert);
  CHECK(a.parameters == b.parameters);
}

}  // namespace

TEST_CASE("instance JSON round trip keeps a non-stationary spec exactly", "[io]") {
  const ScratchDirectory dir;
  const auto path = dir.path / "inst.json";
  const auto original = ilgap::build_mdp(non_stationary_spec());
  ilgap::write_instance(original, path);
  const auto reread = ilgap::read_instance(path);

  require_same_spec(ilgap::describe(reread), ilgap::describe(original));
  CHECK(bits(reread.transitions(0).successors(1, 0)[0].probability) == bits(1.0 / 3.0));
  CHECK(bits(reread.reward(0)(1, 1)) == bits(0.123456789012345678));
  CHECK(bits(reread.reward(1)(2, 1)) == bits(1.0 / 7.0));

  const auto document = ilgap::instance_to_json(original);
  CHECK(document.at("transitions").size() == 2);
  CHECK(document.at("rewards").size() == 3);
  CHECK(document.at("expert").size() == 3);
}

TEST_CASE("instance JSON round trip keeps shared lists single", "[io]") {
  const ScratchDirectory dir;
  const auto path = dir.path / "inst.json";
  const auto original = ilgap::build_mdp(stationary_spec());
  ilgap::write_instance(original, path);
  const auto reread = ilgap::read_instance(path);

  require_same_spec(ilgap::describe(reread), ilgap::describe(original));
  CHECK(reread.transition_tables().shared());
  CHECK(reread.reward_tables().shared());
  CHECK(reread.expert_tables().shared());
  CHECK(reread.parameters().empty());

  const auto document = ilgap::instance_to_json(original);
  CHECK(document.at("transitions").size() == 1);
  CHECK(document.at("rewards").size() == 1);
  CHECK(document.at("expert").size() == 1);
  CHECK_FALSE(document.contains("parameters"));
}

TEST_CASE("write_instance writes the fields in order, one entry per line", "[io]") {
  const ScratchDirectory dir;
  const auto path = dir.path / "inst.json";
  ilgap::write_instance(ilgap::build_mdp(stationary_spec()), path);
  const auto text = ilgap::read_text_file(path);
  CHECK_THAT(text, Catch::Matchers::StartsWith("{\n  \"name\": \"hand-stationary\",\n"));
  CHECK_THAT(text, Contains("\n      [1, 1, 0, 0.3333333333333333],\n"));
  CHECK_THAT(text, Contains("\"expert\": [\n    [0, 1]\n  ]\n}\n"));
}

TEST_CASE("parse_instance_spec maps parameters and needs none", "[io]") {
  auto document = ilgap::instance_to_json(ilgap::build_mdp(non_stationary_spec()));
  CHECK(ilgap::parse_instance_spec(document, "inst.json").parameters ==
        std::map<std::string, double>{{"n", 100.0}, {"seed", 7.0}});
  document.erase("parameters");
  CHECK(ilgap::parse_instance_spec(document, "inst.json").parameters.empty());
}

TEST_CASE("parse_instance_spec rejects type errors naming file, field and value", "[io]") {
  auto document = ilgap::instance_to_json(ilgap::build_mdp(stationary_spec()));
  document["parameters"] = {{"n", 100}};
  const auto parse = [&] { return ilgap::parse_instance_spec(document, "inst.json"); };
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  const auto infinity = std::numeric_limits<double>::infinity();

  SECTION("not an object") {
    document = json::array({1, 2});
    CHECK_THAT(input_error(parse), Contains("inst.json: expected an instance object"));
  }
  SECTION("missing field") {
    document.erase("expert");
    CHECK_THAT(input_error(parse), Contains("inst.json: expert: missing required field"));
  }
  SECTION("unknown field") {
    document["horizion"] = 3;
    CHECK_THAT(input_error(parse), Contains("inst.json: horizion: unknown field"));
  }
  SECTION("string where a number is expected") {
    document["transitions"][0][1][3] = "abc";
    CHECK_THAT(input_error(parse),
               Contains("inst.json: transitions[0][1][3]: expected a number, got \"abc\""));
  }
  SECTION("non-integer index") {
    document["transitions"][0][1][0] = 1.5;
    CHECK_THAT(input_error(parse),
               Contains("inst.json: transitions[0][1][0]: expected an integer, got 1.5"));
  }
  SECTION("integer written as 3.0") {
    document["horizon"] = 3.0;
    CHECK_THAT(input_error(parse), Contains("inst.json: horizon: expected an integer, got 3.0"));
  }
  SECTION("integer too large for int") {
    document["states"] = 10000000000;
    CHECK_THAT(input_error(parse),
               Contains("states: expected an integer that fits in int, got 10000000000"));
  }
  SECTION("transition entry of 3 numbers") {
    document["transitions"][0][0] = {0, 0, 1};
    CHECK_THAT(input_error(parse),
               Contains("transitions[0][0]: expected an entry [s, a, s', p] of 4 numbers, got "
                        "[0,0,1]"));
  }
  SECTION("reward entry that is not an array") {
    document["rewards"][0][1] = 5;
    CHECK_THAT(input_error(parse),
               Contains("rewards[0][1]: expected an entry [s, a, r] of 3 numbers, got 5"));
  }
  SECTION("reward entry of 4 numbers") {
    document["rewards"][0][1] = {1, 1, 0.25, 0};
    CHECK_THAT(input_error(parse), Contains("rewards[0][1]: expected an entry [s, a, r]"));
  }
  SECTION("step list that is not an array") {
    document["expert"][0] = "0,1";
    CHECK_THAT(input_error(parse), Contains("expert[0]: expected a list of actions, got \"0,1\""));
  }
  SECTION("top-level list that is not an array") {
    document["initial"] = 0.5;
    CHECK_THAT(input_error(parse),
               Contains("inst.json: initial: expected a list of probabilities, got 0.5"));
  }
  SECTION("name that is not a string") {
    document["name"] = 7;
    CHECK_THAT(input_error(parse), Contains("inst.json: name: expected a string, got 7"));
  }
  SECTION("NaN built in memory") {
    document["initial"][0] = nan;
    CHECK_THAT(input_error(parse), Contains("initial[0]: expected a finite number"));
  }
  SECTION("infinity built in memory") {
    document["rewards"][0][0][2] = infinity;
    CHECK_THAT(input_error(parse), Contains("rewards[0][0][2]: expected a finite number"));
  }
  SECTION("parameters that are not an object") {
    document["parameters"] = {1, 2};
    CHECK_THAT(input_error(parse),
               Contains("inst.json: parameters: expected an object of numbers, got [1,2]"));
  }
  SECTION("parameter that is not a number") {
    document["parameters"]["seed"] = "0";
    CHECK_THAT(input_error(parse),
               Contains("inst.json: parameters.seed: expected a number, got \"0\""));
  }
}

TEST_CASE("read_instance names the file for malformed JSON and invalid values", "[io]") {
  const ScratchDirectory dir;
  const auto path = dir.path / "inst.json";
  const auto read = [&] { return ilgap::read_instance(path); };
  auto document = ilgap::instance_to_json(ilgap::build_mdp(stationary_spec()));

  SECTION("syntax error") {
    write_raw(path, "{\n  \"name\": \"x\",,\n}\n");
    const auto message = input_error(read);
    CHECK_THAT(message, Contains(path.string() + ": invalid JSON"));
    CHECK_THAT(message, Contains("line 2, column"));
  }
  SECTION("number overflow") {
    write_raw(path, "{\"initial\": [1e400]}");
    const auto message = input_error(read);
    CHECK_THAT(message, Contains(path.string() + ": invalid JSON"));
    CHECK_THAT(message, Contains("1e400"));
  }
  SECTION("type error") {
    document["horizon"] = "3";
    write_raw(path, document.dump());
    CHECK_THAT(input_error(read),
               Contains(path.string() + ": horizon: expected an integer, got \"3\""));
  }
  SECTION("row not summing to 1, from build_mdp") {
    document["transitions"][0][0][3] = 0.25;  // (0, 0) -> 0 was 0.5
    write_raw(path, document.dump());
    CHECK_THAT(input_error(read),
               Contains(path.string() + ": transitions[0]: row (state 0, action 0) sums to 0.75"));
  }
  SECTION("expert action out of range, from build_mdp") {
    document["expert"][0][1] = 5;
    write_raw(path, document.dump());
    CHECK_THAT(input_error(read),
               Contains(path.string() + ": expert[0][1]: action 5 out of range [0, 2)"));
  }
  SECTION("missing file") {
    CHECK_THAT(input_error(read), Contains(path.string() + ": cannot open"));
  }
}

namespace {

const std::string kHeader = "trajectory,t,state,action";
// Two expert trajectories of stationary_spec(): state 0,1,1 then 1,0,0.
const std::vector<std::string> kRows = {"0,0,0,0", "0,1,1,1", "0,2,1,1",
                                        "1,0,1,1", "1,1,0,0", "1,2,0,0"};

std::string csv(const std::vector<std::string>& rows, const std::string& newline = "\n") {
  std::string text = kHeader + newline;
  for (const auto& row : rows) text += row + newline;
  return text;
}

ilgap::Dataset expected_dataset() {
  return ilgap::Dataset(3, {0, 1, 1, 1, 0, 0}, {0, 1, 1, 1, 0, 0});
}

}  // namespace

TEST_CASE("dataset CSV round trip", "[io]") {
  const auto mdp = ilgap::build_mdp(stationary_spec());
  CHECK(ilgap::dataset_to_csv(expected_dataset()) == csv(kRows));
  CHECK(ilgap::parse_dataset(csv(kRows), mdp, "data.csv") == expected_dataset());

  const ScratchDirectory dir;
  ilgap::write_dataset(expected_dataset(), dir.path / "data.csv");
  CHECK(ilgap::read_dataset(dir.path / "data.csv", mdp) == expected_dataset());
}

TEST_CASE("dataset CSV accepts any row order, CRLF and a missing final newline", "[io]") {
  const auto mdp = ilgap::build_mdp(stationary_spec());
  const std::vector<std::string> shuffled = {kRows[4], kRows[2], kRows[0],
                                             kRows[5], kRows[3], kRows[1]};
  CHECK(ilgap::parse_dataset(csv(shuffled, "\r\n"), mdp, "data.csv") == expected_dataset());
  auto unterminated = csv(kRows);
  unterminated.pop_back();
  CHECK(ilgap::parse_dataset(unterminated, mdp, "data.csv") == expected_dataset());
}

TEST_CASE("dataset CSV rejects bad input naming file, line and value", "[io]") {
  const auto mdp = ilgap::build_mdp(stationary_spec());
  auto rows = kRows;
  const auto parse = [&] { return ilgap::parse_dataset(csv(rows), mdp, "data.csv"); };
  const auto parse_text = [&](std::string content) {
    return [&mdp, content] { return ilgap::parse_dataset(content, mdp, "data.csv"); };
  };

  SECTION("empty file") {
    CHECK_THAT(input_error(parse_text("")), Contains("data.csv: empty file"));
  }
  SECTION("header only") {
    CHECK_THAT(input_error(parse_text(kHeader + "\n")), Contains("data.csv: no data rows"));
  }
  SECTION("wrong header") {
    CHECK_THAT(input_error(parse_text("traj,t,state,action\n0,0,0,0\n")),
               Contains("data.csv: line 1: expected the header \"trajectory,t,state,action\", "
                        "got \"traj,t,state,action\""));
  }
  SECTION("extra column") {
    rows[1] = "0,1,1,1,7";
    CHECK_THAT(input_error(parse),
               Contains("data.csv: line 3: expected 4 fields (trajectory,t,state,action), got 5: "
                        "\"0,1,1,1,7\""));
  }
  SECTION("missing column") {
    rows[1] = "0,1,1";
    CHECK_THAT(input_error(parse), Contains("data.csv: line 3: expected 4 fields"));
    CHECK_THAT(input_error(parse), Contains("got 3"));
  }
  SECTION("blank line") {
    rows[2] = "";
    CHECK_THAT(input_error(parse), Contains("data.csv: line 4: expected 4 fields"));
  }
  SECTION("fractional value") {
    rows[1] = "0,1,1.5,1";
    CHECK_THAT(input_error(parse),
               Contains("data.csv: line 3: state: expected a non-negative integer, got \"1.5\""));
  }
  SECTION("empty value") {
    rows[5] = "1,2,0,";
    CHECK_THAT(input_error(parse),
               Contains("data.csv: line 7: action: expected a non-negative integer, got \"\""));
  }
  SECTION("word") {
    rows[0] = "x,0,0,0";
    CHECK_THAT(
        input_error(parse),
        Contains("data.csv: line 2: trajectory: expected a non-negative integer, got \"x\""));
  }
  SECTION("negative value") {
    rows[0] = "0,-1,0,0";
    CHECK_THAT(input_error(parse),
               Contains("data.csv: line 2: t: expected a non-negative integer, got \"-1\""));
  }
  SECTION("t out of range") {
    rows[2] = "0,3,1,1";
    CHECK_THAT(input_error(parse), Contains("data.csv: line 4: t 3 out of range [0, 3)"));
  }
  SECTION("duplicated pair") {
    rows.push_back("0,1,1,1");
    CHECK_THAT(input_error(parse), Contains("data.csv: line 8: duplicate row for trajectory 0, "
                                            "t 1 (first at line 3)"));
  }
  SECTION("missing pair inside a trajectory") {
    rows.erase(rows.begin() + 4);
    CHECK_THAT(input_error(parse), Contains("data.csv: trajectory 1 has no row for t 1"));
  }
  SECTION("missing last pair") {
    rows.pop_back();
    CHECK_THAT(input_error(parse), Contains("data.csv: trajectory 1 has no row for t 2"));
  }
  SECTION("trajectory index gap") {
    rows = {kRows[0], kRows[1], kRows[2], "2,0,1,1", "2,1,0,0", "2,2,0,0"};
    CHECK_THAT(input_error(parse), Contains("data.csv: line 5: trajectory 2 appears but "
                                            "trajectory 1 has no rows"));
  }
  SECTION("action that is not the expert's, from check_dataset_fits") {
    rows[4] = "1,1,0,1";
    const auto message = input_error(parse);
    CHECK_THAT(message, Contains("data.csv: trajectory 1, t 1"));
    CHECK_THAT(message, Contains("action 1"));
  }
  SECTION("state out of range, from check_dataset_fits") {
    rows[4] = "1,1,5,0";
    const auto message = input_error(parse);
    CHECK_THAT(message, Contains("data.csv: trajectory 1, t 1"));
    CHECK_THAT(message, Contains("state 5"));
  }
}

TEST_CASE("read_dataset names the file it cannot read", "[io]") {
  const ScratchDirectory dir;
  const auto mdp = ilgap::build_mdp(stationary_spec());
  const auto path = dir.path / "absent.csv";
  CHECK_THAT(input_error([&] { return ilgap::read_dataset(path, mdp); }),
             Contains(path.string() + ": cannot open"));
}

TEST_CASE("read_text_file reads bytes and rejects directories", "[io]") {
  const ScratchDirectory dir;
  write_raw(dir.path / "a.txt", "one\r\ntwo");
  CHECK(ilgap::read_text_file(dir.path / "a.txt") == "one\r\ntwo");
  CHECK_THAT(input_error([&] { return ilgap::read_text_file(dir.path); }),
             Contains(dir.path.string() + ": cannot read: is a directory"));
}

namespace {

// Caps the size of files this process may write, so that a write fails midway
// as it would on a full disk (root ignores permissions, not this limit).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);  // fail with EFBIG instead of dying
    auto capped = saved_;
    capped.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &capped);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = nullptr;
};

}  // namespace

TEST_CASE("write_file_atomically replaces the target or leaves it untouched", "[io]") {
  const ScratchDirectory dir;
  const auto target = dir.path / "out.txt";
  write_raw(target, "old content");

  SECTION("over an existing file") {
    ilgap::write_file_atomically(target, "new content");
    CHECK(ilgap::read_text_file(target) == "new content");
    CHECK(dir.entries() == 1);
  }
  SECTION("a write that fails midway") {
    std::string message;
    {
      const FileSizeLimit limit(4096);
      message = io_error([&] { ilgap::write_file_atomically(target, std::string(1 << 16, 'x')); });
    }
    CHECK_THAT(message, Contains(target.string() + ": cannot write"));
    CHECK(ilgap::read_text_file(target) == "old content");
    CHECK(dir.entries() == 1);
  }
  SECTION("into a directory that does not exist") {
    const auto missing = dir.path / "missing" / "out.txt";
    CHECK_THAT(io_error([&] { ilgap::write_file_atomically(missing, "x"); }),
               Contains(missing.string() + ": cannot write"));
    CHECK_FALSE(fs::exists(dir.path / "missing"));
    CHECK(ilgap::read_text_file(target) == "old content");
  }
  SECTION("onto a directory") {
    const auto directory = dir.path / "sub";
    fs::create_directory(directory);
    CHECK_THAT(input_error([&] { ilgap::write_file_atomically(directory, "x"); }),
               Contains(directory.string() + ": is a directory"));
    CHECK(fs::is_directory(directory));
    CHECK(dir.entries() == 2);
  }
}
