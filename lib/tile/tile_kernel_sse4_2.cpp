// The tile kernel built for sse4_2 (this file gets that ISA's compiler flags).
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

using KernelSse42 = TileKernelImpl<simd::XsimdOps<xsimd::sse4_2>>;

TileKernel tile_kernel_sse4_2() { return &KernelSse42::run; }
TilePasses tile_passes_sse4_2() { return {&KernelSse42::rasterize, &KernelSse42::shade_tile}; }

}  // namespace facet::pipeline
