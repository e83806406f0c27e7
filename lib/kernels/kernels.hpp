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
#include "geometry/triangle_cull.hpp"
#include "shading/batch_lighting.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

// out[i] = x[i]^s[i], or out[i] = 1/sqrt(x[i]), for i < n, n a multiple of 16: a setting's
// approximation exactly as its kernels compile it (tests/test_quality_math.cpp).
using PowProbeFn = void (*)(const float* x, const float* s, float* out, int n);
using InvSqrtProbeFn = void (*)(const float* x, float* out, int n);

// What one shading quality setting changes in a row.
struct ShadeKernels {
  TileKernel tile;           // both tile passes, scratch on the stack
  TileShadeFn shade;         // tile pass 2 alone
  LightBatchFn light_batch;  // flat triangles and Gouraud corners, many at a time
  PowProbeFn pow;
  InvSqrtProbeFn inv_sqrt;
};

struct IsaKernels {
  Isa isa;
  TileRasterFn rasterize;  // tile pass 1 alone (no quality setting)
  // [SpecularPow][InvSqrt]
  std::array<std::array<ShadeKernels, kInvSqrtMethods>, kSpecularPowMethods> shading;
  TriangleCullFn triangle_cull;   // a cached chunk's triangles, many at a time

  const ShadeKernels& at(const ShadingQuality& q) const { return shading[int(q.pow)][int(q.inv_sqrt)]; }
  // The two tile passes one by one (benchmarks, tests).
  TilePasses passes(const ShadingQuality& q) const { return {rasterize, at(q).shade}; }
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

// The AVX2 build of batch lighting at each quality, which the AVX-512 row uses too
// (kernels_avx512.cpp). Defined in kernels_avx2.cpp as explicit specializations: ordinary
// symbols, where an instantiation would be a weak one outside the ISA's namespace
// (tools/check_isa_symbols.sh).
template <ShadingQuality Q>
void light_batch_avx2(const simd::LightSet& lights, float specular, float cut, LightBatch& batch);
#define FACET_DECLARE_LIGHT_BATCH_AVX2(P, R)                                                                      \
  template <>                                                                                                     \
  void light_batch_avx2<ShadingQuality{SpecularPow::P, InvSqrt::R}>(const simd::LightSet& lights, float specular, \
                                                                    float cut, LightBatch& batch);
FACET_EACH_QUALITY(FACET_DECLARE_LIGHT_BATCH_AVX2)
#undef FACET_DECLARE_LIGHT_BATCH_AVX2

}  // namespace facet::pipeline
