// facet: caller-owned framebuffer views. facet never allocates or owns pixels.
#pragma once

#include <cstddef>
#include <cstdint>

#include "facet/status.hpp"

namespace facet {

// RGBA8 pixels, row 0 at the top. `pitch_bytes` >= 4 * width. Alpha is 255 where a
// triangle covers the pixel and 0 where the background shows.
struct ColorView {
  std::uint8_t* pixels = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch_bytes = 0;

  std::uint8_t* row(int y) const { return pixels + y * pitch_bytes; }
};

// Float 1/z per pixel (larger is closer; 0 = nothing drawn). Optional wherever taken.
struct DepthView {
  float* inv_z = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch_floats = 0;

  float* row(int y) const { return inv_z + y * pitch_floats; }
};

// Per-pixel instance index + 1 of the visible surface, 0 for background. Optional; the
// references fill it so that `compare` can find object boundaries (docs/design.md
// section 5).
struct IdView {
  std::uint32_t* ids = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch = 0;  // in elements

  std::uint32_t* row(int y) const { return ids + y * pitch; }
};

// Checks a set of views as every renderer takes them: the color view fits (pixels, positive
// size, pitch >= 4 * width); the depth and id views, when given (non-null), have the color
// view's size and a pitch of at least their width. invalid_argument names what is wrong,
// e.g. "depth view is 16x8, color view is 16x16".
Status check_views(const ColorView& color, const DepthView& depth, const IdView& ids);

}  // namespace facet
