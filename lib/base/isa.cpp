// Isa names and the run-time CPU check, both from the feature table (isa_features.def).
#include "facet/isa.hpp"

#include <string_view>

#include "base/cpu_features.hpp"

namespace facet {

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::automatic: return "automatic";
    case Isa::scalar: return "scalar";
    case Isa::sse4_2: return "sse4.2";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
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
// test_isa_features).
#define FACET_CPU_FEATURES(X)                                                                          \
  X("sse4.2") X("popcnt") X("avx2") X("fma") X("bmi") X("bmi2") X("lzcnt") X("f16c") X("avx512f") \
  X("avx512bw") X("avx512dq") X("avx512vl") X("avx512cd")

bool cpu_has_feature(std::string_view f) {
#define FACET_CHECK(name) \
  if (f == name) return __builtin_cpu_supports(name);
  FACET_CPU_FEATURES(FACET_CHECK)
#undef FACET_CHECK
  return false;
}

bool cpu_feature_known(std::string_view f) {
#define FACET_KNOWN(name) \
  if (f == name) return true;
  FACET_CPU_FEATURES(FACET_KNOWN)
#undef FACET_KNOWN
  return false;
}

}  // namespace pipeline

bool isa_supported(Isa isa) {
  if (isa == Isa::automatic || isa == Isa::scalar) return true;
  const std::string_view features = pipeline::isa_features(isa);
  return !features.empty() && pipeline::for_each_feature(features, pipeline::cpu_has_feature);
}

}  // namespace facet
