// Caller pools (facet/tasking.hpp, Tasking::caller) for tests: the ways an embedder's own
// pool may run facet's jobs.
#pragma once

#include <thread>
#include <vector>

#include "facet/tasking.hpp"

namespace facet::testing {

// Runs the jobs one after another on the calling thread.
inline void run_serially(void*, int jobs, CallerPool::Job job, void* context) {
  for (int j = 0; j < jobs; ++j) job(context, j);
}

// Runs every job on a thread of its own, all at once (threads started per call: a test
// pool, not a fast one).
inline void run_on_new_threads(void*, int jobs, CallerPool::Job job, void* context) {
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back([=] { job(context, j); });
  job(context, 0);
  for (std::thread& t : threads) t.join();
}

// Runs none of the jobs, as a pool that drops work would: facet must still finish the loop.
inline void run_no_jobs(void*, int, CallerPool::Job, void*) {}

inline CallerPool serial_pool() { return {&run_serially, nullptr}; }
inline CallerPool thread_per_job_pool() { return {&run_on_new_threads, nullptr}; }
inline CallerPool no_jobs_pool() { return {&run_no_jobs, nullptr}; }

}  // namespace facet::testing
