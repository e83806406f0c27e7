// The kernels with one lane (Isa::scalar): the same algorithms as the SIMD rows, baseline
// x86-64, one pixel, triangle or point at a time.
#define FACET_ISA isa_scalar
#if defined(__AVX__)
#error "kernels_scalar.cpp is the baseline row: build it without ISA flags"
#endif

#include "kernels/kernel_row.hpp"

namespace facet::pipeline {

extern const IsaKernels kScalarKernels = kernel_row<simd::Lane1Ops>(Isa::scalar, &triangle_cull_scalar);

}  // namespace facet::pipeline
