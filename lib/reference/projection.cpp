#include "reference/projection.hpp"

namespace facet::reference {

ScreenTriangle project(const CameraTriangle& t, int width, int height) {
  ScreenTriangle s;
  for (int i = 0; i < 3; ++i) {
    const glm::dvec3& p = t[i].position;
    s.x[i] = 0.5 * width + (p.x / p.z) * height;
    s.y[i] = 0.5 * height - (p.y / p.z) * height;
  }
  return s;
}

glm::dvec3 point_at_pixel(int px, int py, double inv_z, int width, int height) {
  const double xv = ((px + 0.5) / width - 0.5) * width / height;
  const double yv = 0.5 - (py + 0.5) / height;
  const double z = 1.0 / inv_z;
  return {xv * z, yv * z, z};
}

}  // namespace facet::reference
