// facet: how the renderer runs its parallel loops (RendererSettings::tasking).
//
// Every frame runs a few parallel loops (geometry chunks per instance, tiles, depth
// resolve). Any tasking gives bit-identical pixels: the work of a loop iteration does not
// depend on which thread runs it or in what order (docs/design.md section 7).
#pragma once

#include <cstdint>

namespace facet {

// Which of them a build has is the build option FACET_TASKING (README.md, "Options"):
// onetbb builds all of them, std_threads all but onetbb, none only caller and none.
enum class Tasking : std::uint8_t {
  automatic,    // onetbb when facet is built with oneTBB, else std_threads, else none
  onetbb,       // a oneTBB task_arena the renderer owns (unsupported when built without oneTBB)
  std_threads,  // threads - 1 std::threads the renderer owns, woken per loop (unsupported
                // when built with FACET_TASKING=none)
  caller,       // the caller's own pool (RendererSettings::caller_pool); facet creates no thread
  none,         // every loop on the thread that calls render(), whatever `threads` says
};

// The caller's pool, for Tasking::caller. Per parallel loop facet calls
//   run(user, jobs, job, context)
// with jobs in [2, RendererSettings::threads]; `run` must call job(context, j) once for
// every j in [0, jobs) and return when all of them have returned. The jobs may run on up to
// `jobs` threads at once or one after another on the calling thread: facet hands out the
// loop's iterations from inside the jobs, and job j is the only one using facet's
// per-thread scratch slot j. `run` must not call back into the renderer. It is called from
// the thread that called Renderer::render(), never concurrently with itself.
// Stack: a job's frames take up to about 90 KiB of the stack of the thread running it (the
// tile stage keeps its 80 KiB per-tile scratch there, and 40 KiB more at the coarse
// shading level; a geometry job about 55 KiB), as does render() on the calling thread with
// Tasking::none. Threads with small stacks (some RTOS and embedded pools default to 16-64
// KiB) need more (docs/design.md section 4, "Stack use").
struct CallerPool {
  using Job = void (*)(void* context, int job);
  void (*run)(void* user, int jobs, Job job, void* context) = nullptr;
  void* user = nullptr;
};

// "automatic", "onetbb", "std_threads", "caller", "none".
const char* to_string(Tasking tasking);

// Whether this build of facet has the tasking (FACET_TASKING); create() refuses one it
// lacks as unsupported. automatic, caller and none: always.
bool tasking_built(Tasking tasking);

}  // namespace facet
