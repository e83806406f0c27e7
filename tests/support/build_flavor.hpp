// Which kind of build a test runs in. Sanitizer builds are 3-10x slower and own malloc, so
// the fast path's heavy tests run a reduced set of cells there and say so in their output.
#pragma once

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FACET_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define FACET_TEST_SANITIZED 1
#endif
#endif
#ifndef FACET_TEST_SANITIZED
#define FACET_TEST_SANITIZED 0
#endif

namespace facet::test {
inline constexpr bool kSanitized = FACET_TEST_SANITIZED != 0;
}  // namespace facet::test
