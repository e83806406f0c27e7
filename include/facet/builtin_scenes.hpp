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

}  // namespace facet
