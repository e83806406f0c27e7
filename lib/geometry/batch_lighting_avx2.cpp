// Batch lighting built for avx2 + fma (this file gets that ISA's compiler flags).
#include "geometry/batch_lighting_impl.hpp"

namespace facet::pipeline {

LightBatchFn light_batch_avx2() { return &BatchLightingImpl<simd::XsimdOps<xsimd::fma3<xsimd::avx2>>>::run; }

}  // namespace facet::pipeline
