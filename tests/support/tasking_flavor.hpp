// Which tasking the build has (FACET_TASKING: CMakeLists.txt defines FACET_HAS_ONETBB and
// FACET_HAS_THREADS for facet and for everything in the tree that links it).
#pragma once

#if !defined(FACET_HAS_ONETBB) || !defined(FACET_HAS_THREADS)
#error "FACET_HAS_ONETBB and FACET_HAS_THREADS come from linking the facet target"
#endif

namespace facet::test {
inline constexpr bool kHasOneTbb = FACET_HAS_ONETBB != 0;
inline constexpr bool kHasThreads = FACET_HAS_THREADS != 0;
// The threads a renderer or pool asked for `threads` runs with the default tasking: all of
// them, or 1 in a build without threads (Tasking::none).
inline int threads_run(int threads) { return kHasThreads ? threads : 1; }
}  // namespace facet::test
