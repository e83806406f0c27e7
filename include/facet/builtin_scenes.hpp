// facet: the book's scenes (docs/design.md section 3), by name, and the sphere and cube
// generators they are built from.
//
// Part of facet_reference (CMake target facet::reference), not of the core library: an
// application that links only facet::facet builds its own scenes (include/facet/scene.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "facet/scene.hpp"

namespace facet {

// How make_sphere places its rings of latitude (docs/design.md section 3).
enum class SphereRings : std::uint8_t {
  even_in_y,      // the book's: y = (2/divs)(d - divs/2); coarse near the poles
  even_in_angle,  // y = -cos(pi d/divs), radius sin(pi d/divs): even in latitude
};

// The book's sphere generator (docs/design.md section 3): (divs + 1) rings of `divs`
// vertices, normal = vertex, 2 * divs^2 triangles, the pole ones degenerate. divs >= 3.
// `rings` moves the rings only; vertices, indices and triangles are laid out the same.
Model make_sphere(int divs, Color8 color, SphereRings rings = SphereRings::even_in_y);

// The book's cube: 8 vertices, 12 triangles, one normal per face, six colors.
Model make_cube();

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
