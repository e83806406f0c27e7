// facet: the three shading modes of the book's chapter 13, and a fourth that lights the
// curved surface the corner normals describe (docs/design.md section 2).
#pragma once

#include <optional>
#include <string_view>

namespace facet {

enum class Shading {
  flat,     // once per triangle: centroid, normalized mean of the corner normals
  gouraud,  // at the three corners; illumination interpolated perspective-correctly
  phong,    // normals interpolated and normalized per pixel, P recovered from (x', y', 1/z)
  curved,   // Phong on the sphere fitted to each triangle's corners and normals, where the
            // view ray meets it, and a convex fit drawn with that sphere's coverage and
            // depth (a sphere patch); plain Phong where the fit does not hold (section 2)
};

const char* to_string(Shading s);
std::optional<Shading> parse_shading(std::string_view name);

}  // namespace facet
