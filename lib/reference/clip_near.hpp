// Near-plane clipping of a camera-space triangle against z >= 1 (docs/design.md section 1).
#pragma once

#include <array>

#include "reference/camera_vertex.hpp"

namespace facet::reference {

constexpr double kNearZ = 1.0;

// Sutherland-Hodgman against the half-space z >= kNearZ. The kept polygon has up to 4
// corners, none repeated (a corner exactly on z = kNearZ is kept and not cut again); it is
// returned as 0, 1 or 2 triangles (a fan from its first corner) with the input's winding.
// Cut points interpolate position, normal and illumination linearly in camera space,
// always from the kept corner toward the dropped one, so an edge shared by two triangles
// is cut at bit-identical points whichever way each triangle walks it.
// Vertices behind the camera (z <= 0) need no special case: clipping happens in camera
// space before any division by z.
int clip_near(const CameraTriangle& in, std::array<CameraTriangle, 2>& out);

}  // namespace facet::reference
