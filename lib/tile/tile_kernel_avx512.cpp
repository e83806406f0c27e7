// The tile kernel built for avx512 (this file gets that ISA's compiler flags).
// GCC 12's own avx512fintrin.h trips -Wuninitialized on its _mm512_undefined_* idiom.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

TileKernel tile_kernel_avx512() { return &TileKernelImpl<simd::XsimdOps<xsimd::avx512bw>>::run; }

}  // namespace facet::pipeline
