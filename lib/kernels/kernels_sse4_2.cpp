// The kernels built for SSE4.2 (4 lanes): CMakeLists.txt gives this file the sse4_2 row's
// flags of lib/base/isa_features.def.
#define FACET_ISA isa_sse4_2
#if !defined(__SSE4_2__) || !defined(__POPCNT__)
#error "kernels_sse4_2.cpp needs the sse4_2 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernels.hpp"
#include "shading/batch_lighting_impl.hpp"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

namespace {

using Arch = xsimd::sse4_2;
using Tile = TileKernelImpl<simd::XsimdOps<Arch>>;

}  // namespace

extern const IsaKernels kSse42Kernels =
    {Isa::sse4_2, &Tile::run, {&Tile::rasterize, &Tile::shade_tile},
     &TriangleCullImpl<Arch>::run, &BatchLightingImpl<simd::XsimdOps<Arch>>::run};

}  // namespace facet::pipeline
