#include "geometry/triangle_cull.hpp"

#include "geometry/geometry_stage.hpp"

namespace facet::pipeline {

std::uint32_t triangle_cull_scalar(const Triangle* tris, std::uint32_t begin, std::uint32_t end, const CameraVertex* slots,
                                   int width, int height, bool drop_small, std::uint32_t* keep, CullCounts& culled) {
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
    if (!projected) {
      keep[kept++] = t;
      continue;
    }
    const CullCause why = snapped_cull_cause(s, width, height, drop_small);
    if (why == CullCause::kVisible) keep[kept++] = t;
    else culled.add(why);
  }
  return kept;
}

}  // namespace facet::pipeline
