// Paired differences, power and the paper's claims for walker results, and
// the grid's summary files (walker_statistics.hpp).
#include "ilgap/walker_statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <optional>

#include "ilgap/append_file.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/paired.hpp"
#include "ilgap/results_directory.hpp"

namespace ilgap {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kAlpha = 0.05, kPower = 0.8;

bool is_replay_game(const std::string& est) {
  return est.rfind("re_", 0) == 0 && !est.ends_with("_avg");
}

// The paper's practical RE (M_MAX, its target) if the grid has it, else the first RE game.
std::optional<std::string> primary_replay(const std::vector<std::string>& estimators) {
  if (std::find(estimators.begin(), estimators.end(), "re_max") != estimators.end())
    return "re_max";
  for (const auto& est : estimators)
    if (is_replay_game(est)) return est;
  return std::nullopt;
}

// bc -> BC, mm -> MM, re_max -> RE-MAX, re_max_code -> RE-MAX (code), mm_avg -> MM avg.
std::string estimator_text(std::string est) {
  std::string suffix;
  for (const auto& [tail, text] : {std::pair{"_avg", " avg"}, std::pair{"_code", " (code)"}})
    if (const std::string t = tail; est.size() > t.size() && est.ends_with(t)) {
      est.resize(est.size() - t.size());
      suffix = text + suffix;
    }
  if (est == "bc") return "BC" + suffix;
  if (est == "mm") return "MM" + suffix;
  std::string oracle = est.substr(3);
  for (char& ch : oracle) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return "RE-" + oracle + suffix;
}

std::string difference_text(const std::string& minuend, const std::string& subtrahend) {
  return estimator_text(minuend) + " − " + estimator_text(subtrahend);
}

// The seeds both estimators have at N, in seed order.
PairedDifference pair_up(const WalkerCellReturns& cell, const std::string& minuend,
                         const std::string& subtrahend, int n, std::vector<int>* seeds = nullptr) {
  std::vector<double> a, b;
  const auto& first = cell.returns.at(minuend).at(n);
  const auto& second = cell.returns.at(subtrahend).at(n);
  for (const auto& [seed, value] : first)
    if (const auto it = second.find(seed); it != second.end()) {
      a.push_back(value);
      b.push_back(it->second);
      if (seeds) seeds->push_back(seed);
    }
  return paired_difference(a, b);
}

bool has_rows(const WalkerCellReturns& cell, const std::string& est, int n) {
  const auto it = cell.returns.find(est);
  return it != cell.returns.end() && it->second.contains(n) && !it->second.at(n).empty();
}

json interval_json(const std::optional<Interval>& ci) {
  return ci ? json::array({ci->lower, ci->upper}) : json(nullptr);
}

// One comparison at one N: the difference, its interval and the power.
json difference_json(const WalkerCellReturns& cell, const std::string& minuend,
                     const std::string& subtrahend, int n) {
  const PairedDifference d = pair_up(cell, minuend, subtrahend, n);
  const double relevant = kRelevantEffect * std::abs(cell.expert_return);
  json out = {{"n", n},          {"seeds", d.pairs}, {"mean", d.mean},
              {"sd", d.sd},      {"se", d.se},       {"df", d.df},
              {"ci95", interval_json(d.ci)}, {"relevant_effect", relevant},
              {"mde80", nullptr}, {"seeds_needed", nullptr}};
  if (d.pairs >= 2) {
    out["mde80"] = minimum_detectable_effect(d.sd, d.pairs, kAlpha, kPower);
    if (relevant > 0)
      if (const auto needed = pairs_needed(relevant, d.sd, kAlpha, kPower)) out["seeds_needed"] = *needed;
  }
  return out;
}

// One deciding comparison of a claim: minuend − subtrahend > 0 per seed, or,
// without a subtrahend, the minuend within 10% of J(pi^E): minuend − J(pi^E)
// > −10% J(pi^E) (J(pi^E) taken as known: 50 expert episodes, its interval a
// few percent of the differences here).
struct Decider {
  const WalkerCellReturns* cell;
  std::string minuend, subtrahend;
  int n;
};

std::string decider_text(const Decider& d) {
  return d.subtrahend.empty() ? estimator_text(d.minuend) + " − J(π^E)"
                              : difference_text(d.minuend, d.subtrahend);
}

// The per-seed sample of a decider; none without trials.
std::optional<PairedDifference> decider_sample(const Decider& d) {
  if (!has_rows(*d.cell, d.minuend, d.n)) return std::nullopt;
  if (d.subtrahend.empty()) {
    std::vector<double> gaps;
    for (const auto& [seed, value] : d.cell->returns.at(d.minuend).at(d.n))
      gaps.push_back(value - d.cell->expert_return);
    return student_t_mean(gaps);
  }
  if (!has_rows(*d.cell, d.subtrahend, d.n)) return std::nullopt;
  return pair_up(*d.cell, d.minuend, d.subtrahend, d.n);
}

// Judges one claim on its deciding comparisons, with Bonferroni intervals at
// family level 95% over those that have two or more seeds.
json judge(int number, const std::string& statement, const std::string& rule,
           const std::vector<Decider>& deciders) {
  json claim = {{"claim", number}, {"statement", statement}, {"cells", rule},
                {"comparisons", json::array()}};
  if (deciders.empty()) {
    claim["verdict"] = "undecided";
    claim["why"] = "the grid has no cell for this claim";
    return claim;
  }
  int with_interval = 0;
  for (const auto& d : deciders)
    if (const auto sample = decider_sample(d); sample && sample->pairs >= 2) ++with_interval;
  const double level = 1.0 - kAlpha / std::max(with_interval, 1);
  claim["family_level"] = level;
  int supported = 0, contradicted = 0;
  for (const auto& d : deciders) {
    const double relevant = kRelevantEffect * std::abs(d.cell->expert_return);
    json c = {{"env", d.cell->env},
              {"variant", d.cell->variant},
              {"n", d.n},
              {"difference", decider_text(d)},
              {"relevant_effect", relevant}};
    const auto sample = decider_sample(d);
    if (!sample) {
      c["seeds"] = 0;
      c["outcome"] = "open";
      c["why"] = "no trials yet";
      claim["comparisons"].push_back(c);
      continue;
    }
    const auto ci = paired_interval(*sample, level);
    c["seeds"] = sample->pairs;
    c["mean"] = sample->mean;
    c["df"] = sample->df;
    c["ci"] = interval_json(ci);
    const bool near_expert = d.subtrahend.empty();
    if (!ci) {
      c["outcome"] = "open";
      c["why"] = "one seed: no interval";
    } else if (near_expert ? ci->lower > -relevant : ci->lower > 0) {
      c["outcome"] = "for";
      c["why"] = near_expert ? "the interval is above −10% of J(π^E)" : "the interval is above 0";
      ++supported;
    } else if (near_expert ? ci->upper < -relevant : ci->upper < relevant) {
      c["outcome"] = "against";
      c["why"] = near_expert  ? "the interval is below −10% of J(π^E)"
                 : ci->upper < 0 ? "the interval is below 0"
                                 : "the interval excludes an effect of 10% of J(π^E)";
      ++contradicted;
    } else {
      c["outcome"] = "open";
      c["why"] = near_expert ? "the interval contains −10% of J(π^E)"
                             : "the interval contains 0 and an effect of 10% of J(π^E)";
    }
    claim["comparisons"].push_back(c);
  }
  const int total = static_cast<int>(deciders.size());
  if (contradicted > 0) {
    claim["verdict"] = "refuted";
    claim["why"] = fmt::format("{} of {} deciding comparisons against", contradicted, total);
  } else if (supported == total) {
    claim["verdict"] = "reproduced";
    claim["why"] = fmt::format("all {} deciding comparisons for", total);
  } else {
    claim["verdict"] = "undecided";
    claim["why"] = fmt::format("{} of {} deciding comparisons for, none against", supported, total);
  }
  return claim;
}

// Decimals for returns whose relevant effect (10% of J(pi^E)) is `relevant`:
// none for the MuJoCo walkers' thousands, three for the compass walker's units.
int digits_for(double relevant) { return relevant >= 10 ? 0 : 3; }

std::string fixed(const json& v, int digits) {
  return v.is_null() ? "—" : fmt::format("{:.{}f}", v.get<double>(), digits);
}

std::string interval_text(const json& ci, int digits) {
  return ci.is_null() ? "—"
                      : fmt::format("[{:.{}f}, {:.{}f}]", ci[0].get<double>(), digits,
                                    ci[1].get<double>(), digits);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> walker_comparisons(
    const std::vector<std::string>& estimators) {
  const bool bc = std::find(estimators.begin(), estimators.end(), "bc") != estimators.end();
  const bool mm = std::find(estimators.begin(), estimators.end(), "mm") != estimators.end();
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& est : estimators)
    if (is_replay_game(est) && mm) out.emplace_back(est, "mm");
  if (mm && bc) out.emplace_back("mm", "bc");
  for (const auto& est : estimators)
    if (is_replay_game(est) && bc) out.emplace_back(est, "bc");
  return out;
}

json walker_paired_statistics(const WalkerCellReturns& cell,
                              const std::vector<std::string>& estimators) {
  json out = json::array();
  for (const auto& [minuend, subtrahend] : walker_comparisons(estimators)) {
    json entry = {{"minuend", minuend},
                  {"subtrahend", subtrahend},
                  {"difference", difference_text(minuend, subtrahend)},
                  {"by_n", json::array()}};
    for (const int n : cell.ns)
      if (has_rows(cell, minuend, n) && has_rows(cell, subtrahend, n))
        entry["by_n"].push_back(difference_json(cell, minuend, subtrahend, n));
    out.push_back(entry);
  }
  return out;
}

json walker_claim_verdicts(const std::vector<WalkerCellReturns>& cells,
                           const std::vector<std::string>& estimators) {
  json claims = json::array();
  const auto re = primary_replay(estimators);
  const bool mm = std::find(estimators.begin(), estimators.end(), "mm") != estimators.end();
  if (!re || !mm) return claims;  // BC only: no games to judge
  std::vector<Decider> few, noisy, shifted;
  for (const auto& cell : cells) {
    if (cell.ns.empty()) continue;
    if (cell.variant == "standard") {
      const int smallest = *std::min_element(cell.ns.begin(), cell.ns.end());
      few.push_back({&cell, *re, "", smallest});
      few.push_back({&cell, *re, "mm", smallest});
    }
    for (const int n : cell.ns) {
      if (cell.variant == "noisy") noisy.push_back({&cell, *re, "mm", n});
      if (cell.variant == "shifted") {
        shifted.push_back({&cell, "mm", "bc", n});
        shifted.push_back({&cell, *re, "bc", n});
      }
    }
  }
  const std::string re_text = estimator_text(*re);
  claims.push_back(judge(1,
                         "with few demonstrations RE reaches near-expert return where MM struggles",
                         fmt::format("standard cells, smallest N: {0} − J(π^E) > −10% J(π^E) and {0} − MM > 0",
                                     re_text),
                         few));
  claims.push_back(judge(2, "under action noise RE still beats MM",
                         fmt::format("noisy cells, every N: {} − MM > 0", re_text), noisy));
  claims.push_back(judge(3, "under an initial-state shift RE and MM beat BC",
                         fmt::format("shifted cells, every N: MM − BC > 0 and {} − BC > 0", re_text),
                         shifted));
  return claims;
}

std::string walker_statistics_markdown(const json& summary) {
  std::string md =
      "\n## Paired differences over seeds\n\nWithin a seed every estimator sees the same "
      "demonstrations and random streams, so each row is the mean over seeds of the per-seed "
      "difference, its sd, and the Student-t 95% interval with df = seeds − 1. MDE: the "
      "smallest true difference the two-sided 5% paired t-test detects with 80% power at this "
      "many seeds and this sd (noncentral t); seeds needed: for a difference of 10% of "
      "J(π^E) at this sd.\n\n| env | variant | N | difference | seeds | mean | sd | 95% CI | df | "
      "MDE | 10% J(π^E) | seeds needed |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& cell : summary.at("cells"))
    for (const auto& comparison : cell.value("paired", json::array()))
      for (const auto& r : comparison.at("by_n")) {
        const int k = digits_for(r.at("relevant_effect").get<double>());
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                          cell.at("env").get<std::string>(), cell.at("variant").get<std::string>(),
                          r.at("n").get<int>(), comparison.at("difference").get<std::string>(),
                          r.at("seeds").get<int>(), fixed(r.at("mean"), k),
                          r.at("seeds").get<int>() > 1 ? fixed(r.at("sd"), k) : "—",
                          interval_text(r.at("ci95"), k), r.at("df").get<int>(),
                          fixed(r.at("mde80"), k), fixed(r.at("relevant_effect"), k),
                          r.at("seeds_needed").is_null()
                              ? std::string("—")
                              : std::to_string(r.at("seeds_needed").get<int>()));
      }
  const auto& claims = summary.value("claims", json::array());
  if (claims.empty()) return md;
  md +=
      "\n## The paper's claims\n\nRule (docs/walkers.md, \"Statistics and verdicts\"): a claim's deciding "
      "comparisons get Bonferroni intervals at family level 95% (each at 1 − 0.05/k, k the "
      "comparisons with two or more seeds). A comparison is *for* when its interval is above 0, "
      "*against* when it is below 0 or contains 0 but excludes a difference of 10% of J(π^E), "
      "and *open* otherwise (or without trials). A claim is **reproduced** when every deciding "
      "comparison is for, **refuted** when any is against, **undecided** otherwise. Claim 1's "
      "\"near-expert return\" is RE − J(π^E) against −10% of J(π^E): for when the interval is "
      "above it, against when below.\n";
  for (const auto& claim : claims) {
    md += fmt::format("\n**Claim {}: {}** — **{}** ({}). Deciding: {}.\n\n",
                      claim.at("claim").get<int>(), claim.at("statement").get<std::string>(),
                      claim.at("verdict").get<std::string>(), claim.at("why").get<std::string>(),
                      claim.at("cells").get<std::string>());
    if (claim.at("comparisons").empty()) continue;
    md += fmt::format(
        "| env | variant | N | difference | seeds | mean | {:.2f}% CI | 10% J(π^E) | outcome |\n"
        "|---|---|---|---|---|---|---|---|---|\n",
        100 * claim.at("family_level").get<double>());
    for (const auto& c : claim.at("comparisons")) {
      const int k = digits_for(c.at("relevant_effect").get<double>());
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {}: {} |\n",
                        c.at("env").get<std::string>(), c.at("variant").get<std::string>(),
                        c.at("n").get<int>(), c.at("difference").get<std::string>(),
                        c.at("seeds").get<int>(), c.contains("mean") ? fixed(c.at("mean"), k) : "—",
                        c.contains("ci") ? interval_text(c.at("ci"), k) : "—",
                        fixed(c.at("relevant_effect"), k), c.at("outcome").get<std::string>(),
                        c.at("why").get<std::string>());
    }
  }
  return md;
}

