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

TEST_CASE("every feature in the ISA table is one the run-time check knows") {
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
    CHECK(isa_supported(isa) == all_present);
  }
  CHECK(isa_features(Isa::scalar).empty());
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

TEST_CASE("kernel table: one row per ISA, automatic is the best supported") {
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512}) CHECK(kernels_for(isa).isa == isa);
  CHECK(kernels_for(Isa::automatic).isa == best_isa());
  CHECK(isa_supported(best_isa()));
  for (Isa wider : {Isa::avx512, Isa::avx2, Isa::sse4_2}) {
    if (wider == best_isa()) break;
    CHECK_MESSAGE(!isa_supported(wider), "best_isa skipped the supported ", to_string(wider));
  }
  CHECK((kernels_for(Isa::scalar).triangle_cull == &triangle_cull_scalar));
  // Distinct builds: a row reusing another's functions would test that build twice.
  CHECK((kernels_for(Isa::avx2).at(kQualityStandard).tile[0] != kernels_for(Isa::avx512).at(kQualityStandard).tile[0]));
  CHECK((kernels_for(Isa::sse4_2).triangle_cull != kernels_for(Isa::avx2).triangle_cull));
  CHECK((kernels_for(Isa::avx512).at(kQualityStandard).light_batch[0] ==
         kernels_for(Isa::avx2).at(kQualityStandard).light_batch[0]));
}
