// The walker experiment's figures (figures.hpp: add_walker_figures) from its
// summary.json and curves.csv.
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "figures.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "style.hpp"

namespace ilgap::plots {

namespace {

using nlohmann::json;

std::string estimator_label(const std::string& est) {
  if (est == "bc") return "BC";
  if (est == "mm") return "MM";
  std::string oracle = est.substr(est.find('_') + 1);
  for (char& c : oracle) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "RE-" + oracle;  // short: the key under the panels fits one line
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
  if (n_min <= n_max)
    p.series.push_back({"expert",
                        style::kReferenceColour,
                        Series::Style::line,
                        0,
                        {{n_min, expert, expert, expert}, {n_max, expert, expert, expert}}});
  return p;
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
    const auto estimators = summary.at("estimators").get<std::vector<std::string>>();
    const json& config = summary.at("config");
    const std::string provenance = fmt::format(
        "results {} (walker experiment `{}`, seed {}, {} seeds per cell): summary.json, curves.csv",
        dir.string(), config.at("preset").get<std::string>(),
        config.at("seed").get<std::uint64_t>(), config.at("seeds").get<int>());
    std::map<std::string, std::vector<const json*>> by_env;
    std::vector<std::string> envs;
    for (const auto& cell : summary.at("cells")) {
      const auto env = cell.at("env").get<std::string>();
      if (!by_env.contains(env)) envs.push_back(env);
      by_env[env].push_back(&cell);
    }
    for (const auto& env : envs) {
      Figure f;
      f.name = "walker-returns-" + env;
      f.title = fmt::format("{}: final return against N (H = {})", env_text(env),
                            by_env[env].front()->at("horizon").get<int>());
      f.subtitle =
          "mean over seeds with 95% CI; the line is the expert's return in the learner's "
          "environment";
      for (const json* cell : by_env[env]) f.panels.push_back(returns_panel(*cell, estimators));
      std::tie(f.rows, f.columns) = panel_layout(static_cast<int>(f.panels.size()));
      f.caption = fmt::format(
          "Final return of BC (on all of D), MM (the game against the demonstrations) and RE (the "
          "game against the replay estimate with each membership oracle) on {}, one panel per "
          "variant, against the number of expert trajectories N; each policy is evaluated on {} "
          "episodes per seed.",
          env_text(env), config.at("eval_episodes").get<int>());
      f.provenance = provenance;
      set.figures.push_back(std::move(f));
    }
    if (estimators.size() == 1) return;  // BC only: no games, no curves
    const int n = config.at("ns").at(0).get<int>();
    for (const auto& cell : summary.at("cells")) {
      const CurveCell key{cell.at("env").get<std::string>(), cell.at("variant").get<std::string>()};
      set.figures.push_back(learning_curves_figure(
          dir / "curves.csv", n, key, fmt::format("walker-curves-{}-{}", key.env, key.variant),
          fmt::format("{} ({} variant): MM and RE games", env_text(key.env), key.variant)));
    }
  } catch (const json::exception& e) {
    throw InputError(
        fmt::format("{}: malformed walker experiment summary: {}", path.string(), e.what()));
  }
}

}  // namespace ilgap::plots
