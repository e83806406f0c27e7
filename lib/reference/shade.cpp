#include "reference/shade.hpp"

#include <algorithm>
#include <cmath>

namespace facet::reference {

double flat_illumination(const CameraSpaceLights& lights, const CameraTriangle& t, double specular) {
  const glm::dvec3 centroid = (t[0].position + t[1].position + t[2].position) / 3.0;
  const glm::dvec3 normal = glm::normalize(t[0].normal + t[1].normal + t[2].normal);
  return illuminate(lights, centroid, normal, -centroid, specular);
}

void light_corners(const CameraSpaceLights& lights, CameraTriangle& corners, double specular) {
  for (ReferenceCorner& v : corners)
    v.illumination = illuminate(lights, v.position, v.normal, -v.position, specular);
}

double phong_illumination(const CameraSpaceLights& lights, const glm::dvec3& point,
                          const glm::dvec3& interpolated_normal, double specular) {
  return illuminate(lights, point, interpolated_normal, -point, specular);
}

std::array<std::uint8_t, 3> modulate(Color8 color, double illumination) {
  const auto channel = [illumination](std::uint8_t c) {
    const double v = std::floor(c * illumination + 0.5);
    if (!(v > 0)) return std::uint8_t(0);  // also NaN, e.g. a point exactly at a light
    return std::uint8_t(std::min(v, 255.0));
  };
  return {channel(color.r), channel(color.g), channel(color.b)};
}

}  // namespace facet::reference
