// The tile kernel built for sse4_2 (this file gets that ISA's compiler flags).
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

TileKernel tile_kernel_sse4_2() { return &TileKernelImpl<simd::XsimdOps<xsimd::sse4_2>>::run; }

}  // namespace facet::pipeline
