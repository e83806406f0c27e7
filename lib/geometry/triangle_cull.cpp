#include "geometry/triangle_cull.hpp"

#include "geometry/geometry_stage.hpp"

namespace facet::pipeline {

namespace {

// One triangle at a time through snapped_visible itself: Isa::scalar, and the reference
// the SIMD builds are tested against.
std::uint32_t cull_scalar(const Triangle* tris, std::uint32_t begin, std::uint32_t end, const CameraVertex* slots,
                          int width, int height, std::uint32_t* keep) {
  constexpr std::uint32_t kMask = VertexCache::kSlots - 1;
  std::uint32_t kept = 0;
  for (std::uint32_t t = begin; t < end; ++t) {
    SnappedTriangle s;
    bool projected = true;
    for (int k = 0; k < 3; ++k) {
      const CameraVertex& v = slots[tris[t].position[k] & kMask];
      projected &= v.X != CameraVertex::kNotProjected;
      s.X[k] = v.X;
      s.Y[k] = v.Y;
    }
    if (!projected || snapped_visible(s, width, height)) keep[kept++] = t;
  }
  return kept;
}

}  // namespace

TriangleCullFn triangle_cull_scalar() { return &cull_scalar; }

TriangleCullFn triangle_cull(Isa isa) {
  switch (isa) {
    case Isa::sse4_2: return triangle_cull_sse4_2();
    case Isa::avx2: return triangle_cull_avx2();
    case Isa::avx512: return triangle_cull_avx512();
    default: return triangle_cull_scalar();
  }
}

}  // namespace facet::pipeline
