// What every kernels_<isa>.cpp compiles: the kernel templates, and the row of the kernel
// table made from them for one lane layout. Include only after defining FACET_ISA. (The
// SIMD rows also include geometry/triangle_cull_impl.hpp, which needs xsimd lanes.)
#pragma once

#include "kernels/kernels.hpp"
#include "shading/batch_lighting_impl.hpp"
#include "simd/isa_namespace.hpp"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

// The row for lane layout `Ops`: the tile kernel built here, with the cull and batch
// lighting the row names (the scalar row culls without SIMD; AVX-512 lights with AVX2).
template <class Ops>
constexpr IsaKernels kernel_row(Isa isa, TriangleCullFn cull, LightBatchFn light_batch) {
  using Tile = TileKernelImpl<Ops>;
  return {isa, &Tile::run, {&Tile::rasterize, &Tile::shade_tile}, cull, light_batch};
}

}  // namespace FACET_ISA
}  // namespace facet::pipeline
