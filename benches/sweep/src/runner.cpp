// The sweep driver: a pool of workers computes trials in any order; one writer
// appends them to trials.csv strictly in canonical order, one trial's rows per
// write, so the file is always a prefix of the uninterrupted run's file.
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
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/sweep.hpp"
#include "trial.hpp"

namespace ilgap {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTimingsHeader = "instance,horizon,n,trial,estimator,lp_seconds";
constexpr const char* kFailuresHeader = "instance,states,actions,horizon,n,trial,estimator,message";
// trials.csv and failures.csv reach the disk at least this often.
constexpr auto kSyncInterval = std::chrono::seconds(1);

struct Task {
  std::size_t cell;
  int trial;
};

std::vector<Task> canonical_tasks(std::size_t cells, int trials) {
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < cells; ++c)
    for (int k = 0; k < trials; ++k) tasks.push_back({c, k});
  return tasks;
}

// The configuration a directory was started with; a resumed or repeated run
// must use the same one.
void stamp_or_check_config(const SweepConfig& config, const fs::path& dir) {
  const auto stamp = dir / "sweep.json";
  const nlohmann::json current = {{"ilgap_version", ILGAP_VERSION}, {"config", config.document}};
  if (!fs::exists(stamp)) return write_file_atomically(stamp, current.dump(2) + "\n");
  nlohmann::json previous;
  try {
    previous = nlohmann::json::parse(read_text_file(stamp));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: malformed JSON: {}", stamp.string(), e.what()));
  }
  if (previous.value("config", nlohmann::json()) != config.document)
    throw InputError(fmt::format("{}: this directory holds a different sweep configuration; "
                                 "use a new --out directory",
                                 stamp.string()));
}

// (instance, S, A, H, N, trial): a trial as failures.csv names it.
using TrialKey = std::tuple<std::string, int, int, int, int, int>;

TrialKey task_key(const std::vector<detail::CellContext>& cells, const Task& task) {
  const auto& mdp = cells[task.cell].mdp;
  return {mdp.name(), mdp.states(), mdp.actions(), mdp.horizon(), cells[task.cell].cell.parameters.n,
          task.trial};
}

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string format_failure(const TrialKey& key, const detail::TrialFailure& failure) {
  const auto& [instance, states, actions, horizon, n, trial] = key;
  return fmt::format("{},{},{},{},{},{},{},{}\n", instance, states, actions, horizon, n, trial,
                     to_string(failure.estimator), csv_quoted(failure.message));
}

// The complete lines of failures.csv after its header, with their keys.
std::vector<std::pair<TrialKey, std::string>> read_failures(const fs::path& path) {
  std::vector<std::pair<TrialKey, std::string>> failures;
  if (!fs::exists(path)) return failures;
  const std::string text = read_text_file(path);
  std::size_t offset = text.find('\n');
  for (std::size_t line = 2; offset != std::string::npos; ++line) {
    const auto end = text.find('\n', offset + 1);
    if (end == std::string::npos) break;  // a torn last line: that trial runs again
    const std::string row = text.substr(offset + 1, end - offset - 1);
    offset = end;
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (int k = 0; k < 6; ++k) {
      const auto comma = row.find(',', start);
      if (comma == std::string::npos)
        throw InputError(fmt::format("{}: line {}: expected {}", path.string(), line, kFailuresHeader));
      cells.push_back(row.substr(start, comma - start));
      start = comma + 1;
    }
    const auto integer = [&](std::size_t k) {
      try {
        return std::stoi(cells[k]);
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: line {}: field {}: '{}' is not an integer", path.string(),
                                     line, k + 1, cells[k]));
      }
    };
    failures.push_back({{cells[0], integer(1), integer(2), integer(3), integer(4), integer(5)},
                        row + "\n"});
  }
  return failures;
}

