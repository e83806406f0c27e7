// Tile stage: one call per (tile, pass) rasterizes the tile's bin in submission order.
//   pass 1: per triangle, coverage (32-bit edge steps) and the strict 1/z test against
//           the tile's depth; the winner's triangle index goes to a tile visibility buffer;
//   pass 2: every pixel whose winner changed is shaded exactly once (shade data gathered
//           by index), packed to RGBA8 and written to the caller's view (resolve).
// Kernels are templates over the lane layout, instantiated per ISA in their own files.
#pragma once

#include <cstdint>

#include "binning/tile_bins.hpp"
#include "facet/renderer.hpp"
#include "facet/shading.hpp"
#include "geometry/triangle_setup.hpp"
#include "tile/illumination.hpp"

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
  int width, height, tiles_x;
  Shading shading;
  const simd::LightSet* lights;
  std::uint32_t background;   // RGBA8, alpha 0
};

struct TileCounts {
  std::uint64_t fragments = 0;
};

using TileKernel = void (*)(const TileFrame& frame, int tile, TileCounts& counts);

// The kernel built for `isa` (scalar, sse4_2, avx2, avx512; the caller checks support).
TileKernel tile_kernel(Isa isa);

TileKernel tile_kernel_scalar();
TileKernel tile_kernel_sse4_2();
TileKernel tile_kernel_avx2();
TileKernel tile_kernel_avx512();

}  // namespace facet::pipeline
