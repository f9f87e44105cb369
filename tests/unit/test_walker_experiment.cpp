// ilgap walker experiment (the MuJoCo grid of BC, MM and RE): the quick preset
// end to end, the same files for any thread count and after an interruption
// followed by --resume, the summary against trials.csv, and the refusals.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/cut_sweep.hpp"
#include "../support/run.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/data_dir.hpp"
#include "ilgap/walker_checkpoints.hpp"
#include "ilgap/walker_commands.hpp"
#include "ilgap/walker_presets.hpp"

using Catch::Matchers::Contains;
using namespace ilgap::test;

namespace {

// The quick preset (Hopper, H = 40, one game round) with 3 seeds x 2 N: a
// second or two on one thread.
std::string quick(const std::filesystem::path& out, const std::string& flags) {
  return "walker experiment quick --seeds 3 --ns 4,6 --no-plot --quiet " + flags + " --out " +
         quoted(out);
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The column `name` of a CSV text.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  const ilgap::CsvTable table = ilgap::parse_csv(csv, "trials.csv");
  const std::size_t index = table.column(name, "trials.csv");
  std::vector<std::string> values;
  for (const auto& record : table.records) values.push_back(record.fields[index]);
  return values;
}

}  // namespace

TEST_CASE("every shipped walker preset parses and finds its models and experts",
          "[walkers][mujoco]") {
  const auto dir = ilgap::preset_dir() / "walkers";
  std::size_t presets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path().string());
    const ilgap::WalkerPreset preset = ilgap::load_walker_preset(entry.path().string(), dir);
    const ilgap::WalkerGridSetup grid =
        ilgap::make_walker_grid(preset, entry.path().stem().string(), 0.1, 0);
    CHECK(grid.cells.size() == preset.grid().size());
    ++presets;
  }
  CHECK(presets >= 6);  // paper, quick, sac-pilot, scratch-noisy, scratch-paper, scratch-quick
}

TEST_CASE("walker experiment --demonstrations fixed: every seed's D is the first N of one pool",
          "[walkers][cli][mujoco]") {
  TempDir dir("walker-fixed-demos");
  REQUIRE(run_ilgap(quick(dir / "fixed", "--demonstrations fixed")).exit_code == 0);
  REQUIRE(run_ilgap(quick(dir / "fresh", "")).exit_code == 0);
  const std::string fixed = slurp(dir / "fixed" / "trials.csv"),
                    fresh = slurp(dir / "fresh" / "trials.csv");
  // D's mean return (value_d) per row: rows are seed-major, N = 4 then 6.
  const auto d_fixed = column(fixed, "value_d"), d_fresh = column(fresh, "value_d");
  REQUIRE(d_fixed.size() == 6);
  for (std::size_t seed = 1; seed < 3; ++seed)
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(d_fixed[2 * seed + k] == d_fixed[k]);
      CHECK(d_fresh[2 * seed + k] != d_fresh[k]);
    }
  // Seed 0 draws the pool itself, so its rows are the fresh run's.
  CHECK(d_fixed[0] == d_fresh[0]);
  CHECK(d_fixed[1] == d_fresh[1]);
  CHECK_THAT(slurp(dir / "fixed" / "sweep.json"), Contains("\"demonstrations\": \"fixed\""));
  CHECK_THAT(slurp(dir / "fresh" / "sweep.json"), !Contains("\"demonstrations\""));
  CHECK(run_ilgap(quick(dir / "bad", "--demonstrations reused")).exit_code != 0);
}

