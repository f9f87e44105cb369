// The walker experiment's figures (figures.hpp: add_walker_figures) from its
// summary.json, curves.csv and prefix.csv.
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "figures.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/paired.hpp"
#include "ilgap/walker_experiment.hpp"
#include "ilgap/walker_grid.hpp"
#include "style.hpp"

namespace ilgap::plots {

namespace {

using nlohmann::json;

// Short, so that the key under the panels fits one line: BC, MM, RE-MAX,
// RE-MAX (code).
std::string estimator_label(const std::string& est) {
  if (est == "bc") return "BC";
  if (est == "mm") return "MM";
  std::string oracle = est.substr(est.find('_') + 1);
  const bool code = oracle.ends_with("_code");
  if (code) oracle.resize(oracle.size() - 5);
  for (char& c : oracle) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "RE-" + oracle + (code ? " (code)" : "");
}

// The final iterates (and BC): average iterates are in summary.md, not drawn.
std::vector<std::string> drawn_estimators(const std::vector<std::string>& estimators) {
  std::vector<std::string> out;
  for (const auto& est : estimators)
    if (!est.ends_with("_avg")) out.push_back(est);
  return out;
}

// BC and MM in their colours; RE with each oracle in shades of RE's.
std::string estimator_colour(const std::string& est, int re_index, int re_count) {
  if (est == "bc") return style::estimator_colour(Algorithm::bc);
  if (est == "mm") return style::estimator_colour(Algorithm::mm);
  return style::shade(style::estimator_colour(Algorithm::re), re_index, re_count);
}

std::string env_text(const std::string& env) {
  return env == "walker2d" ? "Walker2d" : env == "hopper" ? "Hopper" : env;
}

Panel returns_panel(const json& cell, const std::vector<std::string>& estimators) {
  Panel p;
  p.title = cell.at("variant").get<std::string>();
  p.x_label = "N";  // short: the key sits beside the bottom panel's label
  p.y_label = "return J(π)";
  const int re_count =
      static_cast<int>(std::count_if(estimators.begin(), estimators.end(),
                                     [](const std::string& e) { return e.rfind("re_", 0) == 0; }));
  int re_index = 0, index = 0;
  double n_min = 1e300, n_max = -1e300;
  for (const auto& est : estimators) {
    Series s{estimator_label(est),
             estimator_colour(est, re_index, std::max(re_count, 1)),
             Series::Style::points_with_ci,
             style::point_type(index++),
             {}};
    if (est.rfind("re_", 0) == 0) ++re_index;
    for (const auto& r : cell.at("returns").at(est)) {
      const double n = r.at("n").get<double>();
      n_min = std::min(n_min, n), n_max = std::max(n_max, n);
      s.points.push_back({n, r.at("mean").get<double>(), r.at("ci95")[0].get<double>(),
                          r.at("ci95")[1].get<double>()});
    }
    p.series.push_back(std::move(s));
  }
  const double expert = cell.at("expert_return").at("mean").get<double>();
  if (n_min == n_max) n_min -= 0.5, n_max += 0.5;  // one N: the line still shows
  if (n_min <= n_max)
    p.series.push_back({"expert",
                        style::kReferenceColour,
                        Series::Style::line,
                        0,
                        {{n_min, expert, expert, expert}, {n_max, expert, expert, expert}}});
  return p;
}

// The paired differences of summary.json's "paired" that the claims read:
// each RE game − MM, MM − BC, and RE-MAX (or the first RE game) − BC.
bool drawn_difference(const json& comparison, const std::vector<std::string>& estimators) {
  const auto minuend = comparison.at("minuend").get<std::string>();
  const auto subtrahend = comparison.at("subtrahend").get<std::string>();
  if (subtrahend == "mm" || minuend == "mm") return true;
  const bool has_max = std::find(estimators.begin(), estimators.end(), "re_max") != estimators.end();
  if (has_max) return minuend == "re_max";
  const auto first = std::find_if(estimators.begin(), estimators.end(),
                                  [](const std::string& e) { return e.rfind("re_", 0) == 0; });
  return first != estimators.end() && minuend == *first;
}

// Paired differences against N with their 95% t intervals (none with one
// seed), the zero line and ±10% of the expert's return; the series are
// spread a little along N so that their bars do not overlap.
Panel paired_panel(const json& cell, const std::vector<std::string>& estimators) {
  Panel p;
  p.title = cell.at("variant").get<std::string>() + ": paired differences";
  p.x_label = "N";
  p.y_label = "difference of returns";
  std::vector<const json*> drawn;
  for (const auto& comparison : cell.at("paired"))
    if (drawn_difference(comparison, estimators) && !comparison.at("by_n").empty())
      drawn.push_back(&comparison);
  double n_min = 1e300, n_max = -1e300;
  for (const json* c : drawn)
    for (const auto& r : c->at("by_n")) {
      n_min = std::min(n_min, r.at("n").get<double>());
      n_max = std::max(n_max, r.at("n").get<double>());
    }
  if (drawn.empty()) return p;
  const double spread = n_max > n_min ? 0.015 * (n_max - n_min) : 0.1;
  const auto count = static_cast<double>(drawn.size());
  const int re_count = static_cast<int>(std::count_if(
      drawn.begin(), drawn.end(),
      [](const json* c) { return c->at("subtrahend").get<std::string>() == "mm"; }));
  int re_index = 0;
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    const json& c = *drawn[k];
    const auto minuend = c.at("minuend").get<std::string>();
    const auto subtrahend = c.at("subtrahend").get<std::string>();
    // RE − MM in RE's shades, MM − BC in MM's colour, RE − BC in BC's.
    std::string colour = style::estimator_colour(Algorithm::bc);
    if (subtrahend == "mm")
      colour = estimator_colour(minuend, re_index++, std::max(re_count, 1));
    else if (minuend == "mm")
      colour = style::estimator_colour(Algorithm::mm);
    Series s{estimator_label(minuend) + " − " + estimator_label(subtrahend), colour,
             Series::Style::markers_with_ci, style::point_type(static_cast<int>(k)), {}};
    const double offset = (static_cast<double>(k) - (count - 1) / 2.0) * spread;
    for (const auto& r : c.at("by_n")) {
      const double mean = r.at("mean").get<double>();
      const json& ci = r.at("ci95");
      s.points.push_back({r.at("n").get<double>() + offset, mean,
                          ci.is_null() ? mean : ci[0].get<double>(),
                          ci.is_null() ? mean : ci[1].get<double>()});
    }
    p.series.push_back(std::move(s));
  }
  // The verdicts' effect size, 10% of the expert's return, as the summary stores it.
  const double relevant = drawn.front()->at("by_n").at(0).at("relevant_effect").get<double>();
  const double lo = n_min - 2 * spread * count, hi = n_max + 2 * spread * count;
  p.series.push_back({"", style::kReferenceColour, Series::Style::line, 0,
                      {{lo, 0, 0, 0}, {hi, 0, 0, 0}}});
  for (const double y : {relevant, -relevant})
    p.series.push_back({y > 0 ? "±10% of J(π^E)" : "", style::kFitColour,
                        Series::Style::reference_line, 0, {{lo, y, y, y}, {hi, y, y, y}}});
  return p;
}

constexpr const char* kOracles[] = {"exp", "rnd", "var", "max"};

// prefix.csv per (env, variant): N -> per oracle the seeds' correlations with
// M_EXP, and per oracle the trials' histograms (shares per bin).
struct PrefixCell {
  std::map<int, std::map<std::string, std::vector<double>>> correlation;
  std::map<std::string, std::vector<std::vector<double>>> histogram;
};

std::map<std::pair<std::string, std::string>, PrefixCell> read_prefix_csv(
    const std::filesystem::path& path) {
  const CsvTable csv = parse_csv(read_text_file(path), path.string(), walker_grid_prefix_header());
  std::map<std::pair<std::string, std::string>, PrefixCell> cells;
  for (const CsvRecord& record : csv.records) {
    const auto& f = record.fields;
    PrefixCell& cell = cells[{f[0], f[1]}];
    try {
      const int n = std::stoi(f[2]);
      for (std::size_t k = 0; k < 4; ++k) {
        cell.correlation[n][kOracles[k]].push_back(std::stod(f[4 + k]));
        std::vector<double> bins;
        for (int b = 0; b < kPrefixBins; ++b)
          bins.push_back(std::stod(f[8 + k * kPrefixBins + static_cast<std::size_t>(b)]));
        cell.histogram[kOracles[k]].push_back(std::move(bins));
      }
    } catch (const std::logic_error&) {
      throw InputError(fmt::format("{}: line {}: not a number", path.string(), record.line));
    }
  }
  return cells;
}

std::string oracle_label(const std::string& oracle) {
  std::string upper = oracle;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "M_{" + upper + "}";
}

std::string oracle_colour(std::size_t k) {
  return k == 0 ? style::kReferenceColour
                : style::shade(style::estimator_colour(Algorithm::re), static_cast<int>(k) - 1, 3);
}

// Figure res (right): each practical oracle's correlation with M_EXP against
// N, mean over seeds with the Student-t 95% interval.
Panel correlation_panel(const std::string& variant, const PrefixCell& cell) {
  Panel p;
  p.title = variant + ": prefix weights' correlation with M_{EXP}";
  p.x_label = "N";
  p.y_label = "Pearson correlation";
  p.key_position = "bottom left";
  for (std::size_t k = 1; k < 4; ++k) {
    Series s{oracle_label(kOracles[k]), oracle_colour(k), Series::Style::points_with_ci,
             style::point_type(static_cast<int>(k)), {}};
    for (const auto& [n, by_oracle] : cell.correlation) {
      const PairedDifference m = student_t_mean(by_oracle.at(kOracles[k]));
      const Interval ci = m.ci.value_or(Interval{m.mean, m.mean});
      // A correlation lies in [−1, 1], whatever a t interval of few seeds says.
      s.points.push_back({static_cast<double>(n), m.mean, std::max(ci.lower, -1.0),
                          std::min(ci.upper, 1.0)});
    }
    p.series.push_back(std::move(s));
  }
  return p;
}

// Figure pdists: the share of BC-rollout steps per prefix-weight bin, mean
// over the cell's trials (every N and seed), one line per oracle.
Panel pdists_panel(const std::string& variant, const PrefixCell& cell) {
  Panel p;
  p.title = variant + ": distribution of the prefix weights";
  p.x_label = "prefix weight P_t on BC's rollouts";
  p.y_label = "share of steps";
  p.key_position = "top left";
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& trials = cell.histogram.at(kOracles[k]);
    Series s{oracle_label(kOracles[k]), oracle_colour(k), Series::Style::points_with_ci,
             style::point_type(static_cast<int>(k)), {}};
    for (int b = 0; b < kPrefixBins; ++b) {
      std::vector<double> shares;
      for (const auto& bins : trials) shares.push_back(bins[static_cast<std::size_t>(b)]);
      const double mean = sample_mean(shares);
      s.points.push_back({(b + 0.5) / kPrefixBins, mean, mean, mean});
    }
    p.series.push_back(std::move(s));
  }
  return p;
}

