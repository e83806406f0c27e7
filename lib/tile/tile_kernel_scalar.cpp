// The tile kernel with one lane (Isa::scalar): the same algorithm, baseline x86-64.
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

using KernelScalar = TileKernelImpl<simd::Lane1Ops>;

TileKernel tile_kernel_scalar() { return &KernelScalar::run; }
TilePasses tile_passes_scalar() { return {&KernelScalar::rasterize, &KernelScalar::shade_tile}; }

}  // namespace facet::pipeline
