// Sphere patches in the reference rasterizer (docs/design.md section 2, "Sphere patches"):
// a curved triangle whose fit is convex is drawn where its sphere is, inside the cone from
// the sphere's centre through its corners, with the sphere's depth. Double precision,
// written apart from the fast path's (geometry/curved_fit.cpp, the tile kernel's pass 1).
#pragma once

#include <glm/glm.hpp>

#include "reference/camera_vertex.hpp"
#include "reference/curved_surface.hpp"

namespace facet::reference {

struct SpherePatch {
  glm::dvec3 center{0.0};
  double radius = 0;
  glm::dvec3 side[3];  // inward unit normals of the cone's planes through c and edges (k, k + 1)
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // pixels whose centers may see the patch
};

// The patch of `sphere` (fit_sphere of the same corners) over the corners, or false when the
// triangle is drawn as before (section 2's rule: a concave fit or none, the camera inside
// the sphere, a corner or the patch's hull behind the near plane, the centre nearer than
// r/20 to the triangle's plane).
bool make_sphere_patch(const CurvedSphere& sphere, const CameraTriangle& corners, int width, int height,
                       SpherePatch& out);

// Where the view ray through pixel (px, py) enters the patch: true, with the point.
bool patch_hit(const SpherePatch& patch, int px, int py, int width, int height, glm::dvec3& point);

}  // namespace facet::reference
