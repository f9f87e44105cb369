// Linear sweeps: configuration, the trials and the run (linear_sweep.hpp).
#include "ilgap/linear_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include <fmt/format.h>

#include "ilgap/append_file.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"
#include "ilgap/linear_theory.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/rng.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep_merge.hpp"
#include "ilgap/sweep_partition.hpp"

namespace ilgap {
namespace {

std::vector<int> positive_list(const nlohmann::json& object, const char* key,
                               const JsonLocation& where, int minimum) {
  const JsonLocation at = where.member(key);
  const auto& array = json_array(json_required(object, key, where), at, "an array of integers");
  if (array.empty()) at.fail("is empty");
  std::vector<int> values;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const int v = json_int(array[i], at[i]);
    if (v < minimum) at[i].fail(fmt::format("{} is below the minimum {}", v, minimum));
    values.push_back(v);
  }
  json_reject_duplicates(array, at);
  return values;
}

}  // namespace

MarginOracleOptions parse_margin_oracle(const nlohmann::json& value, const JsonLocation& where) {
  const bool named = value.is_string();
  if (!named) {
    json_object(value, where);
    json_reject_unknown(value, {"rule", "value", "delta", "c_min"}, where);
  }
  const JsonLocation at = named ? where : where.member("rule");
  const std::string rule = json_string(named ? value : json_required(value, "rule", where), at);
  MarginOracleOptions o;
  if (const auto r = epsilon_rule_named(rule)) {
    o.rule = *r;
  } else if (rule == "fixed" && !named) {
    o.rule = EpsilonRule::fixed;
    o.value = json_number(json_required(value, "value", where), where.member("value"));
    if (!(o.value >= 0.0)) where.member("value").fail(fmt::format("{} is negative", o.value));
  } else {
    at.fail(fmt::format(
        "expected {}, got \"{}\"",
        named ? R"("bound", "held-out" or "exact")" : R"("bound", "held-out", "exact" or "fixed")",
        rule));
  }
  if (o.rule == EpsilonRule::bound && !named) {
    if (value.contains("delta")) o.delta = json_number(value["delta"], where.member("delta"));
    if (value.contains("c_min")) o.c_min = json_number(value["c_min"], where.member("c_min"));
    if (!(o.delta > 0.0 && o.delta < 1.0))
      where.member("delta").fail(fmt::format("{} is not in (0, 1)", o.delta));
    if (!(o.c_min > 0.0)) where.member("c_min").fail(fmt::format("{} is not positive", o.c_min));
  }
  return o;
}

LinearSweepConfig parse_linear_sweep_config(const nlohmann::json& document,
                                            const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(
      document,
      {"name", "description", "seed", "trials", "instance", "estimators", "margin_floor", "grids"},
      root);
  LinearSweepConfig c;
  c.document = document;
  static_cast<SweepHeader&>(c) = read_sweep_header(document, root);

  const auto& instance = json_required(document, "instance", root);
  const JsonLocation at_instance = root.member("instance");
  json_object(instance, at_instance);
  for (const char* key : {"dimension", "horizon"})
    if (instance.contains(key))
      at_instance.member(key).fail("comes from the grids, not the instance");
  c.instance = parse_linear_instance(instance, source + " (instance)");

  if (document.contains("estimators")) {
    const auto& e = document["estimators"];
    const JsonLocation at = root.member("estimators");
    json_object(e, at);
    json_reject_unknown(e, {"split", "bc", "epsilon", "solve_lp", "re_second_term"}, at);
    if (e.contains("split")) {
      c.options.split = json_number(e["split"], at.member("split"));
      if (!(c.options.split > 0.0 && c.options.split < 1.0))
        at.member("split").fail(fmt::format("{} is not in (0, 1)", c.options.split));
    }
    if (e.contains("bc")) {
      const std::string name = json_string(e["bc"], at.member("bc"));
      const auto learner = bc_learner_named(name);
      if (!learner)
        at.member("bc").fail(
            fmt::format("expected \"max-margin\" or \"logistic\", got \"{}\"", name));
      c.options.bc = *learner;
    }
    if (e.contains("epsilon"))
      c.options.oracle = parse_margin_oracle(e["epsilon"], at.member("epsilon"));
    if (e.contains("solve_lp")) {
      if (!e["solve_lp"].is_boolean())
        json_expected(at.member("solve_lp"), "a boolean", e["solve_lp"]);
      c.options.solve_lp = e["solve_lp"].get<bool>();
    }
    if (e.contains("re_second_term")) {
      const std::string term = json_string(e["re_second_term"], at.member("re_second_term"));
      if (term != "d2" && term != "all")
        at.member("re_second_term")
            .fail(fmt::format("expected \"d2\" or \"all\", got \"{}\"", term));
      c.options.second_term = term == "all" ? SecondTerm::all : SecondTerm::d2;
    }
  }
  if (document.contains("margin_floor")) {
    c.margin_floor = json_number(document["margin_floor"], root.member("margin_floor"));
    if (!(c.margin_floor > 0.0 && c.margin_floor < 1.0))
      root.member("margin_floor").fail(fmt::format("{} is not in (0, 1)", c.margin_floor));
  }
  const JsonLocation at_grids = root.member("grids");
  const auto& grids = json_array(json_required(document, "grids", root), at_grids, "an array");
  if (grids.empty()) at_grids.fail("is empty");
  for (std::size_t g = 0; g < grids.size(); ++g) {
    const JsonLocation at = at_grids[g];
    json_object(grids[g], at);
    json_reject_unknown(grids[g], {"dimensions", "horizons", "n"}, at);
    c.grids.push_back({positive_list(grids[g], "dimensions", at, 1),
                       positive_list(grids[g], "horizons", at, 1),
                       positive_list(grids[g], "n", at, 2)});
  }
  return c;
}

