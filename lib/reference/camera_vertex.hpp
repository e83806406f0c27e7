// A triangle corner in camera space, as the reference rasterizer carries it through
// clipping and interpolation (design.md section 1: camera at the origin, looking down +z).
#pragma once

#include <array>
#include <glm/glm.hpp>

namespace facet::reference {

struct CameraVertex {
  glm::dvec3 position;   // camera space
  glm::dvec3 normal;     // camera space, unit at the original corners (Phong)
  double illumination;   // Gouraud: the equation's value at this corner; unused otherwise
};

using CameraTriangle = std::array<CameraVertex, 3>;

}  // namespace facet::reference
