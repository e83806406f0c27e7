// The ISA feature table (lib/base/isa_features.def) behind both the kernels' compiler
// flags and isa_supported(), and the kernel table built from it.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "base/cpu_features.hpp"
#include "facet/isa.hpp"
#include "kernels/kernels.hpp"

using namespace facet;
using namespace facet::pipeline;

constexpr Isa kSimdIsas[] = {Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};

// What CMakeLists.txt says it built (FACET_ISAS, as FACET_BUILT_<ISA>).
bool built_by_cmake(Isa isa) {
  switch (isa) {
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
    case Isa::scalar: return true;
    default: return false;
  }
}

TEST_CASE("every feature in the ISA table is one the run-time check knows") {
#if defined(__x86_64__)
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512}) {
    const std::string_view features = isa_features(isa);
    INFO(to_string(isa), ": ", std::string(features));
    REQUIRE(!features.empty());
    bool all_present = true;
    int count = 0;
    for_each_feature(features, [&](std::string_view f) {
      CHECK_MESSAGE(cpu_feature_known(f), std::string(f));
      all_present = all_present && cpu_has_feature(f);
      ++count;
      return true;
    });
    CHECK(count == int(std::count(features.begin(), features.end(), ' ')) + 1);
    // isa_supported asks for exactly the row's features: all of them, nothing else.
    CHECK(isa_supported(isa) == (isa_built(isa) && all_present));
  }
#endif
  CHECK(isa_features(Isa::scalar).empty());
  CHECK(isa_features(Isa::neon).empty());  // AArch64's baseline
  CHECK(isa_supported(Isa::scalar));
  CHECK(!cpu_feature_known("avx512_not_a_feature"));
  CHECK(!cpu_has_feature("avx512_not_a_feature"));
}

TEST_CASE("the AVX-512 row asks for everything the AVX2 row does") {
  // kernels_avx512.cpp calls the AVX2 row's batch lighting.
  const std::string avx512 = " " + std::string(isa_features(Isa::avx512)) + " ";
  for_each_feature(isa_features(Isa::avx2), [&](std::string_view f) {
    CHECK_MESSAGE(avx512.find(" " + std::string(f) + " ") != std::string::npos, std::string(f));
    return true;
  });
}

TEST_CASE("FACET_ISAS: the rows built are the rows the library has, the others are unsupported") {
  CHECK(isa_built(Isa::scalar));
  CHECK(isa_built(Isa::automatic));
  CHECK(isa_built(best_isa()));
  for (Isa isa : kSimdIsas) {
    INFO(to_string(isa));
    CHECK(isa_built(isa) == built_by_cmake(isa));
    if (!isa_built(isa)) {
      CHECK(!isa_supported(isa));
      CHECK(kernels_for(isa).isa == Isa::scalar);  // never a row that is not linked
    }
  }
#if defined(__x86_64__)
  CHECK(!isa_built(Isa::neon));
#else
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512}) CHECK(!isa_built(isa));
#endif
#if defined(__aarch64__) && defined(FACET_BUILT_NEON)
  CHECK(isa_supported(Isa::neon));
  CHECK(best_isa() == Isa::neon);
#endif
  CHECK(std::string(to_string(Isa::neon)) == "neon");
}

TEST_CASE("kernel table: one row per ISA, automatic is the best supported") {
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_built(isa)) CHECK(kernels_for(isa).isa == isa);
  CHECK(kernels_for(Isa::automatic).isa == best_isa());
  CHECK(isa_supported(best_isa()));
  for (Isa wider : {Isa::avx512, Isa::avx2, Isa::sse4_2, Isa::neon}) {
    if (wider == best_isa()) break;
    CHECK_MESSAGE(!isa_supported(wider), "best_isa skipped the supported ", to_string(wider));
  }
  CHECK((kernels_for(Isa::scalar).triangle_cull == &triangle_cull_scalar));
  // The survivors' vector set-up: none in the scalar row (its frames set up one triangle at
  // a time), one of its own in each x86-64 SIMD row (NEON has none yet).
  CHECK((kernels_for(Isa::scalar).survivor_setup == nullptr));
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512})
    if (isa_built(isa)) CHECK((kernels_for(isa).survivor_setup != nullptr));
  if (isa_built(Isa::sse4_2) && isa_built(Isa::avx2) && isa_built(Isa::avx512)) {
    CHECK((kernels_for(Isa::sse4_2).survivor_setup != kernels_for(Isa::avx2).survivor_setup));
    CHECK((kernels_for(Isa::avx2).survivor_setup != kernels_for(Isa::avx512).survivor_setup));
  }
  // Curved frames' group set-up: the scalar row computes a lane at a time, every SIMD row
  // (NEON's too) has its own build.
  CHECK((kernels_for(Isa::scalar).curved_setup == &curved_setup_scalar));
  for (Isa isa : {Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_built(isa)) CHECK((kernels_for(isa).curved_setup != &curved_setup_scalar));
  if (isa_built(Isa::avx2) && isa_built(Isa::avx512))
    CHECK((kernels_for(Isa::avx2).curved_setup != kernels_for(Isa::avx512).curved_setup));
  // Distinct builds: a row reusing another's functions would test that build twice.
  if (isa_built(Isa::avx2) && isa_built(Isa::avx512)) {
    CHECK((kernels_for(Isa::avx2).at(kQualityStandard).tile[0] != kernels_for(Isa::avx512).at(kQualityStandard).tile[0]));
    CHECK((kernels_for(Isa::avx512).at(kQualityStandard).light_batch[0] ==
           kernels_for(Isa::avx2).at(kQualityStandard).light_batch[0]));
  }
  if (isa_built(Isa::sse4_2) && isa_built(Isa::avx2))
    CHECK((kernels_for(Isa::sse4_2).triangle_cull != kernels_for(Isa::avx2).triangle_cull));
  if (isa_built(Isa::neon))
    CHECK((kernels_for(Isa::neon).at(kQualityStandard).tile[0] != kernels_for(Isa::scalar).at(kQualityStandard).tile[0]));
}
