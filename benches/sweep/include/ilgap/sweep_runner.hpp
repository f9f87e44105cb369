#pragma once
// The machinery of a resumable, multi-threaded sweep, shared by the tabular
// sweeps (sweep.hpp) and the linear ones (linear_sweep.hpp):
//  - the output directory and its sweep.json stamp (a resumed run must hold
//    the same configuration);
//  - append-only files, one write(2) per trial, fsynced at least every second;
//  - cutting a file back to the trials it holds complete;
//  - a pool of workers whose results are written strictly in task order, so
//    that the files are identical for any thread count and any interruption
//    followed by a resume.
// What a trial is and how its rows look is the caller's.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/stop_signal.hpp"
#include "ilgap/sweep_partition.hpp"

namespace ilgap {

// Creates `dir`; InputError if it cannot, or if DIR/trials.csv exists and
// `resume` is false (a finished or interrupted sweep is never overwritten).
void open_sweep_directory(const std::filesystem::path& dir, bool resume);

// sweep.json: the version, the configuration document and, for a shard, which one.
nlohmann::json sweep_stamp(const nlohmann::json& config_document, const std::optional<Shard>& shard);
// Reads DIR/sweep.json; throws InputError if it is missing or malformed.
nlohmann::json read_stamp(const std::filesystem::path& dir);
// The shard a stamp names (none for a whole sweep); InputError if malformed.
std::optional<Shard> stamp_shard(const nlohmann::json& stamp, const std::filesystem::path& dir);
// Writes the stamp into a new directory, or checks that an existing one holds
// the same configuration (and the same shard); InputError otherwise.
void stamp_or_check(const std::filesystem::path& dir, const nlohmann::json& config_document,
                    const std::optional<Shard>& shard);

// Keeps the first `bytes` of the file at `path` (the complete trials a scan
// found), or rewrites it as `header` alone when it held only a torn header.
void keep_file_prefix(const std::filesystem::path& path, std::size_t bytes, bool torn_header,
                      const std::string& header);
// A file of one line per row after `header` (timings.csv) cut to `rows` rows;
// started over (header only) if missing or shorter, rather than misaligned.
void keep_rows(const std::filesystem::path& path, std::size_t rows, const std::string& header);

// An append-only file written with write(2), one call per block (retried on
// short writes), so that a killed process leaves whole blocks and at most one
// torn last one. Errors are InputErrors naming the file.
class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(std::string_view text);
  void sync();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// Syncs a set of files together, at most once per `interval` through
// sync_if_due() and unconditionally through sync(): a power cut loses at most
// the last interval's trials.
class PeriodicSync {
 public:
  explicit PeriodicSync(std::vector<AppendFile*> files,
                        std::chrono::steady_clock::duration interval = std::chrono::seconds(1));
  void sync_if_due();
  void sync();

 private:
  std::vector<AppendFile*> files_;
  std::chrono::steady_clock::duration interval_;
  std::chrono::steady_clock::time_point last_;
};

// Time in the tasks, summed over the workers: wall time (what the run waited
// for, on a loaded machine too) and the threads' CPU time (the work itself).
struct RunLoad {
  double busy_seconds = 0.0;
  double cpu_seconds = 0.0;
};

// The calling thread's CPU time so far.
double thread_cpu_seconds();

// Computes tasks first, …, count − 1 with `compute(i)` on `threads` workers
// (taken in increasing order, finished in any) and hands each result to
// `write(i, result)` on the calling thread strictly in order of i. An
// exception from `compute` stops the workers and is rethrown once they have
// joined (results after the failed task are not written); one from `write`
// stops them too and propagates. Returns the time spent in `compute`, summed
// over the workers.
template <class Result, class Compute, class Write>
RunLoad run_in_order(std::size_t first, std::size_t count, int threads, Compute compute,
                    Write write) {
  std::mutex mutex;
  std::condition_variable ready;
  std::map<std::size_t, Result> finished;  // computed, waiting for their predecessors
  std::exception_ptr failure;
  std::atomic<std::size_t> next{first};
  std::atomic<bool> stop{false};
  const int workers = std::max(1, threads);
  int workers_left = workers;  // guarded by mutex
  RunLoad load;
  auto worker = [&] {
    // SIGINT or SIGTERM (stop_signal.hpp): no new task; the writer stops at the gap.
    for (std::size_t i; !stop && stop_signal() == 0 && (i = next++) < count;) {
      try {
        const auto start = std::chrono::steady_clock::now();
        const double cpu_start = thread_cpu_seconds();
        Result result = compute(i);
        const double cpu = thread_cpu_seconds() - cpu_start;
        const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
        std::lock_guard lock(mutex);
        finished.emplace(i, std::move(result));
        load.busy_seconds += took.count();
        load.cpu_seconds += cpu;
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      ready.notify_one();
    }
    std::lock_guard lock(mutex);
    --workers_left;
    ready.notify_one();
  };
  bool written_all = true;
  {
    // Raises the stop flag when the writer leaves, normally or by an exception
    // (declared after the pool, so it runs before the pool joins).
    struct StopOnExit {
      std::atomic<bool>& flag;
      ~StopOnExit() { flag = true; }
    };
    std::vector<std::jthread> pool;
    for (int t = 0; t < workers; ++t) pool.emplace_back(worker);
    const StopOnExit stop_on_exit{stop};
    for (std::size_t i = first; i < count; ++i) {
      std::optional<Result> result;
      {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return finished.contains(i) || failure || workers_left == 0; });
        if (!finished.contains(i)) {
          written_all = false;
          break;
        }
        result.emplace(std::move(finished.extract(i).mapped()));
      }
      write(i, *result);
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (!written_all)
    throw Interrupted(stop_signal(), std::string(stop_signal() == SIGTERM ? "SIGTERM" : "SIGINT") +
                                         ": stopped between trials; the files hold every trial "
                                         "before, and --resume continues");
  return load;
}

}  // namespace ilgap
