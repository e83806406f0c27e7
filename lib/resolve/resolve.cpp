#include "resolve/resolve.hpp"

#include <algorithm>
#include <cstring>

namespace facet::pipeline {

void resolve_depth_tile(const float* depth, int tile_size, int tiles_x, int tile, const DepthView& view) {
  const int ox = (tile % tiles_x) * tile_size, oy = (tile / tiles_x) * tile_size;
  const int w = std::min(tile_size, view.width - ox), h = std::min(tile_size, view.height - oy);
  const float* src = depth + std::size_t(tile) * tile_size * tile_size;
  for (int j = 0; j < h; ++j) std::memcpy(view.row(oy + j) + ox, src + j * tile_size, sizeof(float) * std::size_t(w));
}

}  // namespace facet::pipeline
