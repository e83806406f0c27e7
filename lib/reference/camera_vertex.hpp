// A triangle corner in camera space, as the reference rasterizer carries it through
// clipping and interpolation (docs/design.md section 1: camera at the origin, looking
// down +z), in double precision. The fast path's vertex cache slot, projected and
// snapped, is pipeline::CameraVertex (geometry/geometry_stage.hpp).
#pragma once

#include <array>
#include <glm/glm.hpp>

namespace facet::reference {

struct ReferenceCorner {
  glm::dvec3 position;   // camera space
  glm::dvec3 normal;     // camera space, unit at the original corners (Phong)
  double illumination;   // Gouraud: the equation's value at this corner; unused otherwise
};

using CameraTriangle = std::array<ReferenceCorner, 3>;

}  // namespace facet::reference
