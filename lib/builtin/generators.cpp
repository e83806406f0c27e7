// The book's model generators (docs/design.md section 3).
#include <cmath>
#include <numbers>

#include "facet/builtin_scenes.hpp"

namespace facet {

Model make_sphere(int divs, Color8 color, SphereRings rings) {
  if (rings == SphereRings::icosphere) return make_icosphere(icosphere_frequency(divs), color);
  Model m;
  m.name = "sphere";
  const double step = 2.0 / divs;
  m.positions.reserve(std::size_t(divs + 1) * divs);
  for (int d = 0; d <= divs; ++d) {
    // Even in angle: latitude -pi/2 + pi d/divs, so y = -cos(pi d/divs) runs from -1 to 1
    // like the book's rings and the triangles keep their winding.
    const double angle = std::numbers::pi * d / divs;
    const double y = rings == SphereRings::even_in_y ? step * (d - divs / 2.0) : -std::cos(angle);
    const double r = rings == SphereRings::even_in_y ? std::sqrt(std::max(0.0, 1.0 - y * y))
                                                     : (d == 0 || d == divs ? 0.0 : std::sin(angle));
    for (int i = 0; i < divs; ++i) {
      const double a = 2.0 * std::numbers::pi * i / divs;
      m.positions.push_back({float(r * std::cos(a)), float(y), float(r * std::sin(a))});
    }
  }
  m.normals = m.positions;  // a unit sphere's normal is its position
  // Ring 0's and ring divs' vertices coincide (r = 0), so their triangles have zero
  // area: kept, as in the book, and rejected cheaply by the rasterizers.
  m.triangles.reserve(std::size_t(2) * divs * divs);
  for (int d = 0; d < divs; ++d) {
    for (int i = 0; i < divs; ++i) {
      const std::uint32_t i0 = d * divs + i;
      const std::uint32_t i1 = (d + 1) * divs + (i + 1) % divs;
      const std::uint32_t i2 = d * divs + (i + 1) % divs;
      const std::uint32_t i3 = i0 + divs;
      m.triangles.push_back({{i0, i1, i2}, {i0, i1, i2}, color});
      m.triangles.push_back({{i0, i3, i1}, {i0, i3, i1}, color});
    }
  }
  compute_bounds(m);
  // Every vertex lies on the unit sphere, whatever the box center's round-off says.
  m.bounds_center = {};
  m.bounds_radius = std::nextafter(1.0f, 2.0f);
  return m;
}

Model make_cube() {
  Model m;
  m.name = "cube";
  m.positions = {{1, 1, 1},   {-1, 1, 1},   {-1, -1, 1}, {1, -1, 1},
                 {1, 1, -1},  {-1, 1, -1},  {-1, -1, -1}, {1, -1, -1}};
  m.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const Color8 red{255, 0, 0}, green{0, 255, 0}, blue{0, 0, 255}, yellow{255, 255, 0},
      purple{255, 0, 255}, cyan{0, 255, 255};
  auto face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t n, Color8 col) {
    m.triangles.push_back({{a, b, c}, {n, n, n}, col});
  };
  face(0, 1, 2, 0, red);    face(0, 2, 3, 0, red);
  face(4, 0, 3, 1, green);  face(4, 3, 7, 1, green);
  face(5, 4, 7, 2, blue);   face(5, 7, 6, 2, blue);
  face(1, 5, 6, 3, yellow); face(1, 6, 2, 3, yellow);
  face(1, 0, 5, 4, purple); face(5, 0, 4, 4, purple);
  face(2, 6, 7, 5, cyan);   face(2, 7, 3, 5, cyan);
  compute_bounds(m);  // center 0, radius sqrt(3)
  return m;
}

}  // namespace facet
