#include "geometry/batch_lighting_impl.hpp"

namespace facet::pipeline {

LightBatchFn light_batch_scalar() { return &BatchLightingImpl<simd::Lane1Ops>::run; }

LightBatchFn light_batch(Isa isa) {
  switch (isa) {
    case Isa::sse4_2: return light_batch_sse4_2();
    case Isa::avx2:
    case Isa::avx512: return light_batch_avx2();  // 16 points per batch: 8 lanes suffice
    default: return light_batch_scalar();
  }
}

}  // namespace facet::pipeline
