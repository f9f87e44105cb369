// ordered_pool.hpp: results delivered in task order, the same for any thread
// count, and the first failing task in order rethrown.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "ilgap/ordered_pool.hpp"
#include "ilgap/rng.hpp"

using ilgap::run_in_order;

namespace {

// A task whose result depends only on its index, and whose duration varies so
// that workers finish out of order.
std::uint64_t task(std::size_t i) {
  ilgap::Rng rng(ilgap::splitmix64(i));
  std::uint64_t x = 0;
  for (std::uint64_t k = 0, n = 1000 + rng() % 20000; k < n; ++k) x ^= rng();
  return x;
}

}  // namespace

TEST_CASE("the ordered pool delivers every result in task order for any thread count", "[pool]") {
  std::vector<std::uint64_t> expected;
  for (std::size_t i = 3; i < 60; ++i) expected.push_back(task(i));
  for (const int threads : {0, 1, 2, 3, 8}) {
    INFO("threads " << threads);
    std::vector<std::size_t> order;
    std::vector<std::uint64_t> results;
    run_in_order(3, 60, threads, task, [&](std::size_t i, std::uint64_t r) {
      order.push_back(i);
      results.push_back(r);
    });
    CHECK(results == expected);
    REQUIRE(order.size() == 57);
    for (std::size_t k = 0; k < order.size(); ++k) CHECK(order[k] == k + 3);
  }
}

TEST_CASE("the ordered pool names its workers, no more of them than tasks", "[pool]") {
  std::vector<int> worker_of(5, -1);
  run_in_order(
      0, 5, 16, [](std::size_t, int worker) { return worker; },
      [&](std::size_t i, int worker) { worker_of[i] = worker; });
  for (const int w : worker_of) {
    CHECK(w >= 0);
    CHECK(w < 5);  // min(16 threads, 5 tasks) workers
  }
  // One thread: everything on the calling thread, worker 0.
  const auto caller = std::this_thread::get_id();
  run_in_order(
      0, 4, 1,
      [&](std::size_t, int worker) { return std::this_thread::get_id() == caller && worker == 0; },
      [](std::size_t, bool same) { CHECK(same); });
}

TEST_CASE("the ordered pool delivers the results before the first failure, then rethrows it",
          "[pool]") {
  for (const int threads : {1, 2, 4}) {
    INFO("threads " << threads);
    std::vector<std::size_t> delivered;
    // Tasks 7 and 9 fail; 9 fails sooner, but 7 is first in order.
    const auto compute = [](std::size_t i) -> std::size_t {
      if (i == 7) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        throw std::runtime_error("task 7");
      }
      if (i == 9) throw std::runtime_error("task 9");
      return i;
    };
    CHECK_THROWS_WITH(run_in_order(0, 20, threads, compute,
                                   [&](std::size_t i, std::size_t) { delivered.push_back(i); }),
                      "task 7");
    CHECK(delivered == std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6});
  }
}

TEST_CASE("an exception from the delivery stops the pool and propagates", "[pool]") {
  std::atomic<std::size_t> computed{0};
  // 200 tasks of 1 ms on 2 workers take 100 ms; the delivery fails at task 5.
  const auto compute = [&](std::size_t i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++computed;
    return i;
  };
  CHECK_THROWS_WITH(run_in_order(0, 200, 2, compute,
                                 [](std::size_t i, std::size_t) {
                                   if (i == 5) throw std::runtime_error("deliver 5");
                                 }),
                    "deliver 5");
  CHECK(computed < 200);
}
