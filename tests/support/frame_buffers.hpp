// Caller-owned color, depth and id planes of one frame, with the views facet takes and a
// bit-exact comparison (memcmp, so 1/z must agree to the last bit, -0 and NaN included).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "facet/compare.hpp"
#include "facet/framebuffer.hpp"

namespace facet::test {

struct FrameBuffers {
  int width = 0, height = 0;
  std::vector<std::uint8_t> color;  // RGBA8, tightly packed
  std::vector<float> depth;
  std::vector<std::uint32_t> ids;

  FrameBuffers() = default;
  FrameBuffers(int w, int h)
      : width(w), height(h), color(std::size_t(w) * h * 4), depth(std::size_t(w) * h),
        ids(std::size_t(w) * h) {}

  ColorView color_view() { return {color.data(), width, height, std::ptrdiff_t(width) * 4}; }
  DepthView depth_view() { return {depth.data(), width, height, width}; }
  IdView id_view() { return {ids.data(), width, height, width}; }

  // For compare_images: coverage from alpha (0 = background), no id plane.
  ImageView image() const { return {color.data(), width, height, std::ptrdiff_t(width) * 4}; }

  // One pixel: RGBA, whether a triangle covers it (alpha 255), its 1/z and id.
  std::array<int, 4> pixel(int x, int y) const {
    const std::uint8_t* p = &color[(std::size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  Color8 rgb(int x, int y) const {
    const std::uint8_t* p = &color[(std::size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2]};
  }
  int alpha(int x, int y) const { return color[(std::size_t(y) * width + x) * 4 + 3]; }
  bool covered(int x, int y) const { return alpha(x, y) == 255; }
  float depth_at(int x, int y) const { return depth[std::size_t(y) * width + x]; }
  std::uint32_t id_at(int x, int y) const { return ids[std::size_t(y) * width + x]; }

  void fill(std::uint8_t color_byte, float inv_z, std::uint32_t id) {
    std::memset(color.data(), color_byte, color.size());
    for (float& d : depth) d = inv_z;
    for (std::uint32_t& i : ids) i = id;
  }

  bool identical(const FrameBuffers& o) const {
    return width == o.width && height == o.height &&
           std::memcmp(color.data(), o.color.data(), color.size()) == 0 &&
           std::memcmp(depth.data(), o.depth.data(), depth.size() * sizeof(float)) == 0 &&
           std::memcmp(ids.data(), o.ids.data(), ids.size() * sizeof(std::uint32_t)) == 0;
  }

  // Pixels whose color, depth bits or id differ (for a readable failure message).
  std::size_t differing_pixels(const FrameBuffers& o) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const bool same = std::memcmp(&color[i * 4], &o.color[i * 4], 4) == 0 &&
                        std::memcmp(&depth[i], &o.depth[i], sizeof(float)) == 0 && ids[i] == o.ids[i];
      n += same ? 0 : 1;
    }
    return n;
  }
};

}  // namespace facet::test
