// Sizes every stage agrees on.
#pragma once

namespace facet::pipeline {

// Tile side in pixels: the unit of binning, of the tile stage's work and of its scratch.
// 64 beat 32 in most cells measured (docs/performance.md, "Tile size"): at 32 the
// per-tile costs (bin walk, edge classification per triangle and tile, more bin entries
// for the same triangles) dominate, while 64 still gives 510 tiles at 1080p and 100 at
// 600x600 for the threads to share.
constexpr int kTileSize = 64;

// Tiles needed to cover `pixels` along one axis.
constexpr int tiles_for(int pixels) { return (pixels + kTileSize - 1) / kTileSize; }

}  // namespace facet::pipeline
