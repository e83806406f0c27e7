#include <doctest/doctest.h>

#include <atomic>
#include <vector>

#include "renderer/worker_pool.hpp"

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
