#include "resolve/resolve.hpp"

#include <algorithm>
#include <cstring>

namespace facet::pipeline {

namespace {

// The rows of tile `tile` that lie in a width x height view.
struct TileRows {
  int ox, oy, w, h;
};

TileRows rows_of(int tile, int tile_size, int tiles_x, int width, int height) {
  const int ox = (tile % tiles_x) * tile_size, oy = (tile / tiles_x) * tile_size;
  return {ox, oy, std::min(tile_size, width - ox), std::min(tile_size, height - oy)};
}

std::uint32_t load32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// RGBA8 bytes loaded little-endian: R in bits 0..7, B in 16..23; swapping them gives BGRA8.
void to_bgra8(const std::uint8_t* rgba, std::uint8_t* out, int n) {
  for (int i = 0; i < n; ++i) {
    const std::uint32_t p = load32(rgba + 4 * i);
    const std::uint32_t q = (p & 0xff00ff00u) | (p >> 16 & 0xffu) | (p & 0xffu) << 16;
    std::memcpy(out + 4 * i, &q, 4);
  }
}

// Round-to-nearest of c * (2^n - 1) / 255 (docs/design.md, "Pixel formats and bands"):
// (c * (2^n - 1) + 127) / 255; 255 is odd, so c * (2^n - 1) / 255 is never a half.
std::uint32_t pack565(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
  return (r * 31 + 127) / 255 << 11 | (g * 63 + 127) / 255 << 5 | (b * 31 + 127) / 255;
}

void to_rgb565(const std::uint8_t* rgba, std::uint8_t* out, int n) {
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* p = rgba + 4 * i;
    const std::uint16_t q = std::uint16_t(pack565(p[0], p[1], p[2]));
    std::memcpy(out + 2 * i, &q, 2);
  }
}

// The 4x4 Bayer matrix (recursive index matrix): thresholds 0..15, each once.
constexpr std::uint8_t kBayer4[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};

// floor(c * (2^n - 1) / 255 + (M + 1/2) / 16) = (32 (2^n - 1) c + (2M + 1) 255) / (32 * 255):
// at most (2^n - 1) + 31/32 for c = 255, so never past the top level; an offset uniform over
// the 16 thresholds keeps the mean of a flat region at c * (2^n - 1) / 255.
void to_rgb565_dither(const std::uint8_t* rgba, std::uint8_t* out, int n, int x0, int y) {
  const std::uint8_t* row = kBayer4[y & 3];
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* p = rgba + 4 * i;
    const std::uint32_t bias = (2 * std::uint32_t(row[(x0 + i) & 3]) + 1) * 255;
    const std::uint32_t r = (32 * 31 * std::uint32_t(p[0]) + bias) / (32 * 255);
    const std::uint32_t g = (32 * 63 * std::uint32_t(p[1]) + bias) / (32 * 255);
    const std::uint32_t b = (32 * 31 * std::uint32_t(p[2]) + bias) / (32 * 255);
    const std::uint16_t q = std::uint16_t(r << 11 | g << 5 | b);
    std::memcpy(out + 2 * i, &q, 2);
  }
}

}  // namespace

void convert_row(const std::uint8_t* rgba, std::uint8_t* out, int n, PixelFormat format, int x0, int y) {
  switch (format) {
    case PixelFormat::rgba8: std::memcpy(out, rgba, 4 * std::size_t(n)); return;
    case PixelFormat::bgra8: to_bgra8(rgba, out, n); return;
    case PixelFormat::rgb565: to_rgb565(rgba, out, n); return;
    case PixelFormat::rgb565_dither: to_rgb565_dither(rgba, out, n, x0, y); return;
  }
}

void depth16_row(const float* inv_z, std::uint16_t* out, int n) {
  // 1/z is in [0, 1] past the near plane z = 1; the clamp catches a last-bit excess of the
  // interpolated 1/z at the plane itself.
  for (int i = 0; i < n; ++i) out[i] = std::uint16_t(std::clamp(inv_z[i], 0.0f, 1.0f) * 65535.0f + 0.5f);
}

bool resolve_needed(const ResolveSource& src, const ColorView& color, const DepthView& depth) {
  return depth.given() || src.rgba != color.pixels;
}

void resolve_tile(const ResolveSource& src, int tile, const ColorView& color, const DepthView& depth) {
  const TileRows t = rows_of(tile, src.tile_size, src.tiles_x, color.width, color.height);
  const float* tile_depth = src.depth + std::size_t(tile) * src.tile_size * src.tile_size;
  for (int j = 0; j < t.h; ++j) {
    const float* d = tile_depth + j * src.tile_size;
    if (depth.inv_z) std::memcpy(depth.row(t.oy + j) + t.ox, d, sizeof(float) * std::size_t(t.w));
    if (depth.unorm16) depth16_row(d, depth.row16(t.oy + j) + t.ox, t.w);
  }
  if (src.rgba == color.pixels) return;
  const int bpp = bytes_per_pixel(color.format);
  for (int j = 0; j < t.h; ++j) {
    const std::uint8_t* in = src.rgba + (t.oy + j) * src.rgba_pitch + 4 * std::ptrdiff_t(t.ox);
    convert_row(in, color.row(t.oy + j) + bpp * std::ptrdiff_t(t.ox), t.w, color.format, src.frame_x + t.ox,
                src.frame_y + t.oy + j);
  }
}

}  // namespace facet::pipeline
