// The renderer's thread pool, with the tasking chosen at run time (facet/tasking.hpp):
// a oneTBB task_arena of a fixed size, a small std::thread pool, or the caller's own pool.
//
// threads == 1 runs every loop inline on the caller: no worker threads exist at all.
// The backend is chosen once, when the pool is built; each loop pays one switch on it.
// Under ThreadSanitizer (FACET_TSAN, from the compiler's __SANITIZE_THREAD__) oneTBB is
// replaced by the std::thread pool: Debian's oneTBB is not instrumented, so TSan cannot
// see its synchronization and reports its task hand-offs as races. The std::thread pool's
// mutex and condition variable are visible to TSan, so what TSan checks is facet's own data
// sharing: which loop iteration writes which memory.
// No backend allocates per call once constructed (oneTBB's parallel_for inside a
// long-lived arena is allocation-free when warm: docs/design.md section 7).
#pragma once

#if defined(__SANITIZE_THREAD__)  // GCC defines it under -fsanitize=thread
#define FACET_TSAN 1
#else
#define FACET_TSAN 0
#endif

// The build defines both from FACET_TASKING (CMakeLists.txt): onetbb 1 1, std_threads
// 0 1, none 0 0. Without threads no code path of facet starts one (tools/check_no_threads.sh).
#ifndef FACET_HAS_ONETBB
#define FACET_HAS_ONETBB 1
#endif
#ifndef FACET_HAS_THREADS
#define FACET_HAS_THREADS 1
#endif
#if FACET_HAS_ONETBB && !FACET_HAS_THREADS
#error "FACET_HAS_ONETBB needs FACET_HAS_THREADS"
#endif
#define FACET_USE_ONETBB (FACET_HAS_ONETBB && !FACET_TSAN)

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include "facet/tasking.hpp"

#if FACET_USE_ONETBB
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace facet::pipeline {

// Whether this build can run `tasking` (onetbb: only with oneTBB, not under TSan, where
// it is replaced by std_threads and reported as such; std_threads: only with threads).
bool tasking_available(Tasking tasking);

// The backend `tasking` runs on in this build (automatic resolved: onetbb, else
// std_threads, else none; onetbb under TSan is std_threads).
Tasking resolve_tasking(Tasking tasking);

// The cores this process may run on (its affinity mask), at least 1.
int available_cores();

// The most threads a pool runs (a larger request gets this many): its per-thread state is
// inline, so that building a pool allocates nothing of facet's own.
constexpr int kMaxPoolThreads = 256;

class WorkerPool {
 public:
  // threads <= 0: all cores. With oneTBB, at most the threads oneTBB lets the process run.
  // `tasking` must be available (tasking_available); caller needs pool.run.
  explicit WorkerPool(int threads, Tasking tasking = Tasking::automatic, CallerPool pool = {});
  // The threads() a pool made with `threads` and `tasking` runs, without making one.
  static int threads_for(int threads, Tasking tasking = Tasking::automatic);
  // What the constructor takes from operator new itself: nothing (the arena object, the
  // thread handles and the ranges are members). Not counted: what oneTBB allocates inside
  // its arena, what libstdc++ allocates to start a std::thread, thread stacks.
  static std::size_t heap_bytes_for(int) { return 0; }
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }  // threads that run loops, the caller included
  Tasking tasking() const { return tasking_; }

  // Calls body(i) for every i in [0, count), in any order and on any pool thread, and
  // returns when all calls are done. Iterations must not depend on each other.
  template <class Body>
  void for_each(int count, const Body& body) {
    for_each_worker(count, [&](int i, int) { body(i); });
  }

  // As for_each, calling body(i, worker) where worker in [0, threads()) names the pool
  // thread running the call: no two calls with the same worker run at once, so per-worker
  // scratch needs no locking.
  template <class Body>
  void for_each_worker(int count, const Body& body) {
    if (threads_ == 1 || count <= 1) {
      for (int i = 0; i < count; ++i) body(i, 0);
      return;
    }
    const ErasedBody fn = [](const void* b, int i, int worker) { (*static_cast<const Body*>(b))(i, worker); };
#if FACET_USE_ONETBB
    if (tasking_ == Tasking::onetbb) {
      // oneTBB supplies the threads, the loop is drained as on the std::thread pool: one
      // task per thread, each taking its own range, then the others'. A parallel_for down
      // to single iterations spawned a task per tile, which cost a 600x600 frame about
      // 20 us of its 190 (docs/design.md section 7, "Tasking").
      fn_ = fn;
      body_ = &body;
      split(count);
      arena_->execute([&] {
        tbb::parallel_for(
            0, std::min(threads_, count),
            // Inside the arena the slot index is in [0, threads_).
            [&](int) { drain(tbb::this_task_arena::current_thread_index()); }, tbb::simple_partitioner());
      });
      return;
    }
#endif
    if (tasking_ == Tasking::caller) run_on_caller_pool(count, fn, &body);
    else run_on_threads(count, fn, &body);
  }

 private:
  using ErasedBody = void (*)(const void*, int, int);
  void run_on_threads(int count, ErasedBody fn, const void* body);
  void run_on_caller_pool(int count, ErasedBody fn, const void* body);
  void worker_loop(int worker);
  void stop_workers();

  int threads_;
  Tasking tasking_;
  CallerPool caller_;
#if FACET_HAS_THREADS
  // std_threads: threads_ - 1 workers; the caller takes part in every loop.
  std::thread workers_[kMaxPoolThreads - 1];
#endif
  int worker_count_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // Atomics: workers spin on generation_ and the caller on finished_ before blocking
  // (worker_pool.cpp); they are written under mutex_.
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> finished_{0};  // workers done with the current generation
  std::atomic<bool> stopping_{false};
  ErasedBody fn_ = nullptr;
  const void* body_ = nullptr;
  // The iterations of the running loop, split into one contiguous range per worker
  // (worker_pool.cpp, drain): each on a cache line of its own.
  struct alignas(64) Range {
    std::atomic<std::uint64_t> span{0};  // [front, back): front in the low 32 bits
  };
  void split(int count);
  void drain(int worker);
  Range ranges_[kMaxPoolThreads];
#if FACET_USE_ONETBB
  std::optional<tbb::task_arena> arena_;  // inline: no allocation of facet's own for it
#endif
};

}  // namespace facet::pipeline