// walker-oracles-ENV from prefix.csv, per variant with trials.
void add_oracle_figures(const std::filesystem::path& dir, const std::string& provenance,
                        FigureSet& set) {
  const auto path = dir / "prefix.csv";
  if (!std::filesystem::exists(path)) {
    set.skipped.emplace_back("walker-oracles", "no prefix.csv (runs before it was written)");
    return;
  }
  const auto cells = read_prefix_csv(path);
  std::map<std::string, Figure> by_env;
  std::vector<std::string> envs;
  for (const auto& [key, cell] : cells) {
    const auto& [env, variant] = key;
    if (!by_env.contains(env)) envs.push_back(env);
    Figure& f = by_env[env];
    f.panels.push_back(correlation_panel(variant, cell));
    f.panels.push_back(pdists_panel(variant, cell));
  }
  for (const auto& env : envs) {
    Figure f = std::move(by_env[env]);
    f.name = "walker-oracles-" + env;
    f.title = fmt::format("{}: the membership oracles on BC's rollouts", env_text(env));
    f.subtitle = "left: correlation with M_{EXP} (mean over seeds, 95% t CI); right: P_t histogram";
    f.rows = static_cast<int>(f.panels.size() / 2);
    f.columns = 2;
    f.key = false;
    f.caption =
        "The paper's Figure res (right) and Figure pdists from prefix.csv: on the N_rep rollouts "
        "of BC on D1 of every trial, the Pearson correlation of each practical oracle's prefix "
        "weights P_t with M_EXP's (the idealised oracle's), mean over seeds per N with the "
        "Student-t 95% interval, and the share of rollout steps whose P_t falls in each of 20 "
        "bins of [0, 1], averaged over the cell's trials (every N and seed), per oracle.";
    f.provenance = provenance;
    set.figures.push_back(std::move(f));
  }
}

