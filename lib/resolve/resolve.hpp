// Resolve: the tile kernel writes color (and ids) as it shades, into the caller's view when
// it is RGBA8 and into the renderer's RGBA8 frame otherwise; what is left at the end of a
// frame, per tile, is the depth (copied or converted out of the renderer's tile-major
// depth buffer) and, for the other pixel formats, the conversion of the RGBA8 frame into
// the caller's view (docs/design.md, "Pixel formats and bands").
#pragma once

#include <cstddef>
#include <cstdint>

#include "facet/framebuffer.hpp"

namespace facet::pipeline {

// What a frame left behind for its resolve.
struct ResolveSource {
  const float* depth;         // tile-major 1/z, tile_size^2 floats per tile
  const std::uint8_t* rgba;   // the RGBA8 frame the kernel wrote (the caller's view or the renderer's)
  std::ptrdiff_t rgba_pitch;  // bytes
  int tile_size, tiles_x;
  int frame_x, frame_y;  // the view's origin in the frame (the dither pattern's phase)
};

// Whether resolve_tile has anything to do for these views.
bool resolve_needed(const ResolveSource& src, const ColorView& color, const DepthView& depth);

// Tile `tile` of the views: float 1/z and 16-bit depth when given, and the color when the
// kernel wrote it elsewhere (src.rgba != color.pixels) converted to color.format.
void resolve_tile(const ResolveSource& src, int tile, const ColorView& color, const DepthView& depth);

// The conversions of one row of n RGBA8 pixels (exposed for the tests); `x0, y`: the frame
// coordinates of the row's first pixel (rgb565_dither only).
void convert_row(const std::uint8_t* rgba, std::uint8_t* out, int n, PixelFormat format, int x0, int y);
void depth16_row(const float* inv_z, std::uint16_t* out, int n);

}  // namespace facet::pipeline
