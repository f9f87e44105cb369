#include "results.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap::plots {
namespace fs = std::filesystem;
namespace {

std::optional<double> metric_value(const TrialRow& row, const std::string& metric) {
  if (metric == "gap") return row.gap;
  if (metric == "worst_case_gap") return row.worst_case_gap;
  if (metric == "estimation_error") return row.estimation_error;
  throw InputError("unknown metric '" + metric + "'");
}

nlohmann::json read_json(const fs::path& path) { return read_json_file(path); }

// The fields the figures read, checked here so that drawing never meets a
// malformed entry.
void check_summary(const nlohmann::json& s, const fs::path& path) {
  auto need = [&](const nlohmann::json& object, const char* key, const std::string& where) {
    if (!object.is_object() || !object.contains(key))
      throw InputError(fmt::format("{}: missing field {}{}", path.string(), where, key));
    return object.at(key);
  };
  need(s, "config", "");
  need(s["config"], "name", "config.");
  for (const auto& f : need(s, "fits", "")) {
    for (const char* key : {"instance", "states", "estimator", "metric", "rate", "fit"})
      need(f, key, "fits[].");
    if (!f["fit"].is_null())
      for (const char* key : {"alpha", "beta", "constant"}) need(f["fit"], key, "fits[].fit.");
  }
  for (const auto& c : need(s, "constants", ""))
    for (const auto& cell : need(c, "cells", "constants[]."))
      for (const char* key : {"horizon", "n", "mean", "ci", "rate", "constant", "saturated"})
        need(cell, key, "constants[].cells[].");
}

}  // namespace

std::string Results::provenance() const {
  return fmt::format(
      "results directory {} (sweep `{}`, seed {}, {} trials per cell, ilgap {}): "
      "trials.csv and summary.json",
      dir.string(), config_name, seed, trials_per_cell, version);
}

std::vector<Algorithm> Results::estimators(const Family& family) const {
  std::set<Algorithm> found;
  for (const auto& r : rows)
    if (r.instance == family.instance && r.states == family.states && r.actions == family.actions)
      found.insert(r.estimator);
  return {found.begin(), found.end()};
}

std::map<CellKey, MeanEstimate> Results::cell_means(const Family& family, Algorithm estimator,
                                                    const std::string& metric) const {
  std::map<CellKey, std::vector<double>> values;
  for (const auto& r : rows)
    if (r.instance == family.instance && r.states == family.states && r.actions == family.actions &&
        r.estimator == estimator)
      if (const auto v = metric_value(r, metric)) values[{r.horizon, r.n}].push_back(*v);
  std::map<CellKey, MeanEstimate> out;
  for (const auto& [key, v] : values) out[key] = mean_with_ci(v);
  return out;
}

const nlohmann::json* Results::fit_entry(const Family& family, Algorithm estimator,
                                         const std::string& metric) const {
  for (const auto& f : summary["fits"])
    if (f["instance"] == family.instance && f["states"] == family.states &&
        f["estimator"] == to_string(estimator) && f["metric"] == metric)
      return &f;
  return nullptr;
}

Results load_results(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw InputError(fmt::format("{}: not a results directory (run `ilgap sweep PRESET --out {}`)",
                                 dir.string(), dir.string()));
  Results r;
  r.dir = dir;
  r.rows = read_trials(dir / "trials.csv");
  if (r.rows.empty()) throw InputError(fmt::format("{}: no trials", (dir / "trials.csv").string()));
  const fs::path summary_path = dir / "summary.json";
  r.summary = read_json(summary_path);
  try {
    check_summary(r.summary, summary_path);
    r.config_name = r.summary["config"]["name"].get<std::string>();
    r.version = r.summary.value("ilgap_version", std::string("?"));
    r.seed = r.summary.value("seed", std::uint64_t{0});
    r.trials_per_cell = r.summary.value("trials_per_cell", 0);
    const auto described = r.summary.value("rows", std::size_t{0});
    if (described != r.rows.size())
      throw InputError(
          fmt::format("{}: describes {} rows but trials.csv has {} (stale summary; rerun `ilgap "
                      "sweep ... --resume`)",
                      summary_path.string(), described, r.rows.size()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: malformed summary: {}", summary_path.string(), e.what()));
  }
  const fs::path stamp = dir / "sweep.json";
  if (fs::exists(stamp)) {
    const auto sweep = read_json(stamp);
    if (!sweep.is_object() || sweep.value("config", nlohmann::json()) != r.summary["config"])
      throw InputError(
          fmt::format("{}: its configuration differs from summary.json's", stamp.string()));
  }
  for (const auto& row : r.rows) {
    const Family f{row.instance, row.states, row.actions};
    if (std::find(r.families.begin(), r.families.end(), f) == r.families.end())
      r.families.push_back(f);
  }
  return r;
}

Rate rate_for(Algorithm estimator, const std::string& metric) {
  return metric == "estimation_error" && is_replay(estimator) ? Rate::re_estimation
                                                              : estimator_rate(estimator);
}

std::string family_text(const Family& family) {
  return fmt::format("{} (S = {}, A = {})", family.instance, family.states, family.actions);
}

std::string family_stem(const Family& family) {
  return fmt::format("{}-S{}", family.instance, family.states);
}

}  // namespace ilgap::plots