TEST_CASE(
    "the walker experiment's quick preset: same files for 1 and 2 threads, a summary of its trials",
    "[walkers][cli][mujoco]") {
  TempDir dir("walker-experiment");
  REQUIRE(run_ilgap(quick(dir / "one", "--threads 1")).exit_code == 0);
  REQUIRE(run_ilgap(quick(dir / "two", "--threads 2")).exit_code == 0);
  const std::string trials = slurp(dir / "one" / "trials.csv"),
                    curves = slurp(dir / "one" / "curves.csv");
  CHECK(lines(trials) == 1 + 3 * 2);          // header + seeds x N
  CHECK(lines(curves) == 1 + 3 * 2 * 5 * 2);  // ... x 5 games x (1 round + BC's)
  CHECK(lines(slurp(dir / "one" / "timings.csv")) == 1 + 3 * 2);
  CHECK(slurp(dir / "two" / "trials.csv") == trials);
  CHECK(slurp(dir / "two" / "curves.csv") == curves);
  CHECK(slurp(dir / "two" / "summary.json") == slurp(dir / "one" / "summary.json"));
  // Table datasplit's rule |D1| = N - 2 (quick's Hopper, standard variant).
  const auto n1 = column(trials, "n1");
  CHECK(n1 == std::vector<std::string>{"2", "4", "2", "4", "2", "4"});

  // summary.json's means and stds are those of trials.csv's returns per N.
  const auto summary = nlohmann::json::parse(slurp(dir / "one" / "summary.json"));
  CHECK(summary["kind"] == "walker-experiment");
  REQUIRE(summary["cells"].size() == 1);
  const auto& cell = summary["cells"][0];
  CHECK(cell["env"] == "hopper");
  CHECK(cell["expert_return"]["mean"].get<double>() > 40.0);  // alive for H = 40 steps
  const auto ns = column(trials, "n");
  for (const std::string est : {"bc", "mm", "re_exp", "re_rnd", "re_var", "re_max"}) {
    INFO(est);
    const auto values = column(trials, est + "_return");
    REQUIRE(cell["returns"][est].size() == 2);
    for (const auto& entry : cell["returns"][est]) {
      std::vector<double> x;
      for (std::size_t i = 0; i < values.size(); ++i)
        if (std::stoi(ns[i]) == entry["n"].get<int>()) x.push_back(std::stod(values[i]));
      REQUIRE(x.size() == 3);
      const double mean = (x[0] + x[1] + x[2]) / 3;
      double ss = 0;
      for (const double v : x) ss += (v - mean) * (v - mean);
      CHECK(entry["mean"].get<double>() == Approx(mean).epsilon(1e-12));
      CHECK(entry["std"].get<double>() == Approx(std::sqrt(ss / 2)).epsilon(1e-9).margin(1e-12));
      CHECK(entry["seeds"] == 3);
    }
  }
  // The paired difference RE-MAX − MM per N over the 3 seeds, by hand: mean,
  // sd and the 95% interval with t_{0.975, 2} = 4.302653.
  const auto mm = column(trials, "mm_return"), re_max = column(trials, "re_max_return");
  const nlohmann::json* paired = nullptr;
  for (const auto& comparison : cell["paired"])
    if (comparison["minuend"] == "re_max" && comparison["subtrahend"] == "mm") paired = &comparison;
  REQUIRE(paired != nullptr);
  REQUIRE((*paired)["by_n"].size() == 2);
  for (const auto& entry : (*paired)["by_n"]) {
    std::vector<double> d;
    for (std::size_t i = 0; i < mm.size(); ++i)
      if (std::stoi(ns[i]) == entry["n"].get<int>())
        d.push_back(std::stod(re_max[i]) - std::stod(mm[i]));
    REQUIRE(d.size() == 3);
    const double mean = (d[0] + d[1] + d[2]) / 3;
    double ss = 0;
    for (const double v : d) ss += (v - mean) * (v - mean);
    const double half = 4.302653 * std::sqrt(ss / 2) / std::sqrt(3.0);
    CHECK(entry["df"] == 2);
    CHECK(entry["mean"].get<double>() == Approx(mean).margin(1e-9));
    CHECK(entry["ci95"][1].get<double>() == Approx(mean + half).epsilon(1e-6).margin(1e-9));
  }
  REQUIRE(summary["claims"].size() == 3);  // quick has a standard cell only
  CHECK(summary["claims"][0]["comparisons"].size() == 2);
  CHECK(summary["claims"][1]["verdict"] == "undecided");
  CHECK_THAT(slurp(dir / "one" / "summary.md"), Contains("## The paper's claims"));
  // prefix.csv: per trial each oracle's correlation with M_EXP (1 for M_EXP
  // itself) and a histogram of P_t whose shares sum to 1 and whose mean (bin
  // centres) is trials.csv's prefix_mean within half a bin.
  const std::string prefix = slurp(dir / "one" / "prefix.csv");
  CHECK(lines(prefix) == 1 + 3 * 2);
  CHECK(slurp(dir / "two" / "prefix.csv") == prefix);
  for (const std::string oracle : {"exp", "rnd", "var", "max"}) {
    INFO(oracle);
    const auto correlation = column(prefix, "correlation_" + oracle);
    const auto prefix_mean = column(trials, "prefix_mean_" + oracle);
    for (std::size_t row = 0; row < correlation.size(); ++row) {
      const double r = std::stod(correlation[row]);
      if (oracle == "exp") CHECK(r == Approx(1.0));
      CHECK(std::abs(r) <= 1.0 + 1e-12);
      double total = 0, mean = 0;
      for (int b = 0; b < 20; ++b) {
        const double share =
            std::stod(column(prefix, "prefix_" + oracle + "_" + std::to_string(b))[row]);
        total += share;
        mean += share * (b + 0.5) / 20;
      }
      CHECK(total == Approx(1.0).epsilon(1e-9));
      CHECK(mean == Approx(std::stod(prefix_mean[row])).margin(0.025 + 1e-9));
    }
  }
  // --summary-only recomputes the same summary.json from the files, running
  // no trial (trials.csv untouched); another configuration is refused.
  const std::string summary_text = slurp(dir / "one" / "summary.json");
  std::filesystem::remove(dir / "one" / "summary.json");
  REQUIRE(run_ilgap(quick(dir / "one", "--summary-only")).exit_code == 0);
  CHECK(slurp(dir / "one" / "summary.json") == summary_text);
  CHECK(slurp(dir / "one" / "trials.csv") == trials);
  const auto other_config = run_ilgap(quick(dir / "one", "--summary-only --seed 3"));
  CHECK(other_config.exit_code == 2);
  const auto nothing = run_ilgap(quick(dir / "none", "--summary-only"));
  CHECK(nothing.exit_code == 2);
  CHECK_THAT(nothing.err, Contains("no trials.csv"));
  // ilgap plot draws the walker figures (not the sweeps' theory figures).
  const auto plot = run_ilgap("plot " + quoted(dir / "one") + " --out " + quoted(dir / "fig"));
  REQUIRE(plot.exit_code == 0);
  CHECK(std::filesystem::exists(dir / "fig" / "walker-returns-hopper.png"));
  CHECK(std::filesystem::exists(dir / "fig" / "walker-curves-hopper-standard-n4.png"));
  CHECK(std::filesystem::exists(dir / "fig" / "walker-curves-hopper-standard-n6.png"));
  CHECK(std::filesystem::exists(dir / "fig" / "walker-oracles-hopper.png"));
  CHECK_FALSE(std::filesystem::exists(dir / "fig" / "lemma7.png"));
  // The caption names the seeds per cell: the grid's count, or the range of a
  // preset's own cells.
  CHECK_THAT(slurp(dir / "fig" / "walker-returns-hopper.txt"), Contains("3 seeds per cell"));
  auto with_cells = nlohmann::json::parse(slurp(dir / "one" / "summary.json"));
  with_cells["config"]["cells"] = nlohmann::json::parse(
      R"([{"env": "hopper", "variant": "standard", "ns": [4, 6], "seeds": 3},
          {"env": "hopper", "variant": "noisy", "ns": [4, 6], "seeds": 2}])");
  std::filesystem::create_directories(dir / "cells");
  std::ofstream(dir / "cells" / "summary.json") << with_cells.dump();
  std::filesystem::copy_file(dir / "one" / "curves.csv", dir / "cells" / "curves.csv");
  std::filesystem::copy_file(dir / "one" / "prefix.csv", dir / "cells" / "prefix.csv");
  const auto cells_plot =
      run_ilgap("plot " + quoted(dir / "cells") + " --out " + quoted(dir / "fig3"));
  REQUIRE(cells_plot.exit_code == 0);
  CHECK_THAT(slurp(dir / "fig3" / "walker-returns-hopper.txt"), Contains("2–3 seeds per cell"));
  std::string broken = slurp(dir / "one" / "summary.json");
  broken.replace(broken.find("\"returns\""), 9, "\"rutrens\"");
  std::ofstream(dir / "one" / "summary.json") << broken;
  const auto bad_plot = run_ilgap("plot " + quoted(dir / "one") + " --out " + quoted(dir / "fig2"));
  CHECK(bad_plot.exit_code == 2);
  CHECK_THAT(bad_plot.err, Contains("summary.json"));
  // Another base seed gives other demonstrations: the comparisons above can fail.
  REQUIRE(run_ilgap(quick(dir / "other", "--seed 7")).exit_code == 0);
  CHECK(slurp(dir / "other" / "trials.csv") != trials);
  // The games' measurement budget is part of the configuration and of the curves.
  REQUIRE(run_ilgap(quick(dir / "rollouts", "--rollouts 3")).exit_code == 0);
  const auto stamp = nlohmann::json::parse(slurp(dir / "rollouts" / "sweep.json"));
  CHECK(stamp["config"]["game"]["rollouts"] == 3);
  CHECK(slurp(dir / "rollouts" / "curves.csv") != curves);
}

