// The triangle cull built for avx2 (this file gets that ISA's compiler flags).
#include "geometry/triangle_cull_impl.hpp"

namespace facet::pipeline {

TriangleCullFn triangle_cull_avx2() { return &TriangleCullImpl<xsimd::fma3<xsimd::avx2>>::run; }

}  // namespace facet::pipeline
