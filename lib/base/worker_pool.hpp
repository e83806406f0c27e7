// The renderer's thread pool: a oneTBB task_arena of a fixed size, owned by the renderer.
//
// threads == 1 runs every loop inline on the caller: no worker threads exist at all.
// Under ThreadSanitizer (FACET_TSAN, from the compiler's __SANITIZE_THREAD__) the
// loops run on a small std::thread pool instead: Debian's oneTBB is not instrumented, so
// TSan cannot see its synchronization and reports its task hand-offs as races. The
// fallback's mutex and condition variable are visible to TSan, so what TSan checks is
// facet's own data sharing: which loop iteration writes which memory.
// Neither path allocates per call once constructed (oneTBB's parallel_for inside a
// long-lived arena is allocation-free when warm: docs/design.md section 7).
#pragma once

#if defined(__SANITIZE_THREAD__)  // GCC defines it under -fsanitize=thread
#define FACET_TSAN 1
#else
#define FACET_TSAN 0
#endif

#include <atomic>
#include <cstddef>
#include <memory>

#if FACET_TSAN
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <optional>
#endif

namespace facet::pipeline {

class WorkerPool {
 public:
  // threads <= 0: all cores. With oneTBB, at most the threads oneTBB lets the process run.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }  // threads that run loops, the caller included
  // The threads() a pool made with `threads` runs, without making one.
  static int threads_for(int threads);
  // What the constructor takes from operator new itself for `threads`: nothing with
  // oneTBB (the arena object is a member), the std::thread handles under TSan; not what
  // oneTBB allocates inside the arena, nor thread stacks.
  static std::size_t heap_bytes_for(int threads);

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
#if FACET_TSAN
    run_erased(count, [](const void* b, int i, int worker) { (*static_cast<const Body*>(b))(i, worker); }, &body);
#else
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, count, 1),
                        [&](const tbb::blocked_range<int>& r) {
                          // Inside the arena the slot index is in [0, threads_).
                          const int worker = tbb::this_task_arena::current_thread_index();
                          for (int i = r.begin(); i != r.end(); ++i) body(i, worker);
                        },
                        tbb::simple_partitioner());
    });
#endif
  }

 private:
  int threads_;
#if FACET_TSAN
  using ErasedBody = void (*)(const void*, int, int);
  void run_erased(int count, ErasedBody fn, const void* body);
  void worker_loop(int worker);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t generation_ = 0;
  int finished_ = 0;  // workers done with the current generation
  bool stopping_ = false;
  ErasedBody fn_ = nullptr;
  const void* body_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
#else
  std::optional<tbb::task_arena> arena_;  // inline: no allocation of facet's own for it
#endif
};

}  // namespace facet::pipeline
