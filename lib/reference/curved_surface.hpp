// Curved shading in the reference rasterizer (docs/design.md section 2, "Curved"): the
// sphere fitted to a triangle's corners and normals, and where a pixel's view ray meets
// it. Double precision, written apart from the fast path's (geometry/curved_fit.hpp, the
// tile kernel's pass 2) so that the two check each other.
#pragma once

#include <glm/glm.hpp>

#include "reference/camera_vertex.hpp"

namespace facet::reference {

struct CurvedSphere {
  bool fitted = false;  // false: plain Phong for the whole triangle
  glm::dvec3 center{0.0};
  double radius = 0;  // signed: < 0 when the corner normals point toward the center
  double reach = 0;   // the farthest a pixel's hit may lie from its chord point
};

// The least-squares sphere through the original (unclipped) corners, or fitted = false
// where section 2's rule falls back to plain Phong.
CurvedSphere fit_sphere(const CameraTriangle& corners);

// The view ray through `chord` (the pixel's point on the triangle, camera at the origin)
// against the sphere: true and the surface point and unit normal where it takes the
// sphere; false where the pixel stays plain Phong (no fit, a miss, beyond the reach).
bool curved_point(const CurvedSphere& sphere, const glm::dvec3& chord, glm::dvec3& point, glm::dvec3& normal);

}  // namespace facet::reference
