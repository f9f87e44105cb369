#include "ilgap/walker_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>

#include "ilgap/append_file.hpp"
#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep_merge.hpp"
#include "ilgap/sweep_partition.hpp"
#include "ilgap/walker_checkpoints.hpp"
#include "ilgap/walker_statistics.hpp"

namespace ilgap {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kTimingsHeader = "env,variant,n,seed,seconds,cpu_seconds";

struct Task {
  std::size_t cell = 0;
  int seed = 0, n = 0;
};

// Seed-major within a cell, as run_walker_experiment stores them.
std::vector<Task> grid_tasks(const std::vector<WalkerGridCell>& cells) {
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int seed = 0; seed < cells[c].experiment.seeds; ++seed)
      for (const int n : cells[c].experiment.ns) tasks.push_back({c, seed, n});
  return tasks;
}

// The identity of a task and of each of its rows: env, variant, n, seed.
std::string task_key(const std::string& env, const std::string& variant, int n, int seed) {
  return fmt::format("{},{},{},{}", env, variant, n, seed);
}

// The partition of a grid's tasks into shards (sweep_partition.hpp). Every
// trial counts the same: the games' environment-step budget dominates a
// trial, whatever N (docs/sweeps.md, "Load balance").
SweepPartition partition_grid(std::size_t tasks, int shards) {
  return partition_tasks(std::vector<std::uint64_t>(tasks, 1), shards);
}

std::string grid_header(const WalkerGridCell& cell) {
  return std::string(kWalkerGridColumns) + ',' + walker_trials_header(cell.experiment);
}

// A row's key from its fields env, variant and those at `n_column` and
// `seed_column`, for a file of `header`'s columns.
RowKey row_key(const fs::path& path, const std::string& header, std::size_t n_column,
               std::size_t seed_column) {
  const std::size_t columns = split_csv_record(header, path.string(), 1).size();
  return [=](std::string_view line, std::size_t number) {
    const auto f = split_csv_record(line, path.string(), number);
    if (f.size() != columns)
      throw InputError(fmt::format("{}: line {}: expected {} fields ({}), got {}", path.string(),
                                   number, columns, header, f.size()));
    return f[0] + ',' + f[1] + ',' + f[n_column] + ',' + f[seed_column];
  };
}

// The run's line at the foot of summary.md.
std::string run_line(const WalkerGridReport& report) {
  return fmt::format(
      "{} trials ({} found complete on disk); this run: {:.1f} s wall, {:.1f} s CPU in trials.",
      report.trials, report.resumed, report.seconds, report.cpu_seconds);
}

}  // namespace

std::string walker_grid_curves_header() {
  return std::string(kWalkerGridColumns) + ',' + kWalkerCurvesHeader;
}

std::string walker_grid_prefix_header() {
  return std::string(kWalkerGridColumns) + ',' + walker_prefix_header();
}

std::vector<std::string> walker_grid_estimators(const WalkerExperiment& experiment) {
  std::vector<std::string> names{"bc"};
  const bool scratch = experiment.game && experiment.game->start == walkers::GameStart::scratch;
  for (const GameSpec& g : experiment.games) {
    names.push_back(game_name(g));
    if (scratch) names.push_back(game_name(g) + "_avg");
  }
  return names;
}