// Keeps the longest prefix of complete trials that match the canonical order
// and truncates the file after it (dropping a torn last line). Returns the
// number of trials kept.
// Trials listed in `failed` have no rows and are skipped.
std::size_t recover_prefix(const fs::path& path, const std::vector<detail::CellContext>& cells,
                           const std::vector<Task>& tasks, const SweepConfig& config,
                           const std::set<TrialKey>& failed) {
  const std::string text = read_text_file(path);
  const std::string header = std::string(kTrialsHeader) + "\n";
  if (text.compare(0, header.size(), header) != 0) {
    if (header.compare(0, text.size(), text) == 0) {  // torn header
      write_file_atomically(path, header);
      return 0;
    }
    throw InputError(fmt::format("{}: line 1: not a trials.csv header", path.string()));
  }
  std::size_t offset = header.size(), kept = 0, line_number = 2;
  const std::size_t per_trial = config.estimators.size();
  while (kept < tasks.size()) {
    if (failed.contains(task_key(cells, tasks[kept]))) {
      ++kept;
      continue;
    }
    std::size_t end = offset;
    bool complete = true;
    for (std::size_t r = 0; r < per_trial && complete; ++r) {
      const auto newline = text.find('\n', end);
      if (newline == std::string::npos) {
        complete = false;
        break;
      }
      const TrialRow row =
          parse_trial_row(text.substr(end, newline - end), path.string(), line_number + r);
      const auto& cell = cells[tasks[kept].cell];
      if (row.instance != cell.mdp.name() || row.horizon != cell.mdp.horizon() ||
          row.n != cell.cell.parameters.n || row.trial != tasks[kept].trial ||
          row.estimator != config.estimators[r])
        throw InputError(fmt::format("{}: line {}: row does not belong to this sweep at this "
                                     "position; use a new --out directory",
                                     path.string(), line_number + r));
      end = newline + 1;
    }
    if (!complete) break;
    offset = end;
    line_number += per_trial;
    ++kept;
  }
  fs::resize_file(path, offset);
  return kept;
}

// timings.csv follows trials.csv; on resume it is cut to the same trials.
void recover_timings(const fs::path& path, std::size_t rows) {
  if (!fs::exists(path)) return write_file_atomically(path, std::string(kTimingsHeader) + "\n");
  const std::string text = read_text_file(path);
  std::size_t offset = 0;
  for (std::size_t line = 0; line <= rows; ++line) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) {
      // Fewer rows than trials: start the timings over rather than misalign them.
      return write_file_atomically(path, std::string(kTimingsHeader) + "\n");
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
  stamp_or_check_config(config, options.out);

  std::vector<detail::CellContext> cells;
  for (const auto& cell : sweep_cells(config)) cells.push_back(detail::make_cell_context(config, cell));
  const auto tasks = canonical_tasks(cells.size(), config.trials);

  const auto failures_path = options.out / "failures.csv";
  std::size_t done = 0, failed = 0;
  std::string first_failure;
  if (fs::exists(trials_path)) {
    const auto listed = read_failures(failures_path);
    std::set<TrialKey> failed_keys;
    for (const auto& [key, line] : listed) failed_keys.insert(key);
    done = recover_prefix(trials_path, cells, tasks, config, failed_keys);
    // Keep the failures of the kept prefix (the others run again).
    std::set<TrialKey> kept_keys;
    for (std::size_t i = 0; i < done; ++i) kept_keys.insert(task_key(cells, tasks[i]));
    std::string kept_failures = std::string(kFailuresHeader) + "\n";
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
    write_file_atomically(timings_path, std::string(kTimingsHeader) + "\n");
    write_file_atomically(failures_path, std::string(kFailuresHeader) + "\n");
  }
  SweepReport report{tasks.size(), done, 0.0};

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
  auto worker = [&] {
    for (std::size_t i; !stop && (i = next++) < tasks.size();) {
      try {
        auto output = detail::run_trial(config, cells[tasks[i].cell], tasks[i].trial);
        std::lock_guard lock(mutex);
        finished.emplace(i, std::move(output));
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

  Progress progress(config.name, tasks.size(), done, options.progress);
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
      failures_file.append(format_failure(task_key(cells, tasks[i]), *output.failure));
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

  write_summaries(config, options.out, read_trials(trials_path));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (failed > 0) {
    if (first_failure.empty()) {  // all failures were resumed: quote the file's first line
      first_failure = read_failures(failures_path).front().second;
      first_failure.pop_back();
    }
    throw SolverError(fmt::format(
        "{} of {} trials failed and were left out of trials.csv and the summaries (listed in {}); "
        "the first: {}",
        failed, tasks.size(), failures_path.string(), first_failure));
  }
  return report;
}

}  // namespace ilgap
