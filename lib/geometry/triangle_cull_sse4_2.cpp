// The triangle cull built for sse4_2 (this file gets that ISA's compiler flags).
#include "geometry/triangle_cull_impl.hpp"

namespace facet::pipeline {

TriangleCullFn triangle_cull_sse4_2() { return &TriangleCullImpl<xsimd::sse4_2>::run; }

}  // namespace facet::pipeline
