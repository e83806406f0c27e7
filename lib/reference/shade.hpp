// The three shading modes of chapter 13 on top of the illumination equation
// (docs/design.md section 2), and the conversion of color times illumination to a pixel.
#pragma once

#include <array>
#include <cstdint>

#include "facet/scene.hpp"
#include "reference/camera_vertex.hpp"
#include "reference/illumination.hpp"

namespace facet::reference {

// Flat: one value per triangle, at the centroid of the original (unclipped) camera-space
// triangle, with the normalized mean of its three corner normals; viewer at the origin.
double flat_illumination(const CameraSpaceLights& lights, const CameraTriangle& original,
                         double specular);

// Gouraud: fills each corner's `illumination` from its own position and normal.
void light_corners(const CameraSpaceLights& lights, CameraTriangle& corners, double specular);

// Phong: the equation at camera-space point `point` with the interpolated (not yet
// normalized) normal; illuminate() normalizes it. The viewer vector is -point.
double phong_illumination(const CameraSpaceLights& lights, const glm::dvec3& point,
                          const glm::dvec3& interpolated_normal, double specular);

// pixel = min(255, floor(color * I + 0.5)) per channel (no gamma), never below 0.
std::array<std::uint8_t, 3> modulate(Color8 color, double illumination);

}  // namespace facet::reference
