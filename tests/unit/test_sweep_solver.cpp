// The sweep's "lp_solver": "auto" resolves by choose_lp_solver's size rule
// (H·S·A ≤ kClpCells → CLP), every existing preset runs on CLP, and the
// setting is stamped in sweep.json and summary.json.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/staircase_ipm.hpp"
#include "ilgap/sweep_config.hpp"

using namespace ilgap;
using namespace ilgap::test;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

const std::filesystem::path kPresets = std::filesystem::path(ILGAP_SOURCE_DIR) / "benches/sweeps";

LpSolverKind solver_of(const SweepConfig& config, const SweepCell& cell) {
  return cell_lp_solver(config, build_mdp(grid_instance(config.grids[cell.grid], cell.parameters)));
}

}  // namespace

TEST_CASE("auto picks CLP up to kClpCells occupancy columns and the staircase IPM beyond",
          "[sweep]") {
  const auto config = parse_sweep_config(
      {{"name", "s"},
       {"seed", 1},
       {"trials", 1},
       {"estimators", {"mm"}},
       {"grids", {{{"instance", "bc-lower-bound"}, {"states", 5}, {"horizons", {100, 101}},
                   {"n", {10}}}}}},
      "test.json");
  CHECK(config.lp_solver == "auto");
  CHECK(config.document["lp_solver"] == "auto");
  const auto cells = sweep_cells(config);
  REQUIRE(cells.size() == 2);
  CHECK(100 * 5 * 2 == kClpCells);
  CHECK(solver_of(config, cells[0]) == LpSolverKind::clp);  // H·S·A = 1000
  CHECK(solver_of(config, cells[1]) != LpSolverKind::clp);  // 1010
  auto pinned = config.document;
  pinned["lp_solver"] = "clp";
  CHECK(solver_of(parse_sweep_config(pinned, "pinned.json"), cells[1]) == LpSolverKind::clp);
  pinned["lp_solver"] = "simplex";
  CHECK_THROWS_WITH(parse_sweep_config(pinned, "pinned.json"),
                    Contains("pinned.json: lp_solver: 'simplex' is not auto, clp"));
}

TEST_CASE("every cell of the existing presets runs MM and RE on CLP", "[sweep]") {
  for (const char* name : {"quick", "paper", "re-lower-bound", "section2"}) {
    INFO(name);
    const auto config = load_sweep_config(name, kPresets);
    for (const auto& cell : sweep_cells(config))
      CHECK(solver_of(config, cell) == LpSolverKind::clp);
  }
  // re-lower-bound pins CLP: its H = 128 cells (S·A·H = 1024) are past auto's crossover.
  auto config = load_sweep_config("re-lower-bound", kPresets);
  CHECK(config.lp_solver == "clp");
  config.lp_solver = "auto";
  const auto cells = sweep_cells(config);
  CHECK(solver_of(config, cells.back()) != LpSolverKind::clp);
}

TEST_CASE("a sweep on the staircase IPM records its solver in sweep.json and summary.json",
          "[sweep]") {
  TempDir dir("lp-solver");
  const auto path = dir / "config.json";
  std::ofstream(path) << json{{"name", "ipm"},
                              {"seed", 2},
                              {"trials", 3},
                              {"estimators", {"mm", "re"}},
                              {"lp_solver", "staircase-ipm"},
                              {"grids",
                               {{{"instance", "mm-lower-bound"},
                                 {"horizons", {8}},
                                 {"n", {25, 100}}}}}}
                             .dump();
  REQUIRE(run_ilgap("sweep " + quoted(path) + " -q --threads 1 --out " + quoted(dir / "out"))
              .exit_code == 0);
  const auto stamp = json::parse(slurp(dir / "out" / "sweep.json"));
  CHECK(stamp["config"]["lp_solver"] == "staircase-ipm");
  const auto summary = json::parse(slurp(dir / "out" / "summary.json"));
  CHECK(summary["lp_solver"]["setting"] == "staircase-ipm");
  REQUIRE(summary["lp_solver"]["cells"].size() == 2);
  CHECK(summary["lp_solver"]["cells"][1]["solver"] == "staircase-ipm");
}
