// The kernels built for AVX2 + FMA (8 lanes): CMakeLists.txt gives this file the avx2
// row's flags of lib/base/isa_features.def.
#define FACET_ISA isa_avx2
#if !defined(__AVX2__) || !defined(__FMA__) || !defined(__BMI2__) || !defined(__LZCNT__) || !defined(__F16C__)
#error "kernels_avx2.cpp needs the avx2 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/curved_setup_impl.hpp"
#include "geometry/survivor_setup_impl.hpp"
#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

#define FACET_DEFINE_LIGHT_BATCH_AVX2_KEY(Q, K)                                                                  \
  template <>                                                                                                     \
  void light_batch_avx2<Q, K>(const simd::LightSet& lights, float specular, float cut, LightBatch& batch) {       \
    BatchLightingImpl<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>, Q, K>::run(lights, specular, cut, batch);          \
  }
#define FACET_DEFINE_LIGHT_BATCH_AVX2(P, R) \
  FACET_DEFINE_LIGHT_BATCH_AVX2_KEY((ShadingQuality{SpecularPow::P, InvSqrt::R}), simd::kGeneralLightKey)
FACET_EACH_QUALITY(FACET_DEFINE_LIGHT_BATCH_AVX2)
FACET_DEFINE_LIGHT_BATCH_AVX2_KEY(kQualityFastest, simd::kGeneralLightKey)
#define FACET_DEFINE_LIGHT_BATCH_AVX2_STANDARD(k) FACET_DEFINE_LIGHT_BATCH_AVX2_KEY(kQualityStandard, simd::kLightKeyTable[k])
#define FACET_DEFINE_LIGHT_BATCH_AVX2_FASTEST(k) FACET_DEFINE_LIGHT_BATCH_AVX2_KEY(kQualityFastest, simd::kLightKeyTable[k])
FACET_EACH_KEYED_VARIANT(FACET_DEFINE_LIGHT_BATCH_AVX2_STANDARD)
FACET_EACH_KEYED_VARIANT(FACET_DEFINE_LIGHT_BATCH_AVX2_FASTEST)
#undef FACET_DEFINE_LIGHT_BATCH_AVX2_STANDARD
#undef FACET_DEFINE_LIGHT_BATCH_AVX2_FASTEST
#undef FACET_DEFINE_LIGHT_BATCH_AVX2
#undef FACET_DEFINE_LIGHT_BATCH_AVX2_KEY

namespace {
struct Avx2LightBatch {
  template <ShadingQuality Q, simd::LightKey K>
  static constexpr LightBatchFn fn() {
    return &light_batch_avx2<Q, K>;
  }
};
}  // namespace

extern const IsaKernels kAvx2Kernels = kernel_row<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>, Avx2LightBatch>(
    Isa::avx2, &TriangleCullImpl<xsimd::fma3<xsimd::avx2>>::run, &SurvivorSetupImpl<xsimd::fma3<xsimd::avx2>>::run,
    &CurvedSetupImpl<xsimd::fma3<xsimd::avx2>>::run);

}  // namespace facet::pipeline
