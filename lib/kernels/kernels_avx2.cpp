// The kernels built for AVX2 + FMA (8 lanes): CMakeLists.txt gives this file the avx2
// row's flags of lib/base/isa_features.def.
#define FACET_ISA isa_avx2
#if !defined(__AVX2__) || !defined(__FMA__) || !defined(__BMI2__) || !defined(__LZCNT__) || !defined(__F16C__)
#error "kernels_avx2.cpp needs the avx2 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

#define FACET_DEFINE_LIGHT_BATCH_AVX2(P, R)                                                                       \
  template <>                                                                                                     \
  void light_batch_avx2<ShadingQuality{SpecularPow::P, InvSqrt::R}>(const simd::LightSet& lights, float specular, \
                                                                    float cut, LightBatch& batch) {               \
    BatchLightingImpl<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>, ShadingQuality{SpecularPow::P, InvSqrt::R}>::run( \
        lights, specular, cut, batch);                                                                            \
  }
FACET_EACH_QUALITY(FACET_DEFINE_LIGHT_BATCH_AVX2)
#undef FACET_DEFINE_LIGHT_BATCH_AVX2

namespace {
struct Avx2LightBatch {
  template <ShadingQuality Q>
  static constexpr LightBatchFn fn() {
    return &light_batch_avx2<Q>;
  }
};
}  // namespace

extern const IsaKernels kAvx2Kernels = kernel_row<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>, Avx2LightBatch>(
    Isa::avx2, &TriangleCullImpl<xsimd::fma3<xsimd::avx2>>::run);

}  // namespace facet::pipeline
