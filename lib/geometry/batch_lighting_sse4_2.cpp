// Batch lighting built for sse4_2 (this file gets that ISA's compiler flags).
#include "geometry/batch_lighting_impl.hpp"

namespace facet::pipeline {

LightBatchFn light_batch_sse4_2() { return &BatchLightingImpl<simd::XsimdOps<xsimd::sse4_2>>::run; }

}  // namespace facet::pipeline
