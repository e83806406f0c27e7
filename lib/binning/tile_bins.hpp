// Binning: triangles into fixed-size screen tiles by bounding box. Each tile's bin is a
// chain of fixed-size blocks from one pool, appended in submission order, so the tile
// stage sees every tile's triangles in order. The pool is sized once (bin budget); when
// it runs dry the renderer flushes (rasterizes what is binned) and resets it.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/triangle_setup.hpp"

namespace facet::pipeline {

// Tile side in pixels: 64. Measured against 32 (process CPU ms per frame, 1 thread,
// AVX-512, median of 30, spheres; the machine was shared, so +-20%):
//   phong 1920x1080 divs 15: 7.9 (64) vs 10.5 (32); divs 150: 22.6 vs 25.7;
//   flat 600x600 divs 150: 8.6 vs 10.2; phong 600x600 divs 15: 1.9 vs 2.6;
//   gouraud 1920x1080 divs 15: 3.9 vs 3.3 (the one cell where 32 won).
// At 32 the per-tile costs (bin walk, edge classification per triangle and tile, more bin
// entries for the same triangles) dominate; 64 still gives 510 tiles at 1080p and 100 at
// 600x600 for two threads to share.
constexpr int kTileSize = 64;

struct BinBlock {
  static constexpr int kEntries = 62;  // 256-byte blocks
  std::uint32_t count;
  std::uint32_t next;
  std::uint32_t entry[kEntries];
};

class TileBins {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // Allocates the pool (blocks) and per-tile heads for up to `max_tiles` tiles.
  void allocate(std::size_t blocks, int max_tiles);
  // Starts an empty binning for a tiles_x * tiles_y grid.
  void reset(int tiles_x, int tiles_y);

  // Appends triangle `index` to every tile its bounding box overlaps, starting at the
  // tile-linear position `resume` (0 for a fresh triangle). Returns kNone when done, or the
  // tile position to resume from after a flush when the pool ran dry.
  std::uint32_t bin(const RasterRecord& r, std::uint32_t index, std::uint32_t resume);

  std::uint32_t head(int tile) const { return head_[tile]; }
  const BinBlock& block(std::uint32_t b) const { return pool_[b]; }
  bool empty() const { return used_ == 0; }
  bool tile_empty(int tile) const { return head_[tile] == kNone; }
  std::size_t memory_bytes() const {
    return pool_.capacity() * sizeof(BinBlock) + (head_.capacity() + tail_.capacity()) * sizeof(std::uint32_t);
  }
  std::size_t blocks() const { return pool_.size(); }

 private:
  std::vector<BinBlock> pool_;
  std::vector<std::uint32_t> head_, tail_;
  std::uint32_t used_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
};

}  // namespace facet::pipeline
