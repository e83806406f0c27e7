// The mapping between camera space and the screen (docs/design.md section 1): projection
// plane at d = 1, viewport height 1 and width W/H, row 0 at the top.
#pragma once

#include <glm/glm.hpp>

#include "reference/camera_vertex.hpp"
#include "reference/raster_triangle.hpp"

namespace facet::reference {

// x_s = W/2 + (x/z) H,  y_s = H/2 - (y/z) H. Needs z > 0 (clip at the near plane first).
ScreenTriangle project(const CameraTriangle& t, int width, int height);

// The camera-space point seen at the center of pixel (px, py) at depth 1/z = inv_z:
// viewport x' = ((px + 0.5)/W - 0.5) W/H, y' = 0.5 - (py + 0.5)/H, z = 1/inv_z,
// P = (x' z, y' z, z).
glm::dvec3 point_at_pixel(int px, int py, double inv_z, int width, int height);

}  // namespace facet::reference
