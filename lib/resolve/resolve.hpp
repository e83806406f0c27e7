// Resolve: the tile kernel writes color (and ids) into the caller's views as it shades;
// what is left at the end of a frame is the depth view, copied out of the renderer's
// tile-major depth buffer.
#pragma once

#include "facet/framebuffer.hpp"

namespace facet::pipeline {

// Copies the rows of tile `tile` (tile-major `depth`, side `tile_size`) into `view`.
void resolve_depth_tile(const float* depth, int tile_size, int tiles_x, int tile, const DepthView& view);

}  // namespace facet::pipeline
