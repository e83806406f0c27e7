// The tile kernel built for avx512 (this file gets that ISA's compiler flags).
// GCC 12's own avx512fintrin.h trips -Wuninitialized on its _mm512_undefined_* idiom.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

using KernelAvx512 = TileKernelImpl<simd::XsimdOps<xsimd::avx512bw>>;

TileKernel tile_kernel_avx512() { return &KernelAvx512::run; }
TilePasses tile_passes_avx512() { return {&KernelAvx512::rasterize, &KernelAvx512::shade_tile}; }

}  // namespace facet::pipeline
