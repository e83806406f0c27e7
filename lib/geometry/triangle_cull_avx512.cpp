// The triangle cull built for avx512 (this file gets that ISA's compiler flags).
// GCC 12's own avx512fintrin.h trips -Wuninitialized on its _mm512_undefined_* idiom.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "geometry/triangle_cull_impl.hpp"

namespace facet::pipeline {

TriangleCullFn triangle_cull_avx512() { return &TriangleCullImpl<xsimd::avx512bw>::run; }

}  // namespace facet::pipeline
