#include <doctest/doctest.h>

#include <atomic>
#include <vector>

#include "base/worker_pool.hpp"

using facet::pipeline::WorkerPool;

TEST_CASE("WorkerPool runs every iteration exactly once, for any thread count") {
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
