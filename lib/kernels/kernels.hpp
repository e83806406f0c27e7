// The kernel table: for each ISA, every function that is compiled once per ISA (the tile
// stage's passes, the geometry stage's SIMD triangle cull, batch lighting). The renderer
// picks one row when it is built and calls through it; benchmarks and tests ask for a row
// by ISA. Each row's functions live in lib/kernels/kernels_<isa>.cpp, the only files
// built with that ISA's compiler flags (lib/base/isa_features.def), each in its own
// namespace (simd/isa_namespace.hpp).
#pragma once

#include "facet/isa.hpp"
#include "geometry/triangle_cull.hpp"
#include "shading/batch_lighting.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

struct IsaKernels {
  Isa isa;
  TileKernel tile;                // both tile passes, scratch on the stack
  TilePasses tile_passes;         // the same passes one by one (benchmarks, tests)
  TriangleCullFn triangle_cull;   // a cached chunk's triangles, many at a time
  LightBatchFn light_batch;       // flat triangles and Gouraud corners, many at a time
};

// The row for `isa` (scalar, sse4_2, avx2 or avx512; automatic: best_isa()). The caller
// checks isa_supported() first: a row of an ISA the CPU lacks would fault when called.
const IsaKernels& kernels_for(Isa isa);

// The widest ISA this CPU supports.
Isa best_isa();

// The rows, one defined in each kernels_<isa>.cpp.
extern const IsaKernels kScalarKernels, kSse42Kernels, kAvx2Kernels, kAvx512Kernels;

// The AVX2 build of batch lighting, which the AVX-512 row uses too (kernels_avx512.cpp).
void light_batch_avx2(const simd::LightSet& lights, float specular, float cut, LightBatch& batch);

}  // namespace facet::pipeline
