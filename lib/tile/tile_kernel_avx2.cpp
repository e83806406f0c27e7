// The tile kernel built for avx2 (this file gets that ISA's compiler flags).
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

using KernelAvx2 = TileKernelImpl<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>>;

TileKernel tile_kernel_avx2() { return &KernelAvx2::run; }
TilePasses tile_passes_avx2() { return {&KernelAvx2::rasterize, &KernelAvx2::shade_tile}; }

}  // namespace facet::pipeline
