// The tabular sweep driver: through run_in_order (ordered_pool.hpp) a pool of
// workers computes trials in any order and one writer appends them to
// trials.csv strictly in canonical order, one trial's rows per write, so the
// file is always a prefix of the uninterrupted run's file. A shard runs the
// same way over its own trials (still in canonical order). Trials whose LP
// fails go to failures.csv, in the same order, and the sweep goes on. The
// files are fsynced every second (and at the end), so a power cut loses at
// most the last second of trials.
#include <malloc.h>

#include <algorithm>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "ilgap/append_file.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/sweep_merge.hpp"
#include "ilgap/sweep_partition.hpp"
#include "ilgap/trials_file.hpp"
#include "sweep_files.hpp"
#include "trial.hpp"

namespace ilgap {
namespace {

namespace fs = std::filesystem;

using detail::Task;
using detail::TrialKey;

// Keeps the longest prefix of complete trials that match the order of
// `tasks` and truncates the file after it (dropping a torn last line).
// Returns the number of trials kept. Trials listed in `failed` have no rows
// and are skipped.
std::size_t recover_prefix(const fs::path& path, const std::vector<detail::CellContext>& cells,
                           const std::vector<Task>& tasks, const SweepConfig& config,
                           const std::set<TrialKey>& failed) {
  const std::string text = read_text_file(path);
  check_rows(text, path);
  const auto prefix = detail::scan_trials_prefix(text, path, cells, tasks, config, failed);
  keep_checked_prefix(path, prefix.bytes, prefix.torn_header, kTrialsHeader);
  return prefix.tasks;
}

std::string format_block(const detail::TrialOutput& output, std::string& timings) {
  std::string rows;
  for (std::size_t k = 0; k < output.rows.size(); ++k) {
    const auto& r = output.rows[k];
    rows += format_trial_row(r);
    timings += fmt::format("{},{},{},{},{},{:.6g}\n", r.instance, r.horizon, r.n, r.trial,
                           to_string(r.estimator), output.lp_seconds[k]);
  }
  return rows;
}

}  // namespace

SweepReport run_sweep(const SweepConfig& config, const SweepRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Every trial allocates and frees the same datasets, tables and LP work
  // arrays. By default glibc returns freed memory to the kernel and maps large
  // blocks afresh, so each trial page-faults them in again (a third of a small
  // trial's time); keep them in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  std::vector<detail::CellContext> cells;
  double largest_table = 0;
  for (const auto& cell : sweep_cells(config)) {
    cells.push_back(detail::make_cell_context(config, cell));
    const auto& mdp = cells.back().mdp;
    largest_table =
        std::max(largest_table, step_matrices_bytes(mdp.horizon(), mdp.states(), mdp.actions()));
  }
  require_run_fits(static_cast<double>(cells.size()) * config.trials *
                       static_cast<double>(config.estimators.size()),
                   std::max(1, options.threads), 16.0 * largest_table);
  const DirectoryLock lock = open_sweep_directory(options.out, options.resume);
  const auto trials_path = options.out / "trials.csv", timings_path = options.out / "timings.csv";
  std::optional<SweepPartition> partition;
  if (options.shard) {
    if (options.shard->count < 1 || options.shard->index < 0 ||
        options.shard->index >= options.shard->count)
      throw InputError(fmt::format("shard {}: needs 0 <= i < K", to_string(*options.shard)));
    partition = partition_sweep(config, options.shard->count);
  }
  stamp_or_check(
      options.out, config.document,
      options.shard ? std::optional<ShardStamp>({*options.shard, "sweep", nullptr}) : std::nullopt);

  const auto tasks = partition ? detail::shard_tasks(*partition, *options.shard, config.trials)
                               : detail::canonical_tasks(cells.size(), config.trials);

  const auto failures_path = options.out / "failures.csv";
  std::size_t done = 0, failed = 0;
  std::string first_failure;
  if (fs::exists(trials_path)) {
    const auto listed = detail::read_failures(failures_path);
    std::set<TrialKey> failed_keys;
    for (const auto& [key, line] : listed) failed_keys.insert(key);
    done = recover_prefix(trials_path, cells, tasks, config, failed_keys);
    // Keep the failures of the kept prefix (the others run again).
    std::set<TrialKey> kept_keys;
    for (std::size_t i = 0; i < done; ++i) kept_keys.insert(detail::task_key(cells, tasks[i]));
    std::string kept_failures = std::string(detail::kFailuresHeader) + "\n";
    for (const auto& [key, line] : listed)
      if (kept_keys.contains(key)) {
        kept_failures += line;
        ++failed;
      }
    write_file_atomically(failures_path, kept_failures);
    // timings.csv has a row per estimator of each kept trial that did not fail.
    std::vector<std::string> timed;
    for (std::size_t i = 0; i < done; ++i) {
      const TrialKey key = detail::task_key(cells, tasks[i]);
      if (failed_keys.contains(key)) continue;
      const auto& [instance, states, actions, horizon, n, trial] = key;
      for (const Algorithm e : config.estimators)
        timed.push_back(fmt::format("{},{},{},{},{}", instance, horizon, n, trial, to_string(e)));
    }
    keep_rows(timings_path, detail::kTimingsHeader, timed, 5);
  } else {
    start_checked_file(trials_path, kTrialsHeader);
    write_file_atomically(timings_path, std::string(detail::kTimingsHeader) + "\n");
    write_file_atomically(failures_path, std::string(detail::kFailuresHeader) + "\n");
  }
  SweepReport report{tasks.size(), done, 0.0, 0.0};

  CheckedAppendFile trials_file(trials_path, kTrialsHeader);
  AppendFile timings_file(timings_path), failures_file(failures_path);
  std::vector<AppendFile*> synced = trials_file.files();
  synced.insert(synced.end(), {&failures_file, &timings_file});
  PeriodicSync sync(synced);
  Progress progress(
      options.shard ? config.name + " shard " + to_string(*options.shard) : config.name,
      tasks.size(), done, options.progress);
  const PoolLoad load = run_in_order(
      done, tasks.size(), options.threads,
      [&](std::size_t i) {
        stop_if_signalled();
        return detail::run_trial(config, cells[tasks[i].cell], tasks[i].trial);
      },
      [&](std::size_t i, detail::TrialOutput& output) {
        if (output.failure) {
          failures_file.append(
              detail::format_failure(detail::task_key(cells, tasks[i]), *output.failure));
          if (failed++ == 0) first_failure = output.failure->message;
        } else {
          std::string timings;
          const std::string rows = format_block(output, timings);
          trials_file.append(rows);
          timings_file.append(timings);
        }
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
    write_shard_report(options.out, *options.shard, *partition, report, failed,
                       std::max(1, options.threads));
  } else {
    write_summaries(config, options.out, read_trials(trials_path));
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (failed > 0)
    throw SolverError(
        detail::failed_trials_message(failed, tasks.size(), failures_path, first_failure));
  return report;
}

}  // namespace ilgap
