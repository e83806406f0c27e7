// Isa names and the run-time CPU check, both from the feature table (isa_features.def).
#include "facet/isa.hpp"

#include <string_view>

#if defined(__clang__) && defined(__x86_64__)
#include <cpuid.h>
#endif

#include "base/cpu_features.hpp"

namespace facet {

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::automatic: return "automatic";
    case Isa::scalar: return "scalar";
    case Isa::sse4_2: return "sse4.2";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
    case Isa::neon: return "neon";
  }
  return "unknown";
}

namespace pipeline {

std::string_view isa_features(Isa isa) {
  switch (isa) {
#define FACET_ISA(id, features) \
  case Isa::id: return features;
#include "base/isa_features.def"
#undef FACET_ISA
    default: return {};
  }
}

// __builtin_cpu_supports takes a string literal, so every name the table may use is
// spelled out once here; a name missing here makes its ISA unsupported (and fails
// test_isa_features). clang 14's builtin knows neither "lzcnt" nor "f16c" (a compile
// error), so with clang those two are read from CPUID (Intel SDM vol. 2A, CPUID: leaf
// 0x80000001 ECX bit 5 is LZCNT, leaf 1 ECX bit 29 is F16C); the ISA rows that need them
// also need avx2, which the builtin checks with the OS's AVX state.
#define FACET_CPU_FEATURES_COMMON(X)                                                      \
  X("sse4.2") X("popcnt") X("avx2") X("fma") X("bmi") X("bmi2") X("avx512f") X("avx512bw") \
  X("avx512dq") X("avx512vl") X("avx512cd")
#if !defined(__x86_64__)  // __builtin_cpu_supports is x86's; no other row has features to ask
#define FACET_CPU_FEATURES(X)
#define FACET_CPUID_FEATURES(X)
#elif defined(__clang__)
#define FACET_CPU_FEATURES(X) FACET_CPU_FEATURES_COMMON(X)
#define FACET_CPUID_FEATURES(X) X("lzcnt", 0x80000001u, 5) X("f16c", 1u, 29)
#else
#define FACET_CPU_FEATURES(X) FACET_CPU_FEATURES_COMMON(X) X("lzcnt") X("f16c")
#define FACET_CPUID_FEATURES(X)
#endif

#if defined(__clang__) && defined(__x86_64__)
bool cpuid_ecx_bit(unsigned leaf, int bit) {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  return __get_cpuid(leaf, &eax, &ebx, &ecx, &edx) && ((ecx >> bit) & 1u);
}
#endif

bool cpu_has_feature([[maybe_unused]] std::string_view f) {  // unused where the table is empty (AArch64)
#define FACET_CHECK(name) \
  if (f == name) return __builtin_cpu_supports(name);
  FACET_CPU_FEATURES(FACET_CHECK)
#undef FACET_CHECK
#define FACET_CHECK_CPUID(name, leaf, bit) \
  if (f == name) return cpuid_ecx_bit(leaf, bit);
  FACET_CPUID_FEATURES(FACET_CHECK_CPUID)
#undef FACET_CHECK_CPUID
  return false;
}

bool cpu_feature_known([[maybe_unused]] std::string_view f) {
#define FACET_KNOWN(name) \
  if (f == name) return true;
  FACET_CPU_FEATURES(FACET_KNOWN)
#undef FACET_KNOWN
#define FACET_KNOWN_CPUID(name, leaf, bit) \
  if (f == name) return true;
  FACET_CPUID_FEATURES(FACET_KNOWN_CPUID)
#undef FACET_KNOWN_CPUID
  return false;
}

}  // namespace pipeline

// FACET_BUILT_<ISA>: defined by CMakeLists.txt for each row of FACET_ISAS.
bool isa_built(Isa isa) {
  switch (isa) {
    case Isa::automatic:
    case Isa::scalar: return true;
#if defined(FACET_BUILT_SSE4_2)
    case Isa::sse4_2: return true;
#endif
#if defined(FACET_BUILT_AVX2)
    case Isa::avx2: return true;
#endif
#if defined(FACET_BUILT_AVX512)
    case Isa::avx512: return true;
#endif
#if defined(FACET_BUILT_NEON)
    case Isa::neon: return true;
#endif
    default: return false;
  }
}

bool isa_supported(Isa isa) {
  if (!isa_built(isa)) return false;
  if (isa == Isa::automatic || isa == Isa::scalar) return true;
  // NEON is part of AArch64's base architecture, the only target it is built for.
  if (isa == Isa::neon) return true;
  const std::string_view features = pipeline::isa_features(isa);
  return !features.empty() && pipeline::for_each_feature(features, pipeline::cpu_has_feature);
}

}  // namespace facet