namespace {

constexpr const char* kTimingsHeader = "dimension,horizon,n,trial,seconds";

// Everything the trials of one (grid, d, H) share, built once and then read-only.
struct LinearCell {
  LinearMDP mdp;
  Occupancy expert;
  std::string identity;  // names the trial's random stream
  std::vector<int> n;
};

struct LinearTask {
  std::size_t cell;
  int n, trial;
};

std::vector<LinearCell> linear_cells(const LinearSweepConfig& config) {
  std::vector<LinearCell> cells;
  for (const auto& grid : config.grids)
    for (const int d : grid.dimensions)
      for (const int H : grid.horizons) {
        LinearInstanceParameters p = config.instance;
        p.dimension = d;
        p.horizon = H;
        LinearMDP mdp = build_linear_mdp(linear_instance(p));
        Occupancy expert = linear_occupancy(mdp, linear_expert_policy(mdp));
        std::string identity = fmt::format("{}-d{}", mdp.name(), d);
        cells.push_back({std::move(mdp), std::move(expert), std::move(identity), grid.n});
      }
  return cells;
}

// Canonical order: cell by cell, then N as listed, then trials.
std::vector<LinearTask> linear_tasks(const std::vector<LinearCell>& cells, int trials) {
  std::vector<LinearTask> tasks;
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (const int n : cells[c].n)
      for (int k = 0; k < trials; ++k) tasks.push_back({c, n, k});
  return tasks;
}

// Predicted cost of a trial, for the partition (sweep_partition.hpp), in
// integers so that every machine computes the same: the presets' measured
// times (docs/sweeps.md, "Load balance") follow H² where the LPs are solved
// and d·H^1.5 where not, and hardly depend on N.
std::uint64_t linear_trial_cost(const LinearSweepConfig& config, const LinearCell& cell) {
  const auto d = static_cast<std::uint64_t>(cell.mdp.dimension()),
             h = static_cast<std::uint64_t>(cell.mdp.horizon());
  if (config.options.solve_lp) return h * h;
  std::uint64_t root = 0;  // ⌊10·√H⌋
  while ((root + 1) * (root + 1) <= 100 * h) ++root;
  return d * h * root;
}

SweepPartition partition_linear(const LinearSweepConfig& config,
                                const std::vector<LinearCell>& cells,
                                const std::vector<LinearTask>& tasks, int shards) {
  std::vector<std::uint64_t> cost;
  for (const LinearTask& task : tasks) cost.push_back(linear_trial_cost(config, cells[task.cell]));
  return partition_tasks(cost, shards);
}

LinearTrialRow run_linear_trial(const LinearSweepConfig& config, const LinearCell& cell,
                                const LinearTask& task) {
  const LinearMDP& mdp = cell.mdp;
  LinearTrialRow row;
  row.dimension = mdp.dimension();
  row.horizon = mdp.horizon();
  row.n = task.n;
  row.trial = task.trial;
  row.seed = trial_seed(config.seed, cell.identity, task.n, mdp.horizon(), task.trial);
  Rng rng(row.seed);
  const Dataset data = sample_linear_dataset(mdp, task.n, rng);
  // A fresh LP per trial: the solution must not depend on which trials a
  // thread solved before (warm starts could pick another optimal vertex).
  std::optional<LinearMatchingLp> lp;
  if (config.options.solve_lp) lp.emplace(mdp);
  row.outcome = run_linear_estimators(mdp, cell.expert, data, config.options, lp ? &*lp : nullptr);
  std::vector<double> margins, weights;
  for (int s = 0; s < mdp.good_states(); ++s) {
    margins.push_back(linear_margin(mdp, 0, s, row.outcome.bc_d1.at(0).theta));
    weights.push_back(mdp.initial()(s));
  }
  row.weak_margin_mu = measured_weak_margin(margins, weights, config.margin_floor);
  row.outcome.bc_d1 = {};
  return row;
}

// A trial's key (d, H, N, trial), as its rows in trials.csv and timings.csv begin.
std::string linear_trial_key(int dimension, int horizon, int n, int trial) {
  return fmt::format("{},{},{},{}", dimension, horizon, n, trial);
}

std::vector<std::string> linear_task_keys(const std::vector<LinearCell>& cells,
                                          const std::vector<LinearTask>& tasks) {
  std::vector<std::string> keys;
  for (const LinearTask& task : tasks) {
    const auto& mdp = cells[task.cell].mdp;
    keys.push_back(linear_trial_key(mdp.dimension(), mdp.horizon(), task.n, task.trial));
  }
  return keys;
}

// The number of leading tasks (of `keys`) whose rows trials.csv holds
// complete and in order; InputError at a row of another sweep or position.
ResumePrefix scan_linear_prefix(const std::filesystem::path& path,
                                const std::vector<std::string>& keys) {
  std::vector<TaskRows> rows;
  for (const std::string& key : keys) rows.push_back({{key}});
  const std::string text = read_text_file(path);
  check_rows(text, path);
  return scan_resume_prefix(
      text, path, linear_trials_header(), rows, [&](std::string_view line, std::size_t number) {
        const LinearTrialRow row = parse_linear_trial_row(line, path.string(), number);
        return linear_trial_key(row.dimension, row.horizon, row.n, row.trial);
      });
}

// summary.json and summary.md from the rows of trials.csv.
void write_linear_summaries(const LinearSweepConfig& config, const std::filesystem::path& out) {
  const nlohmann::json summary =
      summarise_linear_sweep(config, read_linear_trials(out / "trials.csv"));
  write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  write_file_atomically(out / "summary.md", linear_summary_markdown(summary));
}

}  // namespace

