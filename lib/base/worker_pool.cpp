#include "base/worker_pool.hpp"

#include <algorithm>
#include <thread>

#if !FACET_TSAN
#include <tbb/global_control.h>
#include <tbb/info.h>
#endif

namespace facet::pipeline {

#if !FACET_TSAN

// oneTBB runs at most max_allowed_parallelism threads in the process, the caller's
// included (by default the cores the process's affinity mask allows): an arena with more
// slots gets no more workers, and oneTBB says so on stderr. The pool asks for what will
// run, so that threads() is the number of threads that really work.
int WorkerPool::threads_for(int threads) {
  const int limit = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const int wanted = threads > 0 ? threads : tbb::info::default_concurrency();
  return std::max(1, std::min(wanted, limit));
}

std::size_t WorkerPool::heap_bytes_for(int) { return 0; }

WorkerPool::WorkerPool(int threads) : threads_(threads_for(threads)) {
  if (threads_ > 1) {
    arena_.emplace(threads_);
    arena_->initialize();
  }
}

WorkerPool::~WorkerPool() = default;

#else

// std::threads are created as asked: every one of them runs.
int WorkerPool::threads_for(int threads) {
  if (threads > 0) return threads;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

std::size_t WorkerPool::heap_bytes_for(int threads) {
  return std::size_t(threads_for(threads) - 1) * sizeof(std::thread);
}

WorkerPool::WorkerPool(int threads) : threads_(threads_for(threads)) {
  // The caller takes part in every loop, so threads - 1 workers.
  workers_.reserve(std::size_t(threads_ - 1));
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { worker_loop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

// Every worker takes part in every generation (it copies the loop under the lock and
// reports back), so no worker from an old loop can touch the next one's state.
void WorkerPool::worker_loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    const ErasedBody fn = fn_;
    const void* body = body_;
    const int count = count_;
    lock.unlock();
    for (int i = next_.fetch_add(1); i < count; i = next_.fetch_add(1)) fn(body, i, worker);
    lock.lock();
    if (++finished_ == int(workers_.size())) done_.notify_all();
  }
}

void WorkerPool::run_erased(int count, ErasedBody fn, const void* body) {
  {
    std::lock_guard lock(mutex_);
    fn_ = fn;
    body_ = body;
    count_ = count;
    finished_ = 0;
    next_.store(0);
    ++generation_;
  }
  wake_.notify_all();
  for (int i = next_.fetch_add(1); i < count; i = next_.fetch_add(1)) fn(body, i, 0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_ == int(workers_.size()); });
}

#endif

}  // namespace facet::pipeline
