// Lighting many points at once: the flat mode's per-triangle lighting (centroid, mean
// normal) collected across triangles and evaluated kMax at a time in SIMD lanes instead
// of one at a time. Lanes are independent, so a point's intensity does not depend on
// which other points share its batch (determinism across chunkings and thread counts).
// One build per ISA in the kernel table (kernels/kernels.hpp), so Isa::scalar stays one lane.
#pragma once

#include "shading/light_set.hpp"

namespace facet::pipeline {

struct LightBatch {
  static constexpr int kMax = 16;
  float p[3][kMax];  // camera-space points
  float n[3][kMax];  // normals, not necessarily unit (zero: unlit by diffuse/specular)
  float out[kMax];   // intensity
  int count = 0;
};

// Fills out[0, count) for material exponent `specular` (kMatte: none), cut =
// simd::specular_cut(specular).
using LightBatchFn = void (*)(const simd::LightSet& lights, float specular, float cut, LightBatch& batch);

}  // namespace facet::pipeline
