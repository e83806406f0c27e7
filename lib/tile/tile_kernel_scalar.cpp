// The tile kernel with one lane (Isa::scalar): the same algorithm, baseline x86-64.
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

TileKernel tile_kernel_scalar() { return &TileKernelImpl<simd::Lane1Ops>::run; }

}  // namespace facet::pipeline
