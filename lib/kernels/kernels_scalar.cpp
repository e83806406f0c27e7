// The kernels with one lane (Isa::scalar): the same algorithms as the SIMD rows, baseline
// x86-64, one pixel, triangle or point at a time.
#define FACET_ISA isa_scalar
#if defined(__AVX__)
#error "kernels_scalar.cpp is the baseline row: build it without ISA flags"
#endif

#include "kernels/kernels.hpp"
#include "shading/batch_lighting_impl.hpp"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

namespace {

using Tile = TileKernelImpl<simd::Lane1Ops>;

}  // namespace

extern const IsaKernels kScalarKernels =
    {Isa::scalar, &Tile::run, {&Tile::rasterize, &Tile::shade_tile},
     &triangle_cull_scalar, &BatchLightingImpl<simd::Lane1Ops>::run};

}  // namespace facet::pipeline
