// The kernels built for AArch64's Advanced SIMD (NEON, 4 lanes; xsimd's neon64): no flags,
// the architecture's baseline has it (lib/base/isa_features.def).
#define FACET_ISA isa_neon
#if !defined(__aarch64__) || !defined(__ARM_NEON)
#error "kernels_neon.cpp is AArch64's row: FACET_ISAS has neon only on aarch64"
#endif

#include "geometry/curved_setup_impl.hpp"
#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

extern const IsaKernels kNeonKernels =
    kernel_row<simd::XsimdOps<xsimd::neon64>>(Isa::neon, &TriangleCullImpl<xsimd::neon64>::run, nullptr,
                                              &CurvedSetupImpl<xsimd::neon64>::run);

}  // namespace facet::pipeline
