// The kernels built for AVX2 + FMA (8 lanes): CMakeLists.txt gives this file the avx2
// row's flags of lib/base/isa_features.def.
#define FACET_ISA isa_avx2
#if !defined(__AVX2__) || !defined(__FMA__) || !defined(__BMI2__) || !defined(__LZCNT__) || !defined(__F16C__)
#error "kernels_avx2.cpp needs the avx2 row's flags (lib/base/isa_features.def)"
#endif

#include "geometry/triangle_cull_impl.hpp"
#include "kernels/kernels.hpp"
#include "shading/batch_lighting_impl.hpp"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {

namespace {

using Arch = xsimd::fma3<xsimd::avx2>;
using Tile = TileKernelImpl<simd::XsimdOps<Arch>>;

}  // namespace

void light_batch_avx2(const simd::LightSet& lights, float specular, float cut, LightBatch& batch) {
  BatchLightingImpl<simd::XsimdOps<Arch>>::run(lights, specular, cut, batch);
}

extern const IsaKernels kAvx2Kernels =
    {Isa::avx2, &Tile::run, {&Tile::rasterize, &Tile::shade_tile},
     &TriangleCullImpl<Arch>::run, &light_batch_avx2};

}  // namespace facet::pipeline
