// The illumination equation of docs/design.md section 2 in GLSL 3.30, and facet's
// projection (section 1), for the three shading modes.
#pragma once

#include "facet/shading.hpp"
#include "facet/status.hpp"

namespace facet::peer {

// Vertex attribute locations shared by the shaders and the vertex buffers.
constexpr unsigned kPositionAttribute = 0;  // model-space corner position
constexpr unsigned kNormalAttribute = 1;    // model-space normal (flat: the triangle's mean normal)
constexpr unsigned kColorAttribute = 2;     // material color, 0..255
constexpr unsigned kCentroidAttribute = 3;  // flat only: the triangle's model-space centroid

// Compiles and links the program of `mode` for a scene with `points` point and
// `directionals` directional lights (0..16 each); `program` receives its GL name.
// Errors: io_error with the GLSL compiler's or linker's log.
Status build_program(Shading mode, int points, int directionals, unsigned& program);

}  // namespace facet::peer
