// The tile kernel built for avx512 (this file gets that ISA's compiler flags).
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

TileKernel tile_kernel_avx512() { return &TileKernelImpl<simd::XsimdOps<xsimd::avx512bw>>::run; }

}  // namespace facet::pipeline
