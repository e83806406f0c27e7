// facet: the book's reference scenes (docs/design.md section 3), by name.
#pragma once

#include <span>
#include <string_view>

#include "facet/scene.hpp"

namespace facet {

// Names accepted by make_builtin_scene: "spheres", "shading", "close-light" and
// "raytracer" (the book's Part I scene: four true spheres, the yellow one of radius
// 5000 as the floor, reflective materials; meant for the ray tracer).
std::span<const std::string_view> builtin_scene_names();

// Builds a built-in scene with sphere tessellation `divs` (>= 3; the book uses 15).
// Returns invalid_argument for an unknown name or a bad divs.
Status make_builtin_scene(std::string_view name, int divs, Scene& out);

// Tessellation choices beyond divs, for measuring error per tessellation (facet sweep).
struct BuiltinSceneOptions {
  int divs = 15;                               // sphere tessellation, 3..4096
  SphereRings rings = SphereRings::even_in_y;  // every sphere mesh of the scene
  // `spheres` only: the floor's trapezoid as a floor_divs x floor_divs grid of quads (2
  // triangles each, bilinear in its corners, so still planar), 1..1024; 1 is the book's
  // two triangles. Other scenes have no floor and ignore it.
  int floor_divs = 1;
};
// The defaults build exactly what make_builtin_scene(name, divs) builds. Errors:
// invalid_argument for an unknown name, divs or floor_divs out of range.
Status make_builtin_scene(std::string_view name, const BuiltinSceneOptions& options, Scene& out);

}  // namespace facet
