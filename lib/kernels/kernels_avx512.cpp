// The kernels built for AVX-512 (16 lanes): CMakeLists.txt gives this file the avx512
// row's flags of lib/base/isa_features.def.
// GCC 12's own avx512fintrin.h trips -Wuninitialized on its _mm512_undefined_* idiom.
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)  // a GCC-only group (clang warns that it does not know it)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define FACET_ISA isa_avx512
#if !defined(__AVX512F__) || !defined(__AVX512BW__) || !defined(__AVX512DQ__) || !defined(__AVX512VL__) || \
    !defined(__AVX512CD__) || !defined(__FMA__)
#error "kernels_avx512.cpp needs the avx512 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/curved_setup_impl.hpp"
#include "geometry/survivor_setup_impl.hpp"
#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

// Batch lighting takes the AVX2 row's build: a batch is 16 points, 8 lanes suffice, and
// instantiating the 8-lane batch here would compile xsimd's fma3<avx2> functions with
// AVX-512 flags under the same names as the AVX2 row's (simd/isa_namespace.hpp).
namespace {
struct Avx2LightBatch {
  template <ShadingQuality Q, simd::LightKey K>
  static constexpr LightBatchFn fn() {
    return &light_batch_avx2<Q, K>;
  }
};
}  // namespace

extern const IsaKernels kAvx512Kernels = kernel_row<simd::XsimdOps<xsimd::avx512bw>, Avx2LightBatch>(
    Isa::avx512, &TriangleCullImpl<xsimd::avx512bw>::run, &SurvivorSetupImpl<xsimd::avx512bw>::run,
    &CurvedSetupImpl<xsimd::avx512bw>::run);

}  // namespace facet::pipeline