WalkerCellReturns walker_cell_returns(const WalkerExperiment& e,
                                      const std::vector<WalkerTrial>& trials,
                                      double expert_return, const std::string& env,
                                      const std::string& variant) {
  WalkerCellReturns cell{env, variant, expert_return, e.ns, {}};
  const bool scratch = e.game && e.game->start == walkers::GameStart::scratch;
  for (const WalkerTrial& t : trials) {
    cell.returns["bc"][t.n][t.seed] = t.bc_return;
    for (std::size_t g = 0; g < t.games.size(); ++g) {
      const std::string name = game_name(e.games[g]);
      cell.returns[name][t.n][t.seed] = t.games[g].game_return;
      if (scratch) cell.returns[name + "_avg"][t.n][t.seed] = t.games[g].average_return;
    }
  }
  return cell;
}

std::vector<WalkerCellReturns> read_walker_grid_returns(
    const std::vector<WalkerGridCell>& cells, const std::vector<walkers::ReturnStats>& experts,
    const fs::path& trials_path) {
  const std::string text = read_text_file(trials_path);
  check_rows(text, trials_path);
  const CsvTable trials = parse_csv(text, trials_path.string());
  const std::string source = trials_path.string();
  const bool games = cells.front().experiment.game.has_value();
  const std::vector<std::string> estimators =
      games ? walker_grid_estimators(cells.front().experiment) : std::vector<std::string>{"bc"};
  std::vector<WalkerCellReturns> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    index[{cells[c].env, cells[c].variant}] = c;
    out.push_back({cells[c].env, cells[c].variant, experts[c].mean, cells[c].experiment.ns, {}});
    for (const auto& est : estimators) out.back().returns[est];
  }
  const std::size_t n_column = trials.column("n", source),
                    seed_column = trials.column("seed", source);
  std::vector<std::size_t> columns;
  for (const auto& est : estimators) columns.push_back(trials.column(est + "_return", source));
  for (const CsvRecord& record : trials.records) {
    const auto& f = record.fields;
    const auto it = index.find({f[0], f[1]});
    if (it == index.end())
      throw InputError(fmt::format("{}: line {}: cell {}/{} is not in the configuration", source,
                                   record.line, f[0], f[1]));
    try {
      const int n = std::stoi(f[n_column]), seed = std::stoi(f[seed_column]);
      for (std::size_t k = 0; k < estimators.size(); ++k)
        out[it->second].returns[estimators[k]][n][seed] = std::stod(f[columns[k]]);
    } catch (const std::logic_error&) {
      throw InputError(fmt::format("{}: line {}: not a number", source, record.line));
    }
  }
  return out;
}

