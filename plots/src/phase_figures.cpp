// The walkers' phase portrait (plots.hpp: plot_phase_portrait) from phase.csv.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/figure.hpp"
#include "ilgap/io.hpp"
#include "ilgap/plots.hpp"
#include "ilgap/walker_experiment.hpp"

namespace ilgap {

namespace {

struct PhaseRow {
  std::string panel;
  double weight = 0;
  std::array<double, 4> obs{};  // theta_st, theta_sw, omega_st, omega_sw
};

std::vector<PhaseRow> read_phase_csv(const std::filesystem::path& path) {
  // The compass walker's four observations first; a walker with more has more columns.
  const std::string columns = std::string(kPhaseColumns) + ",obs_0,obs_1,obs_2,obs_3";
  const CsvTable csv = parse_csv(read_text_file(path), path.string());
  const auto& header = csv.header;
  if (header.size() < 8 || !std::equal(header.begin(), header.begin() + 8,
                                       split_csv_record(columns, path.string(), 1).begin()))
    throw InputError(
        fmt::format("{}: line 1: expected the header {}[,obs_4,...]", path.string(), columns));
  std::vector<PhaseRow> rows;
  for (const CsvRecord& record : csv.records) {
    const auto& cells = record.fields;
    const std::size_t number = record.line;
    PhaseRow row;
    row.panel = cells[0];
    try {
      row.weight = std::stod(cells[3]);
      for (std::size_t i = 0; i < 4; ++i) row.obs[i] = std::stod(cells[4 + i]);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: line {}: not a number", path.string(), number));
    }
    if (row.panel != "demos" && row.panel != "bc" && row.panel != "d2" && row.panel != "re")
      throw InputError(
          fmt::format("{}: line {}: unknown panel '{}'", path.string(), number, row.panel));
    rows.push_back(row);
  }
  return rows;
}

// Five weight bins from red (weight near 0) to blue (near 1).
constexpr std::array<const char*, 5> kWeightColours{"#d7191c", "#fdae61", "#c9c94d", "#74add1",
                                                    "#2c7bb6"};

int weight_bin(double w) { return std::clamp(static_cast<int>(w * 5), 0, 4); }

void add_point(Series& s, double x, double y) { s.points.push_back({x, y, y, y}); }

Panel phase_panel(const std::string& title) {
  Panel p;
  p.title = title;
  p.x_label = "leg angle θ (rad)";
  p.y_label = "angular velocity ω (rad/s)";
  return p;
}

}  // namespace

void plot_phase_portrait(const std::filesystem::path& phase_csv, const std::filesystem::path& out,
                         ImageFormat format, const std::string& title, const std::string& command) {
  const std::vector<PhaseRow> rows = read_phase_csv(phase_csv);
  Figure f;
  f.name = "phase-portrait";
  f.title = title;
  f.subtitle =
      "both legs: stance (θ_{st}, ω_{st}) and swing (θ_{sw}, ω_{sw}); colour = weight, red 0 → "
      "blue 1";
  f.columns = 3;
  f.key = false;
  Panel demos = phase_panel("expert demonstrations");
  Series expert{"", "#000000", Series::Style::dots, 7, {}};
  Series re_policy{"", "#000000", Series::Style::dots, 7, {}};
  std::array<Series, 5> bc_bins, replay_bins, d2_bins;
  for (int b = 0; b < 5; ++b) {
    bc_bins[b] = {"", kWeightColours[b], Series::Style::dots, 7, {}};
    replay_bins[b] = {"", kWeightColours[b], Series::Style::dots, 7, {}};
    d2_bins[b] = {"", kWeightColours[b], Series::Style::dots, 9, {}};
  }
  for (const PhaseRow& r : rows) {
    for (const int leg : {0, 1}) {
      const double theta = r.obs[leg], omega = r.obs[2 + leg];
      if (r.panel == "demos") {
        add_point(expert, theta, omega);
      } else if (r.panel == "re") {
        add_point(re_policy, theta, omega);
      } else if (r.panel == "bc") {
        add_point(bc_bins[weight_bin(r.weight)], theta, omega);
        add_point(replay_bins[weight_bin(r.weight)], theta, omega);
      } else {
        add_point(d2_bins[weight_bin(r.weight)], theta, omega);
      }
    }
  }
  demos.series.push_back(expert);
  Panel bc = phase_panel("BC rollouts (colour: P_t)");
  for (auto& s : bc_bins) bc.series.push_back(s);
  Panel replay = phase_panel("replay estimate (▲: D_2, 1 − P_t)");
  for (auto& s : replay_bins) replay.series.push_back(s);
  for (auto& s : d2_bins) replay.series.push_back(s);
  f.panels = {demos, bc, replay};
  if (!re_policy.points.empty()) {
    Panel re = phase_panel("rollouts of RE's policy (the game's output)");
    re.series.push_back(re_policy);
    f.panels.push_back(re);
    f.rows = 2;
    f.columns = 2;
  }
  f.caption =
      "Phase portrait of the compass walker: each point is one leg's (angle, angular velocity) at "
      "one control step, for both legs. Left: the expert's demonstrations. Middle: rollouts of BC "
      "(trained on D1) coloured by their prefix weight under the chosen membership oracle. Third: "
      "the replay estimate's weighted sample, BC rollouts weighted by P_t and D2's demonstrations "
      "by 1 - P_t. Fourth panel (when the games ran): rollouts of the policy the RE game returned "
      "with that oracle.";
  f.provenance = phase_csv.string();
  std::filesystem::create_directories(out);
  render_figure(f, out, format, find_gnuplot(), command);
}

}  // namespace ilgap
