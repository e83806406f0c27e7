// The kernel table: for each ISA, every function that is compiled once per ISA (the tile
// stage's passes, the geometry stage's SIMD triangle cull, batch lighting). The renderer
// picks one row when it is built and calls through it; benchmarks and tests ask for a row
// by ISA. Each row's functions live in lib/kernels/kernels_<isa>.cpp, the only files
// built with that ISA's compiler flags (lib/base/isa_features.def), each in its own
// namespace (simd/isa_namespace.hpp). What depends on the shading quality
// (facet/quality.hpp) is built once per setting, as template instances, and picked with
// the row: no branch per pixel.
#pragma once

#include <array>

#include "facet/isa.hpp"
#include "facet/quality.hpp"
#include "geometry/curved_setup.hpp"
#include "geometry/survivor_setup.hpp"
#include "geometry/triangle_cull.hpp"
#include "shading/batch_lighting.hpp"
#include "shading/light_key.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

// out[i] = x[i]^s[i], or out[i] = 1/sqrt(x[i]), for i < n, n a multiple of 16: a setting's
// approximation exactly as its kernels compile it (tests/test_quality_math.cpp).
using PowProbeFn = void (*)(const float* x, const float* s, float* out, int n);
using InvSqrtProbeFn = void (*)(const float* x, float* out, int n);
// out[i] = 1/x[i] as the setting's Phong pass 2 recovers z (Recip).
using RecipProbeFn = void (*)(const float* x, float* out, int n);

// What one shading quality setting changes in a row. The tile passes and batch lighting
// come in variants keyed on the frame, indexed by simd::light_key_index() (index 0: the
// general kernel). Only the levels in kKeyedQualities have variants of their own; at every
// other setting each entry is the general kernel (docs/design.md, "Kernel variants keyed
// on the frame").
struct ShadeKernels {
  std::array<TileKernel, simd::kLightKeys> tile;            // both tile passes, scratch on the stack
  std::array<TileShadeFn, simd::kLightKeys> shade;          // tile pass 2 alone
  std::array<LightBatchFn, simd::kLightKeys> light_batch;   // flat triangles and Gouraud corners
  PowProbeFn pow;
  InvSqrtProbeFn inv_sqrt;
  RecipProbeFn recip;

  // The variant index for a frame: its key's, or the general kernel's when `keyed` is
  // false. Pass 2's variants are Phong kernels: other modes take index 0 there
  // (tile_index); batch lighting (flat, Gouraud) takes light_batch_index.
  static int tile_index(Shading shading, const simd::LightKey& key, bool keyed) {
    return keyed && (shading == Shading::phong || shading == Shading::curved) ? simd::light_key_index(key) : 0;
  }
  static int light_batch_index(const simd::LightKey& key, bool keyed) {
    return keyed ? simd::light_key_index(key) : 0;
  }
};

// The levels whose kernels have the keyed variants (the two a user picks for speed).
inline constexpr bool has_keyed_variants(const ShadingQuality& q) {
  return q == kQualityStandard || q == kQualityFastest || q == kQualityCoarse;
}

struct IsaKernels {
  Isa isa;
  TileRasterFn rasterize;  // tile pass 1 alone (no quality setting)
  // [SpecularPow][InvSqrt], Recip::exact
  std::array<std::array<ShadeKernels, kInvSqrtMethods>, kSpecularPowMethods> shading;
  ShadeKernels fastest;           // kQualityFastest (Recip::estimate, per pixel)
  ShadeKernels coarse;            // kQualityCoarse (the one setting with ShadingRate::coarse)
  TriangleCullFn triangle_cull;   // a cached chunk's triangles, many at a time
  SurvivorSetupFn survivor_setup;  // the cull's survivors, many at a time (scalar row: nullptr)
  CurvedSetupFn curved_setup;      // curved frames' fits and patches (scalar row: a lane at a time)

