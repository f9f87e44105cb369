// Sweeps: identical trials.csv for any thread count and after any
// interruption followed by --resume; configuration errors name the field.
#include <csignal>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"

using Catch::Matchers::Contains;
using ilgap::test::run_ilgap;
using ilgap::test::slurp;
using ilgap::test::TempDir;

namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// A sweep big enough to be interrupted mid-run (a few seconds on one thread).
void write_config(const std::filesystem::path& path, int trials) {
  const nlohmann::json config = {
      {"name", "resume-test"}, {"seed", 5}, {"trials", trials},
      {"estimators", {"bc", "mm", "re"}},
      {"grids", {{{"instance", "bc-lower-bound"}, {"horizons", {10, 30}}, {"n", {50, 400}}},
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
  // Cut inside the header, at a line boundary, inside a line and inside a trial's rows.
  const std::size_t header_end = full.find('\n') + 1;
  const std::size_t third_line = full.find('\n', full.find('\n', header_end) + 1) + 1;
  for (const std::size_t cut : {std::size_t{5}, header_end, header_end + 17, third_line,
                                full.size() / 2, full.size() - 3}) {
    INFO("cut at byte " << cut);
    const auto out = dir / ("cut" + std::to_string(cut));
    std::filesystem::create_directories(out);
    std::filesystem::copy_file(dir / "full" / "sweep.json", out / "sweep.json");
    std::ofstream(out / "trials.csv", std::ios::binary) << full.substr(0, cut);
    const auto run = run_ilgap("sweep quick -q --resume --out " + quoted(out));
    REQUIRE(run.exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
  }
}

TEST_CASE("a sweep killed with SIGKILL and resumed ends with the same trials.csv", "[sweep]") {
  TempDir dir("kill");
  const auto config = dir / "config.json";
  write_config(config, 40);
  REQUIRE(run_ilgap("sweep " + quoted(config) + " -q --threads 2 --out " + quoted(dir / "full")).exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  for (const char* delay : {"0.05", "0.3", "0.8"}) {
    INFO("killed after " << delay << " s");
    const auto out = dir / (std::string("killed") + delay);
    const std::string command = "timeout -s KILL " + std::string(delay) + " " + ILGAP_BINARY +
                                " sweep " + quoted(config) + " -q --threads 2 --out " + quoted(out) +
                                " >/dev/null 2>&1";
    (void)std::system(command.c_str());
    const auto resumed = run_ilgap("sweep " + quoted(config) + " -q --resume --threads 1 --out " + quoted(out));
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
  const auto mixed = run_ilgap("sweep " + quoted(config) + " -q --resume --out " + quoted(dir / "a"));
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
  const nlohmann::json base = {{"name", "x"}, {"seed", 1}, {"trials", 2}, {"estimators", {"bc"}},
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
