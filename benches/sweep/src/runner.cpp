// The sweep driver: a pool of workers computes trials in any order; one writer
// appends them to trials.csv strictly in canonical order, one trial's rows per
// write, so the file is always a prefix of the uninterrupted run's file. A
// shard runs the same way over its own trials (still in canonical order).
// Trials whose LP fails go to failures.csv, in the same order, and the sweep
// goes on. Both files are fsynced every second (and at the end), so a power
// cut loses at most the last second of trials.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/sweep.hpp"
#include "ilgap/sweep_partition.hpp"
#include "ilgap/trials_file.hpp"
#include "sweep_files.hpp"
#include "trial.hpp"

namespace ilgap {
namespace {

namespace fs = std::filesystem;

// trials.csv and failures.csv reach the disk at least this often.
constexpr auto kSyncInterval = std::chrono::seconds(1);

using detail::Task;
using detail::TrialKey;

// Keeps the longest prefix of complete trials that match the order of
// `tasks` and truncates the file after it (dropping a torn last line).
// Returns the number of trials kept. Trials listed in `failed` have no rows
// and are skipped.
std::size_t recover_prefix(const fs::path& path, const std::vector<detail::CellContext>& cells,
                           const std::vector<Task>& tasks, const SweepConfig& config,
                           const std::set<TrialKey>& failed) {
  const auto prefix =
      detail::scan_trials_prefix(read_text_file(path), path, cells, tasks, config, failed);
  if (prefix.torn_header) {
    write_file_atomically(path, std::string(kTrialsHeader) + "\n");
    return 0;
  }
  fs::resize_file(path, prefix.bytes);
  return prefix.trials;
}

// timings.csv follows trials.csv; on resume it is cut to the same trials.
void recover_timings(const fs::path& path, std::size_t rows) {
  if (!fs::exists(path)) return write_file_atomically(path, std::string(detail::kTimingsHeader) + "\n");
  const std::string text = read_text_file(path);
  std::size_t offset = 0;
  for (std::size_t line = 0; line <= rows; ++line) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) {
      // Fewer rows than trials: start the timings over rather than misalign them.
      return write_file_atomically(path, std::string(detail::kTimingsHeader) + "\n");
    }
    offset = newline + 1;
  }
  fs::resize_file(path, offset);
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

// Raises the workers' stop flag when the writer leaves, normally or by an
// exception (declared after the pool, so it runs before the pool joins).
struct StopOnExit {
  std::atomic<bool>& flag;
  ~StopOnExit() { flag = true; }
};

// An append-only file written with write(2) (one call per block, retried on
// short writes) and fsynced on request.
class AppendFile {
 public:
  explicit AppendFile(fs::path path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0)
      throw InputError(fmt::format("{}: cannot open for appending: {}", path_.string(),
                                   std::strerror(errno)));
  }
  ~AppendFile() { ::close(fd_); }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(std::string_view text) {
    while (!text.empty()) {
      const auto written = ::write(fd_, text.data(), text.size());
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0)
        throw InputError(fmt::format("{}: write failed: {} (the file keeps the trials written "
                                     "before; --resume continues it)",
                                     path_.string(), std::strerror(errno)));
      text.remove_prefix(static_cast<std::size_t>(written));
    }
  }
  void sync() {
    if (::fsync(fd_) != 0)
      throw InputError(fmt::format("{}: fsync failed: {}", path_.string(), std::strerror(errno)));
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

// shard.json: what this run of the shard predicted and measured (times are
// this run's only; a resumed shard's cover the trials it computed).
void write_shard_report(const fs::path& dir, const Shard& shard, const SweepPartition& partition,
                        const SweepReport& report, std::size_t failed, int threads) {
  std::uint64_t total = 0;
  for (const auto load : partition.load) total += load;
  const auto load = partition.load[static_cast<std::size_t>(shard.index)];
  const nlohmann::json shard_report = {
      {"shard", {{"index", shard.index}, {"count", shard.count}}},
      {"trials", report.trials},
      {"trials_resumed", report.trials_resumed},
      {"trials_failed", failed},
      {"predicted_cost", load},
      {"predicted_share", total == 0 ? 0.0 : static_cast<double>(load) / static_cast<double>(total)},
      {"predicted_imbalance", partition.predicted_imbalance()},
      {"threads", threads},
      {"seconds", report.seconds},
      {"busy_seconds", report.busy_seconds}};
  write_file_atomically(dir / "shard.json", shard_report.dump(2) + "\n");
}

}  // namespace

