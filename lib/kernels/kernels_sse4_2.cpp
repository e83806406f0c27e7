// The kernels built for SSE4.2 (4 lanes): CMakeLists.txt gives this file the sse4_2 row's
// flags of lib/base/isa_features.def.
#define FACET_ISA isa_sse4_2
#if !defined(__SSE4_2__) || !defined(__POPCNT__)
#error "kernels_sse4_2.cpp needs the sse4_2 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/curved_setup_impl.hpp"
#include "geometry/survivor_setup_impl.hpp"
#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

extern const IsaKernels kSse42Kernels = kernel_row<simd::XsimdOps<xsimd::sse4_2>>(
    Isa::sse4_2, &TriangleCullImpl<xsimd::sse4_2>::run, &SurvivorSetupImpl<xsimd::sse4_2>::run,
    &CurvedSetupImpl<xsimd::sse4_2>::run);

}  // namespace facet::pipeline
