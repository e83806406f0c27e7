// facet: the three shading modes of the book's chapter 13 (docs/design.md section 2).
#pragma once

#include <optional>
#include <string_view>

namespace facet {

enum class Shading {
  flat,     // once per triangle: centroid, normalized mean of the corner normals
  gouraud,  // at the three corners; illumination interpolated perspective-correctly
  phong,    // normals interpolated and normalized per pixel, P recovered from (x', y', 1/z)
};

const char* to_string(Shading s);
std::optional<Shading> parse_shading(std::string_view name);

}  // namespace facet