SweepReport run_linear_sweep(const LinearSweepConfig& config, const SweepRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<LinearCell> cells = linear_cells(config);
  double rows = 0, largest_table = 0;
  for (const auto& cell : cells) {
    rows += static_cast<double>(cell.n.size()) * config.trials;
    largest_table =
        std::max(largest_table, step_matrices_bytes(cell.mdp.horizon(), cell.mdp.states(), 2));
  }
  require_run_fits(rows, std::max(1, options.threads), 16.0 * largest_table);
  const DirectoryLock lock = open_sweep_directory(options.out, options.resume);
  std::vector<LinearTask> tasks = linear_tasks(cells, config.trials);
  std::optional<SweepPartition> partition;
  if (options.shard) {
    partition = partition_linear(config, cells, tasks, options.shard->count);
    std::vector<LinearTask> owned;
    for (const std::size_t i : shard_task_indices(*partition, *options.shard))
      owned.push_back(tasks[i]);
    tasks = std::move(owned);
  }
  stamp_or_check(options.out, config.document,
                 options.shard ? std::optional<ShardStamp>({*options.shard, "linear", nullptr})
                               : std::nullopt);

  const auto trials_path = options.out / "trials.csv", timings_path = options.out / "timings.csv";
  std::size_t done = 0;
  if (std::filesystem::exists(trials_path)) {
    std::vector<std::string> keys = linear_task_keys(cells, tasks);
    const ResumePrefix prefix = scan_linear_prefix(trials_path, keys);
    keep_checked_prefix(trials_path, prefix.bytes, prefix.torn_header, linear_trials_header());
    done = prefix.tasks;
    keys.resize(done);
    keep_rows(timings_path, kTimingsHeader, keys, 4);
  } else {
    start_checked_file(trials_path, linear_trials_header());
    write_file_atomically(timings_path, std::string(kTimingsHeader) + "\n");
  }
  SweepReport report{tasks.size(), done, 0.0, 0.0};

  struct Timed {
    LinearTrialRow row;
    double seconds = 0;
  };
  CheckedAppendFile trials_file(trials_path, linear_trials_header());
  AppendFile timings_file(timings_path);
  std::vector<AppendFile*> synced = trials_file.files();
  synced.push_back(&timings_file);
  PeriodicSync sync(synced);
  Progress progress("linear " + config.name, tasks.size(), done, options.progress);
  const PoolLoad load = run_in_order(
      done, tasks.size(), options.threads,
      [&](std::size_t i) {
        stop_if_signalled();
        const auto trial_start = std::chrono::steady_clock::now();
        LinearTrialRow row = run_linear_trial(config, cells[tasks[i].cell], tasks[i]);
        return Timed{
            std::move(row),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - trial_start).count()};
      },
      [&](std::size_t i, Timed& result) {
        const auto& r = result.row;
        trials_file.append(format_linear_trial_row(r));
        timings_file.append(fmt::format("{},{},{},{},{:.3f}\n", r.dimension, r.horizon, r.n,
                                        r.trial, result.seconds));
        sync.sync_if_due();
        progress.update(i + 1);
      });
  sync.sync();
  progress.finish(tasks.size());
  report.busy_seconds = load.busy_seconds;
  report.cpu_seconds = load.cpu_seconds;

  if (options.shard) {
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_shard_report(options.out, *options.shard, *partition, report, 0,
                       std::max(1, options.threads));
    return report;
  }
  write_linear_summaries(config, options.out);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