WalkerGridReport run_walker_grid(const std::vector<WalkerGridCell>& cells, const json& config,
                                 const WalkerGridOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (cells.empty()) throw InputError("walker experiment: no (environment, variant) cells");
  for (const auto& cell : cells)
    if (cell.experiment.game.has_value() != cells.front().experiment.game.has_value())
      throw InputError("walker experiment: every cell needs a game, or none");
  double task_count = 0;
  for (const auto& cell : cells)
    task_count +=
        static_cast<double>(cell.experiment.seeds) * static_cast<double>(cell.experiment.ns.size());
  require_run_fits(task_count, std::max(1, options.threads), 0.0);
  const DirectoryLock lock = open_sweep_directory(options.out, options.resume);
  std::vector<Task> tasks = grid_tasks(cells);
  std::optional<SweepPartition> partition;
  if (options.shard) {
    partition = partition_grid(tasks.size(), options.shard->count);
    std::vector<Task> owned;
    for (const std::size_t i : shard_task_indices(*partition, *options.shard))
      owned.push_back(tasks[i]);
    tasks = std::move(owned);
  }
  stamp_or_check(options.out, config,
                 options.shard
                     ? std::optional<ShardStamp>({*options.shard, "walker", options.setup})
                     : std::nullopt);
  std::vector<TaskRows> rows;
  for (const Task& t : tasks)
    rows.push_back({{task_key(cells[t.cell].env, cells[t.cell].variant, t.n, t.seed)}});
  const bool games = cells.front().experiment.game.has_value();
  const std::string header = grid_header(cells.front()),
                    curves_header = walker_grid_curves_header();

  const auto trials_path = options.out / "trials.csv", curves_path = options.out / "curves.csv",
             timings_path = options.out / "timings.csv", prefix_path = options.out / "prefix.csv";
  const std::string prefix_header = walker_grid_prefix_header();
  std::size_t done = 0;
  if (fs::exists(trials_path)) {
    // Columns 2 and 4 are n and seed in trials.csv (env,variant,n,n1,seed,...)
    // and 2 and 3 in curves.csv (env,variant,n,seed,...).
    const std::string text = read_text_file(trials_path);
    check_rows(text, trials_path);
    const ResumePrefix trials =
        scan_resume_prefix(text, trials_path, header, rows, row_key(trials_path, header, 2, 4));
    keep_checked_prefix(trials_path, trials.bytes, trials.torn_header, header);
    done = trials.tasks;
    if (games) {
      if (!fs::exists(curves_path)) write_file_atomically(curves_path, curves_header + "\n");
      // Several rows per task, written before the task's trials row: the file
      // may hold rows of task `done`, which runs again (they are cut).
      std::vector<TaskRows> curve_rows(
          rows.begin(),
          rows.begin() + static_cast<std::ptrdiff_t>(std::min(done + 1, rows.size())));
      for (auto& task : curve_rows) task.repeated = true;
      const ResumePrefix curves =
          scan_resume_prefix(read_text_file(curves_path), curves_path, curves_header, curve_rows,
                             row_key(curves_path, curves_header, 2, 3));
      const std::size_t kept = std::min(curves.tasks, done);
      keep_file_prefix(curves_path, kept > 0 ? curves.ends[kept - 1] : curves_header.size() + 1,
                       curves.torn_header, curves_header);
    }
    // Both files' rows start env,variant,n,seed, as the tasks' keys do.
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < done; ++i) kept.push_back(rows[i].keys.front());
    keep_rows(timings_path, kTimingsHeader, kept, 4);
    keep_rows(prefix_path, prefix_header, kept, 4);
  } else {
    start_checked_file(trials_path, header);
    if (games) write_file_atomically(curves_path, curves_header + "\n");
    write_file_atomically(timings_path, std::string(kTimingsHeader) + "\n");
    write_file_atomically(prefix_path, prefix_header + "\n");
  }
  WalkerGridReport report{tasks.size(), done, 0, 0};

  struct Timed {
    WalkerTrial trial;
    double seconds = 0, cpu_seconds = 0;
  };
  CheckedAppendFile trials_file(trials_path, header);
  AppendFile timings_file(timings_path), prefix_file(prefix_path);
  std::optional<AppendFile> curves_file;
  if (games) curves_file.emplace(curves_path);
  std::vector<AppendFile*> synced = trials_file.files();
  synced.push_back(&timings_file);
  synced.push_back(&prefix_file);
  if (curves_file) synced.push_back(&*curves_file);
  PeriodicSync sync(synced);
  const auto checkpoints = [&](const WalkerGridCell& cell, const Task& t) {
    std::vector<std::string> names;
    for (const GameSpec& g : cell.experiment.games) names.push_back(game_name(g));
    return WalkerGameCheckpoints(options.out, cell.env, cell.variant, t.n, t.seed,
                                 std::move(names));
  };
  // A trial whose row was written before its games were removed keeps none.
  if (games)
    for (std::size_t i = 0; i < done; ++i) checkpoints(cells[tasks[i].cell], tasks[i]).remove();
  Progress progress(
      options.shard ? "walker experiment shard " + to_string(*options.shard) : "walker experiment",
      tasks.size(), done, options.progress);
  const PoolLoad load = run_in_order(
      done, tasks.size(), options.threads,
      [&](std::size_t i) {
        stop_if_signalled();
        const auto trial_start = std::chrono::steady_clock::now();
        const double cpu_start = thread_cpu_seconds();
        const WalkerGridCell& cell = cells[tasks[i].cell];
        const WalkerGameStore store = checkpoints(cell, tasks[i]).store();
        WalkerTrial trial =
            run_walker_trial(cell.experiment, tasks[i].seed, tasks[i].n, games ? &store : nullptr);
        return Timed{
            std::move(trial),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - trial_start).count(),
            thread_cpu_seconds() - cpu_start};
      },
      [&](std::size_t i, Timed& result) {
        const WalkerGridCell& cell = cells[tasks[i].cell];
        const std::string prefix = cell.env + ',' + cell.variant + ',';
        // Curves first: a trial counts as done once its trials row is written.
        if (curves_file)
          curves_file->append(walker_curve_rows(cell.experiment, result.trial, prefix));
        trials_file.append(prefix + walker_trial_fields(cell.experiment, result.trial) + "\n");
        timings_file.append(fmt::format("{}{},{},{:.3f},{:.3f}\n", prefix, tasks[i].n,
                                        tasks[i].seed, result.seconds, result.cpu_seconds));
        prefix_file.append(prefix + walker_prefix_fields(result.trial) + "\n");
        if (games) {
          sync.sync();  // the row is on disk before the games it replaces are gone
          checkpoints(cell, tasks[i]).remove();
        } else {
          sync.sync_if_due();
        }
        progress.update(i + 1);
      });
  sync.sync();
  std::error_code ignored;  // only once no trial keeps a game
  fs::remove(walker_checkpoints_root(options.out), ignored);
  progress.finish(tasks.size());
  report.cpu_seconds = load.cpu_seconds;
  if (options.shard) {
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_shard_report(
        options.out, *options.shard, *partition,
        {report.trials, report.resumed, report.seconds, load.busy_seconds, load.cpu_seconds}, 0,
        std::max(1, options.threads));
    return report;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_walker_grid_summary(cells, config, options.out, options.threads, run_line(report));
  return report;
}