// A preset's own cells carry their own seed counts: the caption gives their
// range ("2–3"), else the grid's one count.
std::string seeds_per_cell(const json& config) {
  std::vector<int> seeds;
  for (const json& cell : config.value("cells", json::array()))
    seeds.push_back(cell.at("seeds").get<int>());
  if (seeds.empty()) return std::to_string(config.at("seeds").get<int>());
  const auto [low, high] = std::minmax_element(seeds.begin(), seeds.end());
  return *low == *high ? std::to_string(*low) : fmt::format("{}–{}", *low, *high);
}

}  // namespace

bool is_walker_experiment(const std::filesystem::path& dir) {
  const auto path = dir / "summary.json";
  if (!std::filesystem::exists(path)) return false;
  const json summary = json::parse(read_text_file(path), nullptr, false);
  return summary.is_object() && summary.value("kind", "") == "walker-experiment";
}

void add_walker_figures(const std::filesystem::path& dir, FigureSet& set) {
  const auto path = dir / "summary.json";
  try {
    const json summary = read_json_file(path);
    const auto estimators =
        drawn_estimators(summary.at("estimators").get<std::vector<std::string>>());
    const json& config = summary.at("config");
    const std::string provenance = fmt::format(
        "results {} (walker experiment `{}`, seed {}, {} seeds per cell): summary.json, curves.csv",
        dir.string(), config.at("preset").get<std::string>(),
        config.at("seed").get<std::uint64_t>(), seeds_per_cell(config));
    std::map<std::string, std::vector<const json*>> by_env;
    std::vector<std::string> envs;
    // A grid still running has cells without trials: they are left out (if
    // no cell has any, the figure without values is an error of the renderer).
    const bool any_trials = std::any_of(
        summary.at("cells").begin(), summary.at("cells").end(),
        [](const json& cell) { return !cell.at("returns").at("bc").empty(); });
    for (const auto& cell : summary.at("cells")) {
      const auto env = cell.at("env").get<std::string>();
      if (any_trials && cell.at("returns").at("bc").empty()) {
        set.skipped.emplace_back(
            fmt::format("walker-returns-{} ({})", env, cell.at("variant").get<std::string>()),
            "no trials in this cell yet");
        continue;
      }
      if (!by_env.contains(env)) envs.push_back(env);
      by_env[env].push_back(&cell);
    }
    for (const auto& env : envs) {
      Figure f;
      f.name = "walker-returns-" + env;
      f.title = fmt::format("{}: final return against N (H = {})", env_text(env),
                            by_env[env].front()->at("horizon").get<int>());
      const bool paired = by_env[env].front()->contains("paired") && estimators.size() > 1;
      f.subtitle = paired ? "left: mean over seeds with 95% CI, the line is the expert's return; "
                            "right: paired differences over seeds, 95% t intervals"
                          : "mean over seeds with 95% CI; the line is the expert's return in the "
                            "learner's environment";
      for (const json* cell : by_env[env]) {
        f.panels.push_back(returns_panel(*cell, estimators));
        if (paired) f.panels.push_back(paired_panel(*cell, estimators));
      }
      if (paired) {
        // Two kinds of panel, two keys: each panel carries its own.
        f.rows = static_cast<int>(by_env[env].size()), f.columns = 2;
        f.key = false;
        for (std::size_t k = 0; k < f.panels.size(); ++k)
          f.panels[k].key_position = k % 2 == 0 ? "bottom right" : "bottom left";
      }
      else
        std::tie(f.rows, f.columns) = panel_layout(static_cast<int>(f.panels.size()));
      f.caption = fmt::format(
          "Final return of BC (on all of D), MM (the game against the demonstrations) and RE (the "
          "game against the replay estimate with each membership oracle) on {}, one panel per "
          "variant, against the number of expert trajectories N; each policy is evaluated on {} "
          "episodes per seed. Right of each variant (when the summary has them): the paired "
          "differences over seeds (same demonstrations and streams within a seed) of each RE "
          "game and MM, MM and BC, and RE-MAX and BC, with Student-t 95% intervals (df = seeds "
          "− 1; none with one seed), the zero line and ±10% of the expert's return, the effect "
          "size the verdicts of summary.md use.",
          env_text(env), config.at("eval_episodes").get<int>());
      f.provenance = provenance;
      set.figures.push_back(std::move(f));
    }
    add_oracle_figures(dir, provenance, set);
    if (estimators.size() == 1) return;  // BC only: no games, no curves
    for (const auto& cell : summary.at("cells")) {
      const CurveCell key{cell.at("env").get<std::string>(), cell.at("variant").get<std::string>()};
      for (const auto& r : cell.at("returns").at("bc")) {
        const int n = r.at("n").get<int>();
        set.figures.push_back(learning_curves_figure(
            dir / "curves.csv", n, key,
            fmt::format("walker-curves-{}-{}-n{}", key.env, key.variant, n),
            fmt::format("{} ({} variant): MM and RE games", env_text(key.env), key.variant)));
      }
    }
  } catch (const json::exception& e) {
    throw InputError(
        fmt::format("{}: malformed walker experiment summary: {}", path.string(), e.what()));
  }
}

}  // namespace ilgap::plots