TEST_CASE("a walker experiment cut or killed and resumed ends with the same files",
          "[walkers][cli][mujoco]") {
  TempDir dir("walker-resume");
  REQUIRE(run_ilgap(quick(dir / "full", "--threads 2")).exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv"),
                    curves = slurp(dir / "full" / "curves.csv");
  const std::string summary = slurp(dir / "full" / "summary.json");
  const std::string prefix = slurp(dir / "full" / "prefix.csv");
  const auto lines = [](const std::string& text, std::size_t end) {
    return static_cast<std::size_t>(std::count(text.begin(), text.begin() + end, '\n'));
  };
  // The end of `text`'s first `count` lines.
  const auto line_end = [](const std::string& text, std::size_t count) {
    std::size_t end = 0;
    for (; count > 0; --count) end = text.find('\n', end) + 1;
    return end;
  };
  const std::size_t prefix_header_end = line_end(prefix, 1);
  for (const std::size_t cut : cut_positions(full)) {
    INFO("trials.csv cut at byte " << cut);
    const auto out = dir / ("cut" + std::to_string(cut));
    write_cut_sweep(dir / "full", full, cut, out);
    // curves.csv is written before its trial's row: it may run ahead of trials.csv.
    std::ofstream(out / "curves.csv", std::ios::binary) << curves;
    // prefix.csv as a resume after the first trial started it over: it lacks
    // that trial's row and has the others' up to the cut.
    const std::size_t rows_done = std::max<std::size_t>(lines(full, cut), 1) - 1;
    const std::size_t from = rows_done > 0 ? line_end(prefix, 2) : prefix_header_end;
    std::ofstream(out / "prefix.csv", std::ios::binary)
        << prefix.substr(0, prefix_header_end)
        << prefix.substr(from, rows_done > 0 ? line_end(prefix, rows_done + 1) - from : 0);
    REQUIRE(run_ilgap(quick(out, "--resume --threads 2")).exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
    CHECK(slurp(out / "curves.csv") == curves);
    CHECK(slurp(out / "summary.json") == summary);
    CHECK(slurp(out / "prefix.csv") == prefix.substr(0, prefix_header_end) + prefix.substr(from));
  }
  for (const double delay : {0.2, 0.6}) {
    INFO("killed after " << delay << " s");
    const auto out = dir / ("killed" + std::to_string(delay));
    ilgap::test::run_ilgap_killed_after(delay, quick(out, "--threads 2"));
    REQUIRE(run_ilgap(quick(out, "--resume --threads 1")).exit_code == 0);
    CHECK(slurp(out / "trials.csv") == full);
    CHECK(slurp(out / "curves.csv") == curves);
    CHECK(slurp(out / "summary.json") == summary);
  }
}

TEST_CASE("a kept game reads back exactly, and a resumed trial plays only the games not kept",
          "[walkers][cli][mujoco]") {
  TempDir dir("walker-games");
  const ilgap::WalkerGameCheckpoints kept(dir.path(), "hopper", "standard", 4, 0,
                                          {"mm", "re_max", "re_max_code"});
  const ilgap::WalkerGameStore store = kept.store();
  CHECK_FALSE(store.load(0).has_value());
  // Values whose shortest decimal forms are long or extreme.
  ilgap::WalkerGameOutcome awkward{0.1 + 0.2,
                                   5e-324,
                                   -0.0,
                                   1.7976931348623157e308,
                                   1.0 / 3.0,
                                   {2.0 / 3.0, 1e-17},
                                   {{0, 0, 0.7, -12.5, 0}, {1, 80, 1e-300, 3.0, 4.25}}};
  store.save(1, awkward);
  const auto back = store.load(1);
  REQUIRE(back.has_value());
  CHECK(back->game_return == awkward.game_return);
  CHECK(back->moment_distance == awkward.moment_distance);
  CHECK(back->start_moment_distance == 0.0);
  CHECK(std::signbit(back->start_moment_distance));
  CHECK(back->average_return == awkward.average_return);
  CHECK(back->average_moment_distance == awkward.average_moment_distance);
  CHECK(back->oracle.mu == awkward.oracle.mu);
  CHECK(back->oracle.beta == awkward.oracle.beta);
  REQUIRE(back->curve.size() == 2);
  CHECK(back->curve[1].env_steps == 80);
  CHECK(back->curve[1].moment_distance == 1e-300);
  CHECK(back->curve[1].discriminator_norm == 4.25);
  // A value JSON cannot hold is not kept: that game is played again.
  awkward.moment_distance = std::nan("");
  store.save(2, awkward);
  CHECK_FALSE(store.load(2).has_value());
  kept.remove();
  CHECK_FALSE(std::filesystem::exists(dir / "games" / "hopper-standard-n4-seed0"));

  // A run whose only trial stopped after its first game, planted with a
  // return no game plays: the resumed row takes the kept game and plays
  // the other two as an uninterrupted run does.
  const auto run = [&](const std::filesystem::path& out, const std::string& flags) {
    return run_ilgap("walker experiment scratch-quick --seeds 1 --no-plot --quiet " + flags +
                     " --out " + quoted(out));
  };
  REQUIRE(run(dir / "full", "").exit_code == 0);
  const std::string full = slurp(dir / "full" / "trials.csv");
  const auto out = dir / "cut";
  write_cut_sweep(dir / "full", full, full.find('\n') + 1, out);
  const ilgap::WalkerGameCheckpoints planted(out, "hopper", "standard", 4, 0,
                                             {"mm", "re_max", "re_max_code"});
  planted.store().save(
      0, {12345.5, 0.25, 1.5, 678.25, 0.125, {}, {{0, 0, 1.5, 1, 0}, {1, 7, 0.25, 2, 3}}});
  REQUIRE(run(out, "--resume").exit_code == 0);
  const std::string resumed = slurp(out / "trials.csv");
  CHECK(column(resumed, "mm_return") == std::vector<std::string>{"12345.5"});
  CHECK(column(resumed, "mm_avg_return") == std::vector<std::string>{"678.25"});
  for (const std::string other : {"re_max_return", "re_max_ipm", "re_max_code_return", "bc_return"})
    CHECK(column(resumed, other) == column(full, other));
  CHECK_THAT(slurp(out / "curves.csv"), Contains("hopper,standard,4,0,mm,1,7,0.25,2\n"));
  CHECK_FALSE(std::filesystem::exists(out / "games"));

  // A kept game that is not one is refused, naming the file and the field.
  const auto bad = dir / "bad";
  write_cut_sweep(dir / "full", full, full.find('\n') + 1, bad);
  const ilgap::WalkerGameCheckpoints broken(bad, "hopper", "standard", 4, 0,
                                            {"mm", "re_max", "re_max_code"});
  broken.store().save(0, {1, 1, 1, 1, 1, {}, {{0, 0, 1, 1, 0}}});
  const auto file = bad / "games" / "hopper-standard-n4-seed0" / "mm.json";
  std::string text = slurp(file);
  const std::string ipm = "\"ipm\":1.0";
  REQUIRE(text.find(ipm) != std::string::npos);
  text.replace(text.find(ipm), ipm.size(), "\"ipm\":\"x\"");
  std::ofstream(file, std::ios::binary) << text;
  const auto refused = run(bad, "--resume");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Contains(file.string()) && Contains("ipm"));
}

TEST_CASE("ilgap walker experiment refuses bad input, overwriting, and another configuration",
          "[walkers][cli][mujoco]") {
  TempDir dir("walker-refuse");
  const auto preset = run_ilgap("walker experiment huge --no-plot --out " + quoted(dir / "x"));
  CHECK(preset.exit_code == 2);
  CHECK_THAT(preset.err, Contains("huge"));
  const auto variant =
      run_ilgap("walker experiment quick --variants sideways --no-plot --out " + quoted(dir / "x"));
  CHECK(variant.exit_code == 2);
  CHECK_THAT(variant.err, Contains("sideways"));
  const auto n = run_ilgap("walker experiment quick --ns 1 --no-plot --out " + quoted(dir / "x"));
  CHECK(n.exit_code == 2);
  CHECK_THAT(n.err, Contains("--ns"));
  CHECK_FALSE(std::filesystem::exists(dir / "x"));

  REQUIRE(run_ilgap(quick(dir / "a", "")).exit_code == 0);
  const std::string before = slurp(dir / "a" / "trials.csv");
  const auto again = run_ilgap(quick(dir / "a", ""));
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("--resume"));
  const auto other = run_ilgap(quick(dir / "a", "--resume --seed 5"));
  CHECK(other.exit_code == 2);
  CHECK_THAT(other.err, Contains("different sweep configuration"));
  // A row of another seed at a position is refused, not kept.
  std::string swapped = before;
  const auto first = swapped.find("\nhopper,standard,4,2,0,") + 1;
  REQUIRE(first != 0);
  swapped.replace(first, 22, "hopper,standard,4,2,9,");
  std::ofstream(dir / "a" / "trials.csv", std::ios::binary) << swapped;
  const auto foreign = run_ilgap(quick(dir / "a", "--resume"));
  CHECK(foreign.exit_code == 2);
  CHECK_THAT(foreign.err, Contains("line 2"));
  CHECK(slurp(dir / "a" / "trials.csv") == swapped);
}