MergeReport merge_walker_grid(const std::vector<WalkerGridCell>& cells, const json& config,
                              const std::vector<fs::path>& shard_dirs, const fs::path& out,
                              int threads) {
  const auto start = std::chrono::steady_clock::now();
  const ShardDirectories shards = read_shard_directories(shard_dirs, "walker");
  const auto& first =
      *std::find_if(shards.begin(), shards.end(), [](const auto& s) { return s.has_value(); });
  if (first->stamp.value("config", json()) != config)
    throw InputError(fmt::format("{}: its setup rebuilds another configuration than it records",
                                 (first->dir / "sweep.json").string()));
  const int count = first->shard.count;
  const std::vector<Task> tasks = grid_tasks(cells);
  const SweepPartition partition = partition_grid(tasks.size(), count);
  const bool games = cells.front().experiment.game.has_value();
  const std::string header = grid_header(cells.front()),
                    curves_header = walker_grid_curves_header();

  // Each shard's blocks of rows per task, in its own (canonical) order.
  struct Blocks {
    std::vector<std::string> trials, curves, timings, prefix;
  };
  std::vector<Blocks> blocks(static_cast<std::size_t>(count));
  std::vector<ShardHolding> holdings;
  const auto cut = [](const std::string& text, std::size_t begin,
                      const std::vector<std::size_t>& ends, std::vector<std::string>& into) {
    for (const std::size_t end : ends) into.push_back(text.substr(begin, end - begin)), begin = end;
  };
  for (int k = 0; k < count; ++k) {
    std::vector<TaskRows> rows;
    for (const std::size_t i : shard_task_indices(partition, {k, count})) {
      const Task& t = tasks[i];
      rows.push_back({{task_key(cells[t.cell].env, cells[t.cell].variant, t.n, t.seed)}});
    }
    ShardHolding holding{rows.size(), 0, ""};
    const auto& s = shards[static_cast<std::size_t>(k)];
    const auto trials_path = s ? s->dir / "trials.csv" : fs::path();
    if (s && fs::exists(trials_path)) {
      auto& b = blocks[static_cast<std::size_t>(k)];
      const std::string text = read_text_file(trials_path);
      check_rows(text, trials_path);
      const ResumePrefix prefix =
          scan_resume_prefix(text, trials_path, header, rows, row_key(trials_path, header, 2, 4));
      if (prefix.tasks == rows.size() && prefix.bytes < text.size())
        throw InputError(
            fmt::format("{}: rows after the shard's last trial", trials_path.string()));
      holding.complete = prefix.tasks;
      cut(text, header.size() + 1, prefix.ends, b.trials);
      if (games) {
        const auto curves_path = s->dir / "curves.csv";
        const std::string curves = fs::exists(curves_path) ? read_text_file(curves_path) : "";
        std::vector<TaskRows> curve_rows(rows.begin(), rows.begin() + prefix.tasks);
        for (auto& task : curve_rows) task.repeated = true;
        const ResumePrefix found =
            scan_resume_prefix(curves, curves_path, curves_header, curve_rows,
                               row_key(curves_path, curves_header, 2, 3));
        if (found.tasks < prefix.tasks)
          throw InputError(fmt::format(
              "{}: holds the learning curves of {} of the {} trials in trials.csv; run the "
              "shard again in a new directory",
              curves_path.string(), found.tasks, prefix.tasks));
        cut(curves, curves_header.size() + 1, found.ends, b.curves);
      }
      b.timings = timing_lines(s->dir / "timings.csv", prefix.tasks);
      // prefix.csv has one row per trial too (shards of older builds have none).
      if (const auto path = s->dir / "prefix.csv"; fs::exists(path))
        b.prefix = timing_lines(path, prefix.tasks);
    }
    if (holding.complete < holding.tasks) {
      const auto& key = rows[holding.complete].keys.front();
      holding.first_missing = fmt::format("(env,variant,n,seed) = ({})", key);
    }
    holdings.push_back(std::move(holding));
  }
  require_complete_shards(shards, holdings, "ilgap walker experiment ...");
  const MergeReport report = merge_report(config.value("preset", ""), shards, partition);

  std::string trials = header + "\n", curves = curves_header + "\n",
              timings = std::string(kTimingsHeader) + "\n",
              prefix = walker_grid_prefix_header() + "\n";
  // Merged only where every shard holds every trial's row (timing_lines pads with "").
  bool prefixes = true;
  for (const auto& b : blocks)
    prefixes = prefixes && b.prefix.size() == b.trials.size() &&
               std::none_of(b.prefix.begin(), b.prefix.end(),
                            [](const std::string& line) { return line.empty(); });
  std::vector<std::size_t> position(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto k = static_cast<std::size_t>(partition.owner[i]);
    const std::size_t p = position[k]++;
    trials += blocks[k].trials[p];
    if (games) curves += blocks[k].curves[p];
    timings += blocks[k].timings[p];
    if (prefixes) prefix += blocks[k].prefix[p];
  }
  const DirectoryLock lock = open_merge_directory(out, shards, config);
  write_checked_file(out / "trials.csv", trials);
  if (games) write_file_atomically(out / "curves.csv", curves);
  write_file_atomically(out / "timings.csv", timings);
  if (prefixes) write_file_atomically(out / "prefix.csv", prefix);
  const WalkerGridReport merged{
      tasks.size(), tasks.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0};
  write_walker_grid_summary(cells, config, out, threads, run_line(merged));
  return report;
}

}  // namespace ilgap
