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

// Which mesh make_sphere builds for a tessellation `divs` (docs/design.md section 3).
enum class SphereRings : std::uint8_t {
  even_in_y,      // the book's: y = (2/divs)(d - divs/2); coarse near the poles
  even_in_angle,  // y = -cos(pi d/divs), radius sin(pi d/divs): even in latitude
  icosphere,      // not rings: make_icosphere(icosphere_frequency(divs)), about as many triangles
};

// The book's sphere generator (docs/design.md section 3): (divs + 1) rings of `divs`
// vertices, normal = vertex, 2 * divs^2 triangles, the pole ones degenerate. divs >= 3.
// `rings` even_in_angle moves the rings only; vertices, indices and triangles are laid out
// the same. `rings` icosphere returns make_icosphere(icosphere_frequency(divs), color).
Model make_sphere(int divs, Color8 color, SphereRings rings = SphereRings::even_in_y);

// The unit icosphere of frequency n (docs/design.md section 3): each of the icosahedron's 20
// faces cut into n^2 triangles by n - 1 lines parallel to each side, every grid point pushed
// out to the sphere. 10 n^2 + 2 vertices (shared, so the mesh is closed), 20 n^2 triangles
// facing outward, normal = vertex (the exact sphere normal). Frequency 2^L has the triangle
// count of L rounds of the usual midpoint subdivision. n is clamped to 1..kMaxIcosphereFrequency.
constexpr int kMaxIcosphereFrequency = 1296;
Model make_icosphere(int frequency, Color8 color);

// The frequency whose 20 n^2 triangles come closest to the 2 divs^2 of make_sphere(divs)
// (n near divs / sqrt(10)), at least 1. divs 15 -> 5 (500 triangles against 450).
int icosphere_frequency(int divs);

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