void write_walker_grid_summary(const std::vector<WalkerGridCell>& cells, const json& config,
                               const fs::path& dir, int threads, const std::string& run) {
  std::vector<walkers::ReturnStats> experts;
  for (const auto& cell : cells) {
    WalkerExperiment e = cell.experiment;
    e.threads = threads;
    experts.push_back(expert_return_stats(e));
  }
  const auto returns = read_walker_grid_returns(cells, experts, dir / "trials.csv");
  const bool games = cells.front().experiment.game.has_value();
  const std::vector<std::string> estimators =
      games ? walker_grid_estimators(cells.front().experiment) : std::vector<std::string>{"bc"};
  json summary = {{"kind", "walker-experiment"},
                  {"config", config},
                  {"estimators", estimators},
                  {"cells", json::array()}};
  std::string md =
      "# Walker experiment\n\nFinal return of each estimator's policy, mean ± std over seeds "
      "(eval episodes per policy as configured); J(π^E) is the expert's return in the "
      "learner's environment.\n\n| env | variant | N | J(π^E) |";
  for (const auto& est : estimators) md += fmt::format(" {} |", estimator_text(est));
  md += "\n|---|---|---|---|";
  for (std::size_t i = 0; i < estimators.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto& cell = cells[c];
    const auto& e = cell.experiment;
    json entry = {{"env", cell.env},
                  {"variant", cell.variant},
                  {"horizon", e.learner_env->max_steps()},
                  {"expert_return",
                   {{"mean", experts[c].mean},
                    {"std", experts[c].stddev},
                    {"ci95", {experts[c].ci95.lower, experts[c].ci95.upper}},
                    {"episodes", e.truth_episodes}}},
                  {"returns", json::object()}};
    for (const auto& est : estimators) {
      json by_n = json::array();
      for (const int n : e.ns) {
        if (!has_rows(returns[c], est, n)) continue;
        std::vector<double> values;
        for (const auto& [seed, value] : returns[c].returns.at(est).at(n)) values.push_back(value);
        const MeanEstimate m = mean_with_ci(values);
        by_n.push_back({{"n", n},
                        {"mean", m.mean},
                        {"std", m.sd},
                        {"ci95", {m.ci.lower, m.ci.upper}},
                        {"seeds", values.size()}});
      }
      entry["returns"][est] = by_n;
    }
    for (const int n : e.ns) {
      if (!has_rows(returns[c], estimators.front(), n)) continue;
      md += fmt::format("| {} | {} | {} | {:.0f} ± {:.0f} |", cell.env, cell.variant, n,
                        experts[c].mean, experts[c].stddev);
      for (const auto& est : estimators) {
        const auto& seeds = returns[c].returns.at(est).at(n);
        std::vector<double> values;
        for (const auto& [seed, value] : seeds) values.push_back(value);
        const MeanEstimate m = mean_with_ci(values);
        md += fmt::format(" {:.0f} ± {:.0f} |", m.mean, m.sd);
      }
      md += "\n";
    }
    entry["paired"] = walker_paired_statistics(returns[c], estimators);
    summary["cells"].push_back(entry);
  }
  summary["claims"] = walker_claim_verdicts(returns, estimators);
  md += walker_statistics_markdown(summary);
  md += "\n" + run + "\n";
  write_file_atomically(dir / "summary.json", summary.dump(1) + "\n");
  write_file_atomically(dir / "summary.md", md);
}

void summarise_walker_grid(const std::vector<WalkerGridCell>& cells, const json& config,
                           const fs::path& dir, int threads) {
  if (cells.empty()) throw InputError("walker experiment: no (environment, variant) cells");
  if (!fs::exists(dir / "trials.csv"))
    throw InputError(fmt::format("{}: no trials.csv to summarise", dir.string()));
  const DirectoryLock lock = open_sweep_directory(dir, true);
  stamp_or_check(dir, config, std::nullopt);
  write_walker_grid_summary(cells, config, dir, threads,
                            "Summary recomputed from the trials on disk (--summary-only).");
}

}  // namespace ilgap