SweepReport run_sweep(const SweepConfig& config, const SweepRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code error;
  fs::create_directories(options.out, error);
  if (error || !fs::is_directory(options.out))
    throw InputError(fmt::format("{}: cannot create the output directory: {}",
                                 options.out.string(), error.message()));
  const auto trials_path = options.out / "trials.csv", timings_path = options.out / "timings.csv";
  if (fs::exists(trials_path) && !options.resume)
    throw InputError(fmt::format("{}: exists; pass --resume to continue it, or choose another --out",
                                 trials_path.string()));
  std::optional<SweepPartition> partition;
  if (options.shard) {
    if (options.shard->count < 1 || options.shard->index < 0 ||
        options.shard->index >= options.shard->count)
      throw InputError(fmt::format("shard {}: needs 0 <= i < K", to_string(*options.shard)));
    partition = partition_sweep(config, options.shard->count);
  }
  detail::stamp_or_check(options.out, config, options.shard);

  std::vector<detail::CellContext> cells;
  for (const auto& cell : sweep_cells(config)) cells.push_back(detail::make_cell_context(config, cell));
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
    std::size_t rows = 0;
    for (const auto& [key, line] : listed)
      if (kept_keys.contains(key)) {
        kept_failures += line;
        ++failed;
        ++rows;
      }
    write_file_atomically(failures_path, kept_failures);
    recover_timings(timings_path, (done - rows) * config.estimators.size());
  } else {
    write_file_atomically(trials_path, std::string(kTrialsHeader) + "\n");
    write_file_atomically(timings_path, std::string(detail::kTimingsHeader) + "\n");
    write_file_atomically(failures_path, std::string(detail::kFailuresHeader) + "\n");
  }
  SweepReport report{tasks.size(), done, 0.0, 0.0};

  AppendFile trials_file(trials_path), timings_file(timings_path), failures_file(failures_path);
  auto last_sync = std::chrono::steady_clock::now();
  const auto sync_all = [&] {
    trials_file.sync();
    failures_file.sync();
    timings_file.sync();
    last_sync = std::chrono::steady_clock::now();
  };

  // Workers take tasks in canonical order and park results until the writer
  // reaches them; at most a few results wait, since the writer never blocks long.
  std::mutex mutex;
  std::condition_variable ready;
  std::map<std::size_t, detail::TrialOutput> finished;
  std::exception_ptr failure;
  std::atomic<std::size_t> next{done};
  std::atomic<bool> stop{false};
  double busy_seconds = 0.0;  // summed over the workers: the load this run put on its cores
  auto worker = [&] {
    for (std::size_t i; !stop && (i = next++) < tasks.size();) {
      try {
        const auto trial_start = std::chrono::steady_clock::now();
        auto output = detail::run_trial(config, cells[tasks[i].cell], tasks[i].trial);
        const std::chrono::duration<double> trial_time = std::chrono::steady_clock::now() - trial_start;
        std::lock_guard lock(mutex);
        finished.emplace(i, std::move(output));
        busy_seconds += trial_time.count();
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      ready.notify_one();
    }
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::jthread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  Progress progress(options.shard ? config.name + " shard " + to_string(*options.shard) : config.name,
                    tasks.size(), done, options.progress);
  // A write error ends the sweep: the workers stop before the pool is joined.
  const StopOnExit stop_on_exit{stop};
  for (std::size_t i = done; i < tasks.size(); ++i) {
    detail::TrialOutput output;
    {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return finished.contains(i) || failure; });
      if (!finished.contains(i)) break;
      output = std::move(finished.extract(i).mapped());
    }
    if (output.failure) {
      failures_file.append(detail::format_failure(detail::task_key(cells, tasks[i]), *output.failure));
      if (failed++ == 0) first_failure = output.failure->message;
    } else {
      std::string timings;
      const std::string rows = format_block(output, timings);
      trials_file.append(rows);
      timings_file.append(timings);
    }
    if (std::chrono::steady_clock::now() - last_sync >= kSyncInterval) sync_all();
    progress.update(i + 1);
  }
  stop = true;
  pool.clear();
  if (failure) std::rethrow_exception(failure);
  sync_all();
  progress.finish(tasks.size());

  report.busy_seconds = busy_seconds;
  if (options.shard) {
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_shard_report(options.out, *options.shard, *partition, report, failed, threads);
  } else {
    write_summaries(config, options.out, read_trials(trials_path));
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (failed > 0)
    throw SolverError(
        detail::failed_trials_message(failed, tasks.size(), failures_path, first_failure));
  return report;
}

}  // namespace ilgap
