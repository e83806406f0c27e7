// The tile stage's view of one frame (TileFrame), assembled in one place for the
// renderer, the stage benchmarks and the tile-pass tests.
#pragma once

#include <cstdint>

#include "facet/framebuffer.hpp"
#include "facet/scene.hpp"
#include "records/triangle_store.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

// Tile-major 1/z buffer and per-tile clear epochs (kTileSize^2 floats and one word per
// tile of the frame's grid), owned by the caller across the frame's flushes.
struct TileDepth {
  float* depth;
  std::uint32_t* tile_epoch;
  std::uint32_t epoch;  // tiles whose tile_epoch differs are cleared on first touch
  float* tile_far = nullptr;  // per tile, TileFrame::tile_far (nullptr: no hierarchical depth)
};

// The scene's background as the tile stage writes it: RGBA8 with alpha 0 (not covered).
constexpr std::uint32_t background_rgba(const Color8& c) {
  return std::uint32_t(c.r) | std::uint32_t(c.g) << 8 | std::uint32_t(c.b) << 16;
}

// Every skip on (TileFrame's flags), the view not cleared by the caller.
TileFrame make_tile_frame(const TriangleStore& store, const TileBins& bins, const TileDepth& depth,
                          const ColorView& color, const IdView& ids, Shading shading, const simd::LightSet& lights,
                          const Color8& background);

}  // namespace facet::pipeline
