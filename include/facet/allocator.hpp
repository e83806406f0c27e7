// facet: caller-supplied memory for the renderer (RendererSettings::allocator).
#pragma once

#include <cstddef>

namespace facet {

// Aligned allocation callbacks, as Masked Occlusion Culling takes them: when `allocate` and
// `deallocate` are both set, a Renderer takes every byte it holds from them (create() and
// reserve(); render() allocates nothing) and never calls operator new or malloc itself.
// What oneTBB allocates for its arena and worker threads (threads > 1) is oneTBB's and
// does not go through them (docs/design.md section 11). Both unset: operator new.
struct AllocatorCallbacks {
  // `bytes` > 0 aligned to `alignment` (a power of two, at most 64), or nullptr when it
  // cannot: the call that asked then returns out_of_memory, with everything it took so
  // far given back. Called from the thread that calls create() or reserve().
  void* (*allocate)(std::size_t bytes, std::size_t alignment, void* user) = nullptr;
  // Gives back a block `allocate` returned, with the size it was asked for.
  void (*deallocate)(void* memory, std::size_t bytes, void* user) = nullptr;
  void* user = nullptr;  // passed to both
};

}  // namespace facet
