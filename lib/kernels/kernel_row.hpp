// What every kernels_<isa>.cpp compiles: the kernel templates, and the row of the kernel
// table made from them for one lane layout. Include only after defining FACET_ISA. (The
// SIMD rows also include geometry/triangle_cull_impl.hpp, which needs xsimd lanes.)
#pragma once

#include <cstddef>
#include <utility>

#include "kernels/kernels.hpp"
#include "shading/batch_lighting_impl.hpp"
#include "simd/fast_math.hpp"
#include "simd/isa_namespace.hpp"
#include "tile/tile_kernel_impl.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

// The row's own batch lighting (every row but AVX-512's, which names the AVX2 build).
template <class Ops>
struct OwnLightBatch {
  template <ShadingQuality Q, simd::LightKey K>
  static constexpr LightBatchFn fn() {
    return &BatchLightingImpl<Ops, Q, K>::run;
  }
};

template <class Ops, ShadingQuality Q>
void pow_probe(const float* x, const float* s, float* out, int n) {
  for (int i = 0; i + Ops::lanes <= n; i += Ops::lanes)
    Ops::store(out + i, simd::specular_pow<Ops, Q.pow>(Ops::load(x + i), Ops::load(s + i)));
}

template <class Ops, ShadingQuality Q>
void inv_sqrt_probe(const float* x, float* out, int n) {
  for (int i = 0; i + Ops::lanes <= n; i += Ops::lanes)
    Ops::store(out + i, simd::inv_sqrt<Ops, Q.inv_sqrt>(Ops::load(x + i)));
}

template <class Ops, ShadingQuality Q>
void recip_probe(const float* x, float* out, int n) {
  for (int i = 0; i + Ops::lanes <= n; i += Ops::lanes)
    Ops::store(out + i, simd::recip<Ops, Q.recip>(Ops::load(x + i)));
}

// Entry k of a setting's variants: key k of simd::kLightKeyTable at a keyed level, the
// general kernel elsewhere (kernels/kernels.hpp).
template <ShadingQuality Q, std::size_t k>
inline constexpr simd::LightKey kVariantKey = has_keyed_variants(Q) ? simd::kLightKeyTable[k] : simd::kGeneralLightKey;

constexpr ShadingQuality per_pixel(ShadingQuality q) {
  q.rate = ShadingRate::per_pixel;
  return q;
}

template <class Ops, class LightBatchOf, ShadingQuality Q, std::size_t... k>
constexpr ShadeKernels shade_kernels(std::index_sequence<k...>) {
  using Tile = TileKernelImpl<Ops>;
  return {{&Tile::template run<Q, kVariantKey<Q, k>>...},
          {&Tile::template shade_tile<Q, kVariantKey<Q, k>>...},
          // Batch lighting (flat, Gouraud) has no rate: the coarse level's is fastest's.
          {LightBatchOf::template fn<per_pixel(Q), kVariantKey<Q, k>>()...},
          &pow_probe<Ops, Q>,
          &inv_sqrt_probe<Ops, Q>,
          &recip_probe<Ops, Q>};
}

template <class Ops, class LightBatchOf, ShadingQuality Q>
constexpr ShadeKernels shade_kernels() {
  return shade_kernels<Ops, LightBatchOf, Q>(std::make_index_sequence<simd::kLightKeys>());
}

template <class Ops, class LightBatchOf, SpecularPow P>
constexpr std::array<ShadeKernels, kInvSqrtMethods> shade_kernels_for_pow() {
  return {shade_kernels<Ops, LightBatchOf, ShadingQuality{P, InvSqrt::exact}>(),
          shade_kernels<Ops, LightBatchOf, ShadingQuality{P, InvSqrt::newton}>(),
          shade_kernels<Ops, LightBatchOf, ShadingQuality{P, InvSqrt::estimate}>()};
}

// The row for lane layout `Ops`: the tile kernel built here at every shading quality, with
// the cull, survivor set-up and batch lighting the row names (the scalar row culls and
// sets up without SIMD; AVX-512 lights with AVX2).
template <class Ops, class LightBatchOf = OwnLightBatch<Ops>>
constexpr IsaKernels kernel_row(Isa isa, TriangleCullFn cull, SurvivorSetupFn survivor_setup = nullptr,
                                 CurvedSetupFn curved_setup = &curved_setup_scalar) {
  return {isa,
          &TileKernelImpl<Ops>::rasterize,
          {shade_kernels_for_pow<Ops, LightBatchOf, SpecularPow::exact>(),
           shade_kernels_for_pow<Ops, LightBatchOf, SpecularPow::polynomial>(),
           shade_kernels_for_pow<Ops, LightBatchOf, SpecularPow::fast>()},
          shade_kernels<Ops, LightBatchOf, kQualityFastest>(),
          shade_kernels<Ops, LightBatchOf, kQualityCoarse>(),
          cull,
          survivor_setup,
          curved_setup};
}

}  // namespace FACET_ISA
}  // namespace facet::pipeline
