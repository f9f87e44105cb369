#pragma once
// The one thread pool of ilgap: tasks computed on several workers, results
// delivered to the caller strictly in task order. Whatever a result depends
// on is the task's own (its index, its seed), so every output built from the
// delivered results is bit-identical for any thread count. Sweeps append rows
// with it, batches of walker episodes fill their slots with it, and the search
// sums its trials' gaps with it.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

namespace ilgap {

// Time in the tasks, summed over the workers: wall time (what the run waited
// for, on a loaded machine too) and the threads' CPU time (the work itself).
struct PoolLoad {
  double busy_seconds = 0.0;
  double cpu_seconds = 0.0;
};

// The calling thread's CPU time so far.
double thread_cpu_seconds();

namespace detail {

// compute(i, worker) where the task wants to know its thread, else compute(i).
template <class Compute>
decltype(auto) call_task(Compute& compute, std::size_t i, int worker) {
  if constexpr (std::is_invocable_v<Compute&, std::size_t, int>)
    return compute(i, worker);
  else
    return compute(i);
}

}  // namespace detail

// Computes tasks first, …, count − 1 with compute(i), or compute(i, worker)
// with worker in [0, threads) naming the thread (for per-thread workspaces),
// on min(threads, count − first) workers that take tasks in increasing order
// and finish them in any; hands each result to deliver(i, result) on the
// calling thread strictly in order of i. With one worker everything runs on
// the calling thread. When compute(i) throws, no further task is started,
// the results before i are still delivered, and the exception is rethrown
// once the workers have joined: the first failing task in order, for any
// thread count. An exception from deliver stops the workers too and
// propagates. Returns the time spent in compute, summed over the workers.
template <class Compute, class Deliver>
PoolLoad run_in_order(std::size_t first, std::size_t count, int threads, Compute compute,
                      Deliver deliver) {
  using Result = std::decay_t<decltype(detail::call_task(compute, first, 0))>;
  PoolLoad load;
  std::mutex mutex;
  const auto timed = [&](std::size_t i, int worker) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu_seconds();
    Result result = detail::call_task(compute, i, worker);
    const double cpu = thread_cpu_seconds() - cpu_start;
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    std::lock_guard lock(mutex);
    load.busy_seconds += took.count();
    load.cpu_seconds += cpu;
    return result;
  };
  if (first >= count) return load;
  const auto workers = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), count - first));
  if (workers == 1) {
    for (std::size_t i = first; i < count; ++i) {
      Result result = timed(i, 0);
      deliver(i, result);
    }
    return load;
  }

  struct Finished {
    std::optional<Result> result;
    std::exception_ptr failure;
  };
  std::condition_variable ready;
  std::map<std::size_t, Finished> finished;  // computed, waiting for their predecessors
  std::atomic<std::size_t> next{first};
  std::atomic<bool> stop{false};
  // Tasks are taken in increasing order, so once task i is taken every task
  // before it is too, and finishes: the writer never waits for one not taken.
  const auto work = [&](int worker) {
    for (std::size_t i; !stop && (i = next++) < count;) {
      Finished done;
      try {
        done.result.emplace(timed(i, worker));
      } catch (...) {
        done.failure = std::current_exception();
        stop = true;
      }
      {
        std::lock_guard lock(mutex);
        finished.emplace(i, std::move(done));
      }
      ready.notify_one();
    }
  };
  std::exception_ptr failure;
  {
    // Raises the stop flag when the writer leaves, normally or by an exception
    // (declared after the pool, so it runs before the pool joins).
    struct StopOnExit {
      std::atomic<bool>& flag;
      ~StopOnExit() { flag = true; }
    };
    std::vector<std::jthread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work, w);
    const StopOnExit stop_on_exit{stop};
    for (std::size_t i = first; i < count; ++i) {
      Finished done;
      {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return finished.contains(i); });
        done = std::move(finished.extract(i).mapped());
      }
      if (done.failure) {
        failure = done.failure;
        break;
      }
      deliver(i, *done.result);
    }
  }
  if (failure) std::rethrow_exception(failure);
  return load;
}

}  // namespace ilgap
