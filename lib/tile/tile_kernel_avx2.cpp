// The tile kernel built for avx2 (this file gets that ISA's compiler flags).
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

TileKernel tile_kernel_avx2() { return &TileKernelImpl<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>>::run; }

}  // namespace facet::pipeline