MergeReport merge_linear_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                const std::filesystem::path& out) {
  const ShardDirectories shards = read_shard_directories(shard_dirs, "linear");
  const auto& first =
      *std::find_if(shards.begin(), shards.end(), [](const auto& s) { return s.has_value(); });
  const int count = first->shard.count;
  const LinearSweepConfig config =
      parse_linear_sweep_config(first->stamp["config"], (first->dir / "sweep.json").string());
  const std::vector<LinearCell> cells = linear_cells(config);
  const std::vector<LinearTask> tasks = linear_tasks(cells, config.trials);
  const SweepPartition partition = partition_linear(config, cells, tasks, count);
  const auto describe = [&](const LinearTask& task) {
    const auto& mdp = cells[task.cell].mdp;
    return fmt::format("d = {}, H = {}, N = {}, trial {}", mdp.dimension(), mdp.horizon(), task.n,
                       task.trial);
  };

  // Each shard's rows and times, task by task.
  std::vector<std::vector<std::string>> rows(static_cast<std::size_t>(count)),
      times(static_cast<std::size_t>(count));
  std::vector<ShardHolding> holdings;
  for (int k = 0; k < count; ++k) {
    std::vector<LinearTask> owned;
    for (const std::size_t i : shard_task_indices(partition, {k, count})) owned.push_back(tasks[i]);
    ShardHolding holding{owned.size(), 0, ""};
    const auto& s = shards[static_cast<std::size_t>(k)];
    const auto trials_path = s ? s->dir / "trials.csv" : std::filesystem::path();
    if (s && std::filesystem::exists(trials_path)) {
      const std::string text = read_text_file(trials_path);
      const ResumePrefix prefix = scan_linear_prefix(trials_path, linear_task_keys(cells, owned));
      if (prefix.tasks == owned.size() && prefix.bytes < text.size())
        throw InputError(
            fmt::format("{}: rows after the shard's last trial", trials_path.string()));
      holding.complete = prefix.tasks;
      std::size_t begin = linear_trials_header().size() + 1;
      for (const std::size_t end : prefix.ends) {
        rows[static_cast<std::size_t>(k)].push_back(text.substr(begin, end - begin));
        begin = end;
      }
      times[static_cast<std::size_t>(k)] = timing_lines(s->dir / "timings.csv", prefix.tasks);
    }
    if (holding.complete < holding.tasks) holding.first_missing = describe(owned[holding.complete]);
    holdings.push_back(std::move(holding));
  }
  require_complete_shards(shards, holdings, "ilgap linear sweep ...");
  const MergeReport report = merge_report(config.name, shards, partition);

  std::string trials = linear_trials_header() + "\n", timings = std::string(kTimingsHeader) + "\n";
  std::vector<std::size_t> position(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto k = static_cast<std::size_t>(partition.owner[i]);
    const std::size_t p = position[k]++;
    trials += rows[k][p];
    timings += times[k][p];
  }
  const DirectoryLock lock = open_merge_directory(out, shards, config.document);
  write_checked_file(out / "trials.csv", trials);
  write_file_atomically(out / "timings.csv", timings);
  write_linear_summaries(config, out);
  return report;
}

}  // namespace ilgap
