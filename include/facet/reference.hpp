// facet: the reference rasterizer, the ground truth for the fast path.
//
// Scalar, double precision, written for clarity rather than speed. It follows exactly
// the rules of docs/design.md (sections 1, 2 and 4): pixel centers, top-left fill rule, near-plane clipping at
// z = 1 that splits triangles, perspective-correct attributes, a 1/z depth buffer,
// back-face culling, and the three shading modes. It shares only the scene model with
// the fast path, so it is an independent check of it.
//
// Part of facet_reference (CMake target facet::reference), not of the core library facet.
#pragma once

#include <cstdint>

#include "facet/framebuffer.hpp"
#include "facet/scene.hpp"
#include "facet/shading.hpp"

namespace facet {

struct ReferenceStats {
  std::uint64_t triangles_in = 0;        // triangles submitted (all instances)
  std::uint64_t triangles_culled = 0;    // back-facing or zero-area
  std::uint64_t triangles_clipped = 0;   // split or shortened by the near plane
  std::uint64_t triangles_rasterized = 0;
  std::uint64_t fragments_shaded = 0;    // pixels that passed the depth test
  std::uint64_t patches = 0;             // curved: triangles drawn as sphere patches (back faces too)
};

// Renders `scene` into `color` (whose size sets the canvas; the viewport keeps height 1
// and width W/H). `depth` and `ids`, when non-null views, must have the same size and
// receive 1/z and instance index + 1. Clears everything first (background color, alpha
// 0, depth 0, id 0). Errors: invalid_argument for bad views, invalid_scene from
// validate(). Cost: O(triangles + covered bounding-box pixels), single thread.
Status render_reference(const Scene& scene, Shading shading, const ColorView& color,
                        const DepthView& depth = {}, const IdView& ids = {},
                        ReferenceStats* stats = nullptr);

}  // namespace facet
