// facet: caller-owned framebuffer views. facet never allocates or owns pixels.
#pragma once

#include <cstddef>
#include <cstdint>

#include "facet/status.hpp"

namespace facet {

// How a ColorView stores a pixel (docs/design.md, "Pixel formats and bands"). Every
// renderer writes rgba8; the fast renderer writes the others too when
// RendererSettings::any_pixel_format is set, converting each pixel from its RGBA8 value
// (r, g, b in 0..255) exactly as stated here:
enum class PixelFormat : std::uint8_t {
  rgba8,   // 4 bytes R, G, B, A; A = 255 where a triangle covers the pixel, 0 elsewhere
  bgra8,   // 4 bytes B, G, R, A (the same values as rgba8, R and B swapped)
  // One std::uint16_t in the machine's byte order, R in bits 15..11, G 10..5, B 4..0,
  // coverage dropped: R5 = (31 r + 127) / 255, G6 = (63 g + 127) / 255, B5 = (31 b + 127) / 255
  // in integer division, i.e. round-to-nearest of c * (2^n - 1) / 255 (no ties occur).
  rgb565,
  // rgb565 with a 4x4 ordered (Bayer) dither: with M the Bayer matrix 0..15 at (x & 3,
  // y & 3) of the pixel's frame coordinates, R5 = (31 * 32 r + (2M + 1) * 255) / (255 * 32),
  // i.e. floor(c * (2^n - 1) / 255 + (M + 1/2) / 16), likewise G6 (63) and B5. Deterministic;
  // bands of one frame tile seamlessly because M follows frame, not view, coordinates.
  rgb565_dither,
};

// Bytes one pixel of `format` takes: 4 for rgba8 and bgra8, 2 for the rgb565 formats.
constexpr int bytes_per_pixel(PixelFormat format) {
  return format == PixelFormat::rgb565 || format == PixelFormat::rgb565_dither ? 2 : 4;
}

// Color pixels, row 0 at the top, `format` (rgba8 by default). `pitch_bytes` >=
// bytes_per_pixel(format) * width; no alignment is required of `pixels` or the pitch, but
// the fast renderer draws an rgba8 view in place only when both are multiples of 4 (it
// writes pixels as 32-bit words): any other view needs RendererSettings::any_pixel_format.
struct ColorView {
  std::uint8_t* pixels = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch_bytes = 0;
  PixelFormat format = PixelFormat::rgba8;

  std::uint8_t* row(int y) const { return pixels + y * pitch_bytes; }
};

// Float 1/z per pixel (larger is closer; 0 = nothing drawn), and/or (fast renderer only)
// 16-bit depth: unorm16 = round(65535 * min(1, 1/z)), i.e. (std::uint16_t)(min(1, inv_z) *
// 65535 + 0.5f) in float, linear in 1/z with 65535 at the near plane z = 1 (nothing nearer
// is drawn; min catches a last-bit excess there) and 0 where nothing is drawn. A step is
// 1/65535 of 1/z, z^2 / 65535 in z: depths beyond z = 65535 all read 0 or 1. Either plane
// is optional (null), both may be given; they share width and height.
struct DepthView {
  float* inv_z = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch_floats = 0;
  std::uint16_t* unorm16 = nullptr;
  std::ptrdiff_t pitch_unorm16 = 0;  // in elements

  float* row(int y) const { return inv_z + y * pitch_floats; }
  std::uint16_t* row16(int y) const { return unorm16 + y * pitch_unorm16; }
  bool given() const { return inv_z || unorm16; }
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
// size, a PixelFormat value, pitch >= bytes_per_pixel(format) * width); the depth and id
// views, when given (non-null), have the color view's size and a pitch of at least their
// width. invalid_argument names what is wrong, e.g. "depth view is 16x8, color view is 16x16".
Status check_views(const ColorView& color, const DepthView& depth, const IdView& ids);

// check_views, then what the reference rasterizer and the ray tracer also need: an rgba8
// color view and no 16-bit depth plane (`who` names the renderer in the message).
Status check_rgba8_views(const ColorView& color, const DepthView& depth, const IdView& ids, const char* who);

const char* to_string(PixelFormat format);

}  // namespace facet