TEST_CASE(
    "walker experiment presets are JSON files: a copy given by path runs the same, bad fields are "
    "named",
    "[walkers][cli][mujoco]") {
  TempDir dir("walker-presets");
  const std::filesystem::path source =
      std::filesystem::path(ILGAP_SOURCE_DIR) / "benches/sweeps/walkers/quick.json";
  nlohmann::json preset = nlohmann::json::parse(slurp(source));
  std::ofstream(dir / "copy.json") << preset.dump(1);
  REQUIRE(run_ilgap(quick(dir / "named", "")).exit_code == 0);
  const std::string by_path = "walker experiment " + quoted(dir / "copy.json") +
                              " --seeds 3 --ns 4,6 --no-plot --quiet --out " + quoted(dir / "path");
  REQUIRE(run_ilgap(by_path).exit_code == 0);
  CHECK(slurp(dir / "path" / "trials.csv") == slurp(dir / "named" / "trials.csv"));
  // The file's values are used: another horizon gives other trials.
  preset["horizon"] = 30;
  std::ofstream(dir / "short.json") << preset.dump(1);
  REQUIRE(run_ilgap("walker experiment " + quoted(dir / "short.json") +
                    " --seeds 3 --ns 4,6 --no-plot --quiet --out " + quoted(dir / "short"))
              .exit_code == 0);
  CHECK(slurp(dir / "short" / "trials.csv") != slurp(dir / "named" / "trials.csv"));

  const auto refused = [&](const std::string& name, const nlohmann::json& document) {
    std::ofstream(dir / (name + ".json")) << document.dump(1);
    return run_ilgap("walker experiment " + quoted(dir / (name + ".json")) +
                     " --no-plot --quiet --out " + quoted(dir / name));
  };
  nlohmann::json typo = nlohmann::json::parse(slurp(source));
  typo["horizion"] = 40;
  const auto unknown = refused("typo", typo);
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Contains("horizion"));
  nlohmann::json bad = nlohmann::json::parse(slurp(source));
  bad["game"]["top"] = 3;  // more than its 1 direction
  const auto top = refused("top", bad);
  CHECK(top.exit_code == 2);
  CHECK_THAT(top.err, Contains("game.top"));
  bad = nlohmann::json::parse(slurp(source));
  bad["bc"]["features"] = "cubic";
  const auto features = refused("features", bad);
  CHECK(features.exit_code == 2);
  CHECK_THAT(features.err, Contains("bc.features"));
  CHECK_FALSE(std::filesystem::exists(dir / "typo"));
}

