#include "base/worker_pool.hpp"

#include <algorithm>

#if defined(__linux__)
#include <sched.h>
#endif

#if FACET_USE_ONETBB
#include <tbb/global_control.h>
#include <tbb/info.h>
#endif

namespace facet {

const char* to_string(Tasking tasking) {
  switch (tasking) {
    case Tasking::automatic: return "automatic";
    case Tasking::onetbb: return "onetbb";
    case Tasking::std_threads: return "std_threads";
    case Tasking::caller: return "caller";
    case Tasking::none: return "none";
  }
  return "?";
}

bool tasking_built(Tasking tasking) { return pipeline::tasking_available(tasking); }

}  // namespace facet

namespace facet::pipeline {

bool tasking_available(Tasking tasking) {
  if (tasking == Tasking::onetbb) return FACET_HAS_ONETBB;
  if (tasking == Tasking::std_threads) return FACET_HAS_THREADS;
  return true;
}

Tasking resolve_tasking(Tasking tasking) {
  if (tasking == Tasking::automatic || tasking == Tasking::onetbb)
    return FACET_USE_ONETBB ? Tasking::onetbb : FACET_HAS_THREADS ? Tasking::std_threads : Tasking::none;
  return tasking;
}

int available_cores() {
#if defined(__linux__)
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return std::max(1, int(std::thread::hardware_concurrency()));
}

namespace {

// oneTBB runs at most max_allowed_parallelism threads in the process, the caller's
// included (by default the cores the process's affinity mask allows): an arena with more
// slots gets no more workers, and oneTBB says so on stderr. The pool asks for what will
// run, so that threads() is the number of threads that really work. The other backends
// run as many threads as asked; 0 means the same cores oneTBB would count.
int resolve_threads(int threads, Tasking tasking) {
  if (tasking == Tasking::none) return 1;
  const int wanted = std::min(threads > 0 ? threads : available_cores(), kMaxPoolThreads);
#if FACET_USE_ONETBB
  if (tasking == Tasking::onetbb) {
    const int limit = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    return std::max(1, std::min(wanted, limit));
  }
#endif
  (void)tasking;
  return wanted;
}

}  // namespace

int WorkerPool::threads_for(int threads, Tasking tasking) { return resolve_threads(threads, resolve_tasking(tasking)); }

WorkerPool::WorkerPool(int threads, Tasking tasking, CallerPool pool)
    : tasking_(resolve_tasking(tasking)), caller_(pool) {
  threads_ = resolve_threads(threads, tasking_);
  if (threads_ == 1) return;
#if FACET_USE_ONETBB
  if (tasking_ == Tasking::onetbb) {
    arena_.emplace(threads_);
    arena_->initialize();
    return;
  }
#endif
#if FACET_HAS_THREADS
  if (tasking_ == Tasking::std_threads) {
    // A thread that fails to start throws; the ones started stop in the destructor.
    struct StopOnThrow {
      WorkerPool* pool;
      ~StopOnThrow() {
        if (pool) pool->stop_workers();
      }
    } guard{this};
    for (int t = 1; t < threads_; ++t) {
      workers_[t - 1] = std::thread([this, t] { worker_loop(t); });
      ++worker_count_;
    }
    guard.pool = nullptr;
  }
#endif
}

WorkerPool::~WorkerPool() { stop_workers(); }

void WorkerPool::stop_workers() {
  {
    std::lock_guard lock(mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
#if FACET_HAS_THREADS
  for (int t = 0; t < worker_count_; ++t) workers_[t].join();
#endif
  worker_count_ = 0;
}

namespace {

// A woken thread takes tens of microseconds to run again, as long as a small frame's tile
// loop: so a thread that finished a loop, or waits for one to finish, first spins for a
// while (as oneTBB's workers do) and only then blocks. About 50 us of pause instructions.
constexpr int kSpinRounds = 40000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

template <class Ready>
bool spin_until(const Ready& ready) {
  for (int k = 0; k < kSpinRounds; ++k) {
    if (ready()) return true;
    cpu_relax();
  }
  return false;
}

}  // namespace

// Every worker takes part in every generation (it copies the loop under the lock and
// reports back), so no worker from an old loop can touch the next one's state.
void WorkerPool::worker_loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    spin_until([&] { return generation_.load(std::memory_order_acquire) != seen || stopping_.load(); });
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return stopping_.load() || generation_.load() != seen; });
    if (stopping_) return;
    seen = generation_.load();
    lock.unlock();
    drain(worker);
    lock.lock();
    if (finished_.fetch_add(1) + 1 == worker_count_) done_.notify_all();
  }
}