  // q must be quality_built (facet/quality.hpp; the renderer checks it).
  const ShadeKernels& at(const ShadingQuality& q) const {
    return q.rate == ShadingRate::coarse ? coarse : q.recip == Recip::exact ? shading[int(q.pow)][int(q.inv_sqrt)] : fastest;
  }
  // The two tile passes one by one (benchmarks, tests); `variant` indexes the keyed pass 2
  // (ShadeKernels; 0: the general kernel).
  TilePasses passes(const ShadingQuality& q, int variant = 0) const { return {rasterize, at(q).shade[variant]}; }
};

// The row for `isa` (scalar, sse4_2, avx2, avx512 or neon; automatic: best_isa()). The
// caller checks isa_supported() first: a row of an ISA the CPU lacks would fault when
// called, and an ISA this build lacks (isa_built) gets the scalar row.
const IsaKernels& kernels_for(Isa isa);

// The widest ISA this CPU supports.
Isa best_isa();

// The rows, one defined in each kernels_<isa>.cpp that FACET_ISAS builds.
extern const IsaKernels kScalarKernels, kSse42Kernels, kAvx2Kernels, kAvx512Kernels, kNeonKernels;

// Every shading quality setting, as X(pow, inv_sqrt).
#define FACET_EACH_QUALITY(X)                                                                            \
  X(exact, exact)                                                                                        \
  X(exact, newton) X(exact, estimate) X(polynomial, exact) X(polynomial, newton) X(polynomial, estimate) \
      X(fast, exact) X(fast, newton) X(fast, estimate)

// The keyed variants' indices in simd::kLightKeyTable past the general kernel's 0, as X(k).
#define FACET_EACH_KEYED_VARIANT(X) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10)
static_assert(simd::kLightKeys == 11, "FACET_EACH_KEYED_VARIANT lists every key but the general one");

// The AVX2 build of batch lighting at each quality and key, which the AVX-512 row uses too
// (kernels_avx512.cpp). Defined in kernels_avx2.cpp as explicit specializations: ordinary
// symbols, where an instantiation would be a weak one outside the ISA's namespace
// (tools/check_isa_symbols.sh). Every quality (and kQualityFastest) has the general key;
// the keyed levels (has_keyed_variants) have every key.
template <ShadingQuality Q, simd::LightKey K>
void light_batch_avx2(const simd::LightSet& lights, float specular, float cut, LightBatch& batch);
#define FACET_DECLARE_LIGHT_BATCH_AVX2_KEY(Q, K) \
  template <>                                   \
  void light_batch_avx2<Q, K>(const simd::LightSet& lights, float specular, float cut, LightBatch& batch);
#define FACET_DECLARE_LIGHT_BATCH_AVX2(P, R) \
  FACET_DECLARE_LIGHT_BATCH_AVX2_KEY((ShadingQuality{SpecularPow::P, InvSqrt::R}), simd::kGeneralLightKey)
FACET_EACH_QUALITY(FACET_DECLARE_LIGHT_BATCH_AVX2)
FACET_DECLARE_LIGHT_BATCH_AVX2_KEY(kQualityFastest, simd::kGeneralLightKey)
#define FACET_DECLARE_LIGHT_BATCH_AVX2_STANDARD(k) FACET_DECLARE_LIGHT_BATCH_AVX2_KEY(kQualityStandard, simd::kLightKeyTable[k])
#define FACET_DECLARE_LIGHT_BATCH_AVX2_FASTEST(k) FACET_DECLARE_LIGHT_BATCH_AVX2_KEY(kQualityFastest, simd::kLightKeyTable[k])
FACET_EACH_KEYED_VARIANT(FACET_DECLARE_LIGHT_BATCH_AVX2_STANDARD)
FACET_EACH_KEYED_VARIANT(FACET_DECLARE_LIGHT_BATCH_AVX2_FASTEST)
#undef FACET_DECLARE_LIGHT_BATCH_AVX2_STANDARD
#undef FACET_DECLARE_LIGHT_BATCH_AVX2_FASTEST
#undef FACET_DECLARE_LIGHT_BATCH_AVX2

}  // namespace facet::pipeline
