// Tile stage: one call per (tile, flush) rasterizes the tile's bin in submission order.
//   pass 1 (rasterize): per triangle, coverage (32-bit edge steps, 8x8 blocks for large
//           triangles) and the strict 1/z test against the tile's depth; the winner's
//           triangle index goes to a tile visibility buffer (TileScratch), and for Gouraud
//           and Phong the winner's attribute planes evaluated at the pixel (a small G-buffer);
//   pass 2 (shade): every pixel whose winner changed is shaded exactly once (the planes'
//           values loaded, the rest of the shade data gathered by index), packed to RGBA8
//           and written to the caller's view (resolve).
// The renderer calls the TileKernel (both passes, scratch on the stack); the passes are
// also exposed one by one (TilePasses) so benchmarks can time each alone.
// Kernels are templates over the lane layout, instantiated per ISA in their own files.
#pragma once

#include <cstdint>

#include "binning/tile_bins.hpp"
#include "facet/shading.hpp"
#include "records/triangle_records.hpp"
#include "shading/light_set.hpp"

namespace facet::pipeline {

struct TileFrame {
  const RasterRecord* raster;
  ShadeStore store;
  const TileBins* bins;
  float* depth;               // tile-major: kTileSize^2 floats per tile, 1/z, 0 = empty
  std::uint32_t* tile_epoch;  // == epoch once the tile was cleared this frame
  std::uint32_t epoch;
  std::uint8_t* color;        // caller's RGBA8 view
  std::ptrdiff_t color_pitch;
  std::uint32_t* ids;         // optional: instance + 1
  std::ptrdiff_t ids_pitch;
  int width, height, tiles_x;  // the views' (a band's) size and tile grid
  // Where the views lie in the frame, and its size (a band, FrameRegion; make_tile_frame:
  // the whole frame). Phong's P is recovered from frame coordinates.
  int frame_x, frame_y, frame_width, frame_height;
  Shading shading;
  const simd::LightSet* lights;
  std::uint32_t background;   // RGBA8, alpha 0
  // Hierarchical depth (SkipSettings::tile_depth): per tile, 0 or a lower bound of every
  // 1/z the tile holds, reset when the tile is cleared; nullptr: off.
  float* tile_far;
  // SkipSettings, as the tile stage reads them (make_tile_frame: all on).
  bool accepted_rectangle, block_level, block_depth, covered_drop, covered_clear;
  bool view_cleared;          // RendererSettings::view_cleared: clear depth only
  // The frame is drawn in one pass and nothing reads its depth afterwards (no depth view):
  // each tile's 1/z lives in its TileScratch, in cache, for that tile's two passes, and
  // `depth` is neither cleared nor written (make_tile_frame: false).
  bool depth_in_scratch = false;
};

// What one tile pass did (FrameStats' tile counters): pass 1 counts into
// TileScratch::counts, pass 2 adds `fragments`.
struct TileCounts {
  std::uint64_t fragments = 0;          // pixels shaded
  std::uint64_t pairs_out = 0, pairs_partial = 0, pairs_whole = 0;
  std::uint64_t blocks_accepted = 0, blocks_rejected = 0;
  std::uint64_t depth_culled = 0;       // pairs rejected by the tile's hierarchical depth
  std::uint64_t blocks_depth_culled = 0;  // blocks rejected by their own hierarchical depth
  std::uint64_t dropped = 0;            // pairs before a nearer record covering the tile: skipped
  std::uint64_t depth_rejected = 0;     // covered pixels that failed the depth test
  std::uint32_t covered_whole = 0;      // 1: a triangle covered the whole tile in this pass
  std::uint32_t clear_skipped = 0;      // 1: the tile's first touch this frame left color and ids alone
  TileCounts& operator+=(const TileCounts& o) {
    fragments += o.fragments, pairs_out += o.pairs_out, pairs_partial += o.pairs_partial;
    pairs_whole += o.pairs_whole, blocks_accepted += o.blocks_accepted, blocks_rejected += o.blocks_rejected;
    depth_culled += o.depth_culled, depth_rejected += o.depth_rejected;
    blocks_depth_culled += o.blocks_depth_culled, dropped += o.dropped;
    covered_whole |= o.covered_whole, clear_skipped |= o.clear_skipped;
    return *this;
  }
};

// Pass 1's output and pass 2's input for one tile: the winning triangle per pixel and the
// rectangle of pixels whose winner may have changed. Rows [cy0, cy1] of `winner` are valid
// (kNoWinner where no triangle won); cx1 < 0 means pass 1 changed nothing.
// `plane[k]` holds the winner's attribute plane k (ShadeStore::planes) at the pixel center,
// written by pass 1 together with `winner` (Gouraud: plane 0 = I/z; Phong: planes 0..2 =
// n/z; flat: none). Only pixels with a winner are defined: the arrays are never cleared.
// With small triangles pass 2 would otherwise gather ref_x, ref_y and 3 coefficients per
// plane per vector (up to 11 gathers); pass 1 evaluates them from broadcasts instead.
// `depth`: the tile's 1/z, set by pass 1: its slot of TileFrame::depth, or `own_depth`
// when TileFrame::depth_in_scratch.
struct TileScratch {
  static constexpr std::uint32_t kNoWinner = 0xffffffffu;
  alignas(64) std::uint32_t winner[kTileSize * kTileSize];
  alignas(64) float plane[ShadeStore::kPlanes][kTileSize * kTileSize];
  alignas(64) float own_depth[kTileSize * kTileSize];
  float* depth;
  int cx0, cx1, cy0, cy1;
  TileCounts counts;  // pass 1's counts (fragments stays 0)
};

using TileKernel = void (*)(const TileFrame& frame, int tile, TileCounts& counts);
// Pass 1 alone: clears the tile on its first touch this frame (frame.tile_epoch), then
// coverage and depth of the tile's bin into `scratch`. Pass 2 alone: reads `scratch` and
// the tile's depth (both unchanged), writes the caller's color and id views.
using TileRasterFn = void (*)(const TileFrame& frame, int tile, TileScratch& scratch);
using TileShadeFn = void (*)(const TileFrame& frame, int tile, const TileScratch& scratch, TileCounts& counts);

struct TilePasses {
  TileRasterFn rasterize;
  TileShadeFn shade;
};

// rasterize then shade with one scratch == the TileKernel. One build of each per ISA, in
// the kernel table (kernels/kernels.hpp).

}  // namespace facet::pipeline
