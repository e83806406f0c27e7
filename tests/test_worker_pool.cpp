#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "base/worker_pool.hpp"
#include "support/caller_pools.hpp"
#include "support/tasking_flavor.hpp"

#if FACET_USE_ONETBB
#include <tbb/global_control.h>
#include <tbb/info.h>
#endif

using facet::pipeline::WorkerPool;

namespace {

// oneTBB runs no more threads than its limit, by default the cores this process may use,
// and the pool asks for no more: tests of 3 and 8 threads on a smaller machine raise the
// limit while they run (oversubscribed, as on a machine with more cores).
struct AllowThreads {
#if FACET_USE_ONETBB
  tbb::global_control control{tbb::global_control::max_allowed_parallelism,
                              std::size_t(std::max(8, tbb::info::default_concurrency()))};
#endif
};

int thread_limit() {
#if !FACET_HAS_THREADS
  return 1;  // FACET_TASKING=none: the default pool is the calling thread alone
#elif !FACET_USE_ONETBB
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
    CHECK(pool.threads() == facet::test::threads_run(threads));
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

namespace {

struct Backend {
  const char* name;
  facet::Tasking tasking;
  facet::CallerPool pool;
};

std::vector<Backend> backends() {
  std::vector<Backend> out = {
      {"caller, serial", facet::Tasking::caller, facet::testing::serial_pool()},
      {"caller, a thread per job", facet::Tasking::caller, facet::testing::thread_per_job_pool()},
      {"caller, runs no job", facet::Tasking::caller, facet::testing::no_jobs_pool()},
      {"none", facet::Tasking::none, {}}};
  if (facet::pipeline::tasking_available(facet::Tasking::std_threads))
    out.push_back({"std_threads", facet::Tasking::std_threads, {}});
  if (facet::pipeline::tasking_available(facet::Tasking::onetbb)) out.push_back({"onetbb", facet::Tasking::onetbb, {}});
  return out;
}

}  // namespace

TEST_CASE("every tasking runs every iteration exactly once, naming a worker that runs one call at a time") {
  const AllowThreads allow;
  for (const Backend& b : backends())
    for (int threads : {2, 3, 8}) {
      INFO(b.name, ", threads ", threads);
      WorkerPool pool(threads, b.tasking, b.pool);
      CHECK(pool.threads() == (b.tasking == facet::Tasking::onetbb ? std::min(threads, thread_limit())
                               : b.tasking == facet::Tasking::none ? 1
                                                                   : threads));
      CHECK(pool.tasking() == facet::pipeline::resolve_tasking(b.tasking));
      std::vector<std::atomic<int>> busy(std::size_t(pool.threads()));
      std::atomic<int> out_of_range{0}, overlaps{0};
      // Fewer iterations than threads too: a loop then runs on at most that many.
      for (int round = 0; round < 20; ++round) {
        std::vector<int> hits(std::size_t(round % 4 == 0 ? 1 : round % 4 == 1 ? 2 : round % 4 == 2 ? 5 : 67), 0);
        pool.for_each_worker(int(hits.size()), [&](int i, int worker) {
          if (worker < 0 || worker >= pool.threads()) {
            ++out_of_range;
            return;
          }
          if (busy[std::size_t(worker)].fetch_add(1) != 0) ++overlaps;
          volatile int spin = 0;
          for (int k = 0; k < 2000; ++k) spin = spin + k;
          busy[std::size_t(worker)].fetch_sub(1);
          hits[std::size_t(i)] += i + 1;
        });
        for (int i = 0; i < int(hits.size()); ++i) REQUIRE(hits[std::size_t(i)] == i + 1);
      }
      CHECK(out_of_range == 0);
      CHECK(overlaps == 0);
    }
}

TEST_CASE("a caller pool gets at most threads jobs a loop, never more than the iterations") {
  struct Seen {
    int calls = 0, most_jobs = 0;
  } seen;
  const facet::CallerPool pool{[](void* user, int jobs, facet::CallerPool::Job job, void* context) {
                                 auto& s = *static_cast<Seen*>(user);
                                 ++s.calls;
                                 s.most_jobs = std::max(s.most_jobs, jobs);
                                 for (int j = 0; j < jobs; ++j) job(context, j);
                               },
                               &seen};
  WorkerPool workers(4, facet::Tasking::caller, pool);
  int sum = 0;
  workers.for_each(100, [&](int i) { sum += i; });
  CHECK(sum == 4950);
  CHECK(seen.calls == 1);
  CHECK(seen.most_jobs == 4);
  workers.for_each(3, [&](int) {});
  CHECK(seen.most_jobs == 4);
  CHECK(seen.calls == 2);
  workers.for_each(1, [&](int) {});  // one iteration runs inline: no call
  CHECK(seen.calls == 2);
}

TEST_CASE("FACET_TASKING: which taskings the build has") {
  using facet::Tasking;
  using facet::pipeline::resolve_tasking;
  using facet::pipeline::tasking_available;
  CHECK(tasking_available(Tasking::onetbb) == facet::test::kHasOneTbb);
  CHECK(tasking_available(Tasking::std_threads) == facet::test::kHasThreads);
  CHECK(tasking_available(Tasking::caller));
  CHECK(tasking_available(Tasking::none));
  CHECK(tasking_available(Tasking::automatic));
  CHECK(resolve_tasking(Tasking::none) == Tasking::none);
  if (!facet::test::kHasThreads) {
    CHECK(resolve_tasking(Tasking::automatic) == Tasking::none);
    CHECK(WorkerPool(4).threads() == 1);
  }
}

TEST_CASE("threads 0 counts the cores this process may run on, for every tasking") {
  CHECK(facet::pipeline::available_cores() >= 1);
  if (facet::test::kHasThreads)
    CHECK(WorkerPool(0, facet::Tasking::std_threads).threads() == facet::pipeline::available_cores());
  CHECK(WorkerPool(0, facet::Tasking::none).threads() == 1);
  CHECK(WorkerPool(0, facet::Tasking::caller, facet::testing::serial_pool()).threads() ==
        facet::pipeline::available_cores());
}