void WorkerPool::run_on_threads(int count, ErasedBody fn, const void* body) {
  {
    std::lock_guard lock(mutex_);
    fn_ = fn;
    body_ = body;
    split(count);
    finished_.store(0);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  drain(0);
  const int workers = worker_count_;
  if (spin_until([&] { return finished_.load(std::memory_order_acquire) == workers; })) {
    // The last worker may still hold the lock it reported under: take it once, so the
    // next loop's writes under the lock cannot overtake that worker's unlock.
    const std::lock_guard lock(mutex_);
    return;
  }
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_.load() == workers; });
}

void WorkerPool::run_on_caller_pool(int count, ErasedBody fn, const void* body) {
  // Job j is worker j: it drains its range, then the others', so the loop completes
  // whether the caller runs the jobs at once or one after another.
  fn_ = fn;
  body_ = body;
  split(count);
  const CallerPool::Job job = [](void* pool, int worker) { static_cast<WorkerPool*>(pool)->drain(worker); };
  caller_.run(caller_.user, std::min(threads_, count), job, this);
  // A pool that ran fewer jobs than asked leaves iterations behind; every job has
  // returned, so they run here, as worker 0, with nothing else running.
  drain(0);
}

// Contiguous ranges (every threaded backend drains them): threads working on distant
// iterations (tiles far apart on screen) do not write the same cache lines. Handing out
// single iterations from one counter made the two threads of a 600x600 frame work on
// neighbouring tiles, whose rows share cache lines in the caller's framebuffer: each tile
// took twice as long, and 2 threads ran no faster than 1.
void WorkerPool::split(int count) {
  const int parts = std::min(threads_, count);
  for (int w = 0; w < threads_; ++w) {
    const std::uint64_t front = std::uint64_t(std::int64_t(count) * std::min(w, parts) / parts);
    const std::uint64_t back = std::uint64_t(std::int64_t(count) * std::min(w + 1, parts) / parts);
    ranges_[std::size_t(w)].span.store(back << 32 | front, std::memory_order_relaxed);
  }
}

namespace {

// Takes one iteration from the front of `span` (its owner) or from the back (a helper,
// which so stays far from where the owner works); -1 when it is empty.
int take(std::atomic<std::uint64_t>& span, bool from_front) {
  std::uint64_t s = span.load(std::memory_order_relaxed);
  for (;;) {
    const std::uint32_t front = std::uint32_t(s), back = std::uint32_t(s >> 32);
    if (front >= back) return -1;
    const std::uint64_t next = from_front ? (s & ~std::uint64_t(0xffffffff)) | (front + 1)
                                          : std::uint64_t(back - 1) << 32 | front;
    if (span.compare_exchange_weak(s, next, std::memory_order_relaxed)) return int(from_front ? front : back - 1);
  }
}

}  // namespace

// The worker's own range from its front, then the others' from their backs.
void WorkerPool::drain(int worker) {
  for (int k = 0; k < threads_; ++k) {
    std::atomic<std::uint64_t>& span = ranges_[std::size_t((worker + k) % threads_)].span;
    for (int i = take(span, k == 0); i >= 0; i = take(span, k == 0)) fn_(body_, i, worker);
  }
}

}  // namespace facet::pipeline