namespace {

// The scratch-quick preset (Hopper, H = 40, three rounds of games from scratch).
std::string scratch_quick(const std::filesystem::path& out, const std::string& flags) {
  return "walker experiment scratch-quick --seeds 3 --no-plot --quiet " + flags + " --out " +
         quoted(out);
}

}  // namespace

TEST_CASE(
    "games from scratch: same files for 1 and 2 threads and after a kill and --resume, with the "
    "final iterate, the average and the calibrated oracle in trials.csv",
    "[walkers][cli][mujoco]") {
  TempDir dir("walker-scratch");
  REQUIRE(run_ilgap(scratch_quick(dir / "one", "--threads 1")).exit_code == 0);
  REQUIRE(run_ilgap(scratch_quick(dir / "two", "--threads 2")).exit_code == 0);
  const std::string trials = slurp(dir / "one" / "trials.csv"),
                    curves = slurp(dir / "one" / "curves.csv"),
                    summary = slurp(dir / "one" / "summary.json");
  CHECK(slurp(dir / "two" / "trials.csv") == trials);
  CHECK(slurp(dir / "two" / "curves.csv") == curves);
  CHECK(slurp(dir / "two" / "summary.json") == summary);
  CHECK(lines(trials) == 1 + 3);                // header + 3 seeds x N = 4
  CHECK(lines(curves) == 1 + 3 * 3 * (3 + 1));  // ... x 3 games x (3 rounds + the start)
  // The returned policy is the final iterate: its IPM is the last round's.
  const ilgap::CsvTable table = ilgap::parse_csv(curves, "curves.csv");
  const std::size_t ipm = table.column("ipm", "curves.csv"),
                    round = table.column("round", "curves.csv"),
                    estimator = table.column("estimator", "curves.csv");
  std::vector<std::string> last_ipm;
  for (const auto& r : table.records)
    if (r.fields[estimator] == "mm" && r.fields[round] == "3") last_ipm.push_back(r.fields[ipm]);
  CHECK(column(trials, "mm_ipm") == last_ipm);
  // The start is the zero policy, the same for every game of a trial.
  CHECK(column(trials, "mm_start_ipm") != column(trials, "mm_ipm"));
  for (const std::string g : {"re_max", "re_max_code"}) {
    INFO(g);
    for (const auto& mu : column(trials, g + "_mu")) CHECK(std::stod(mu) > 0);
    for (const auto& beta : column(trials, g + "_beta")) CHECK(std::stod(beta) > 0);
    CHECK(column(trials, g + "_avg_return").size() == 3);
  }
  // The two targets differ (D1/D2 split, weights): so do their calibrations.
  CHECK(column(trials, "re_max_mu") != column(trials, "re_max_code_mu"));
  const auto stamp = nlohmann::json::parse(slurp(dir / "one" / "sweep.json"));
  CHECK(stamp["config"]["game"]["start"] == "scratch");
  CHECK(stamp["config"]["game"]["output"] == "final");
  // From BC, the same preset plays other games.
  REQUIRE(run_ilgap(scratch_quick(dir / "bc", "--start bc")).exit_code == 0);
  CHECK(slurp(dir / "bc" / "trials.csv") != trials);
  // --re-target code turns every RE game into the code target's.
  REQUIRE(run_ilgap(scratch_quick(dir / "code", "--re-target code")).exit_code == 0);
  const std::string code_header = slurp(dir / "code" / "trials.csv").substr(0, 2000);
  CHECK(code_header.find("re_max_code_return") != std::string::npos);
  CHECK(code_header.find("re_max_return") == std::string::npos);
  for (const double delay : {0.3, 0.8}) {
    INFO("killed after " << delay << " s");
    const auto out = dir / ("killed" + std::to_string(delay));
    ilgap::test::run_ilgap_killed_after(delay, scratch_quick(out, "--threads 2"));
    REQUIRE(run_ilgap(scratch_quick(out, "--resume --threads 1")).exit_code == 0);
    CHECK(slurp(out / "trials.csv") == trials);
    CHECK(slurp(out / "curves.csv") == curves);
    CHECK(slurp(out / "summary.json") == summary);
  }
}
