#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "base/worker_pool.hpp"

#if !FACET_TSAN
#include <tbb/global_control.h>
#include <tbb/info.h>
#endif

using facet::pipeline::WorkerPool;

namespace {

// oneTBB runs no more threads than its limit, by default the cores this process may use,
// and the pool asks for no more: tests of 3 and 8 threads on a smaller machine raise the
// limit while they run (oversubscribed, as on a machine with more cores).
struct AllowThreads {
#if !FACET_TSAN
  tbb::global_control control{tbb::global_control::max_allowed_parallelism,
                              std::size_t(std::max(8, tbb::info::default_concurrency()))};
#endif
};

int thread_limit() {
#if FACET_TSAN
  return 1 << 30;  // std::threads, as many as asked
#else
  return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
#endif
}

}  // namespace

TEST_CASE("WorkerPool runs every iteration exactly once, for any thread count") {
  const AllowThreads allow;
  for (int threads : {1, 2, 3, 8}) {
    WorkerPool pool(threads);
    CHECK(pool.threads() == threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<int> hits(257, 0);  // each iteration writes only its own slot
      pool.for_each(int(hits.size()), [&](int i) { hits[i] += i + 1; });
      for (int i = 0; i < int(hits.size()); ++i) REQUIRE(hits[i] == i + 1);
    }
  }
}

TEST_CASE("WorkerPool with one thread runs inline on the caller") {
  WorkerPool pool(1);
  std::atomic<int> sum{0};
  pool.for_each(10, [&](int i) { sum += i; });
  CHECK(sum == 45);
}

TEST_CASE("for_each_worker names a pool thread in [0, threads) that runs one call at a time") {
  const AllowThreads allow;
  for (int threads : {1, 2, 3, 8}) {
    INFO("threads ", threads);
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> busy(threads);
    std::atomic<int> out_of_range{0}, overlaps{0}, calls{0};
    for (int round = 0; round < 20; ++round) {
      pool.for_each_worker(64, [&](int, int worker) {
        if (worker < 0 || worker >= threads) {
          ++out_of_range;
          return;
        }
        if (busy[worker].fetch_add(1) != 0) ++overlaps;
        volatile int spin = 0;  // long enough for other threads to run at the same time
        for (int k = 0; k < 20000; ++k) spin = spin + k;
        busy[worker].fetch_sub(1);
        ++calls;
      });
    }
    CHECK(out_of_range == 0);
    CHECK(overlaps == 0);
    CHECK(calls == 20 * 64);
  }
}

TEST_CASE("threads() is the number of threads that really run: at most oneTBB's limit") {
  const int limit = thread_limit();
  for (int asked : {1, 2, 64, 256}) {
    INFO("asked ", asked, ", limit ", limit);
    WorkerPool pool(asked);
    CHECK(pool.threads() == std::min(asked, limit));
    std::mutex mutex;
    std::set<std::thread::id> seen;
    pool.for_each(4 * asked, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // long enough for every thread to join in
      const std::lock_guard lock(mutex);
      seen.insert(std::this_thread::get_id());
    });
    CHECK(int(seen.size()) <= pool.threads());
  }
  CHECK(WorkerPool(0).threads() >= 1);
  CHECK(WorkerPool(0).threads() <= limit);
}
