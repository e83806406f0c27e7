// The fast renderer's pixel formats and 16-bit depth (docs/design.md, "Pixel formats and
// bands"): every format's output is the RGBA8 output of the same frame converted by the
// formula stated in facet/framebuffer.hpp, pixel by pixel, for odd widths, pitches wider
// than the row and frames flushed in parts; bytes past each row are never written.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "resolve/resolve.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
constexpr PixelFormat kFormats[] = {PixelFormat::rgba8, PixelFormat::bgra8, PixelFormat::rgb565,
                                    PixelFormat::rgb565_dither};
constexpr std::uint8_t kSentinel = 0xcd;

// The 4x4 Bayer matrix of facet/framebuffer.hpp, indexed [y & 3][x & 3].
constexpr int kBayer[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};

// Whether q is the round-to-nearest of c * top / 255: |255 q - top c| <= 255 / 2.
bool nearest(int q, int c, int top) { return 2 * std::abs(255 * q - top * c) <= 255; }
// Whether q = floor(c * top / 255 + (m + 1/2) / 16), times 32 * 255 throughout.
bool dithered(int q, int c, int top, int m) {
  const int v = 32 * top * c + (2 * m + 1) * 255;
  return 32 * 255 * q <= v && v < 32 * 255 * (q + 1);
}

// Why pixel (x, y) in `format` (bytes `p`) is not the conversion of RGBA8 `s`, or "".
std::string mismatch(PixelFormat format, const std::uint8_t* p, const std::uint8_t* s, int x, int y) {
  switch (format) {
    case PixelFormat::rgba8:
      if (std::memcmp(p, s, 4) == 0) return "";
      break;
    case PixelFormat::bgra8:
      if (p[0] == s[2] && p[1] == s[1] && p[2] == s[0] && p[3] == s[3]) return "";
      break;
    case PixelFormat::rgb565:
    case PixelFormat::rgb565_dither: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      const int r = v >> 11, g = v >> 5 & 63, b = v & 31;
      const int m = kBayer[y & 3][x & 3];
      const bool ok = format == PixelFormat::rgb565
                          ? nearest(r, s[0], 31) && nearest(g, s[1], 63) && nearest(b, s[2], 31)
                          : dithered(r, s[0], 31, m) && dithered(g, s[1], 63, m) && dithered(b, s[2], 31, m);
      if (ok) return "";
      return "565 value " + std::to_string(r) + "," + std::to_string(g) + "," + std::to_string(b) + " for RGBA " +
             std::to_string(s[0]) + "," + std::to_string(s[1]) + "," + std::to_string(s[2]) + " at (" +
             std::to_string(x) + ", " + std::to_string(y) + ")";
    }
  }
  return std::string(to_string(format)) + " pixel differs from RGBA8 at (" + std::to_string(x) + ", " +
         std::to_string(y) + ")";
}

std::unique_ptr<Renderer> make_renderer(int w, int h, std::size_t budget, int threads = 2) {
  RendererSettings s;
  s.max_width = w;
  s.max_height = h;
  s.threads = threads;
  s.bin_budget_bytes = budget;
  s.any_pixel_format = true;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(s, r);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return r;
}

// One frame in `format` with a pitch `extra` bytes wider than the row, and 16-bit depth
// with a pitch 3 elements wider, checked against `rgba` (same scene, mode and size).
void check_format(Renderer& r, const Scene& scene, Shading mode, const FrameBuffers& rgba, PixelFormat format,
                  std::ptrdiff_t extra, bool expect_flushes) {
  const int w = rgba.width, h = rgba.height, bpp = bytes_per_pixel(format);
  const std::ptrdiff_t pitch = bpp * std::ptrdiff_t(w) + extra, pitch16 = w + 3;
  std::vector<std::uint8_t> pixels(std::size_t(pitch) * h, kSentinel);
  std::vector<std::uint16_t> depth16(std::size_t(pitch16) * h, 0xcdcd);
  const ColorView color{pixels.data(), w, h, pitch, format};
  const DepthView depth{nullptr, w, h, 0, depth16.data(), pitch16};
  FrameStats stats;
  const Status st = r.render(scene, mode, color, depth, {}, &stats);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  if (expect_flushes) CHECK(stats.flushes > 0);
  int bad = 0, bad_depth = 0, padding = 0;
  std::string first;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = pixels.data() + y * pitch;
    for (int x = 0; x < w; ++x) {
      const std::string why = mismatch(format, row + bpp * x, &rgba.color[(std::size_t(y) * w + x) * 4], x, y);
      if (!why.empty() && bad++ == 0) first = why;
      const float inv_z = rgba.depth_at(x, y);
      const int expected = int(std::min(1.0f, inv_z) * 65535.0f + 0.5f);
      if (depth16[std::size_t(y) * pitch16 + x] != expected) ++bad_depth;
    }
    for (std::ptrdiff_t i = bpp * std::ptrdiff_t(w); i < pitch; ++i) padding += row[i] != kSentinel;
    for (std::ptrdiff_t i = w; i < pitch16; ++i) padding += depth16[std::size_t(y) * pitch16 + i] != 0xcdcd;
  }
  CHECK_MESSAGE(bad == 0, bad, " pixels differ; first: ", first);
  CHECK_MESSAGE(bad_depth == 0, bad_depth, " 16-bit depths differ from round(65535 * 1/z)");
  CHECK_MESSAGE(padding == 0, padding, " bytes past the rows written");
}

}  // namespace

TEST_CASE("every pixel format is the RGBA8 frame converted by its stated formula") {
  struct Size {
    int w, h;
    std::size_t budget;
    bool flushes;
  };
  // Odd sizes (partial tiles on both edges), and a frame flushed in parts by a small budget.
  const Size sizes[] = {{97, 61, RendererSettings{}.bin_budget_bytes, false}, {203, 150, std::size_t(96) << 10, true}};
  for (const Size& z : sizes)
    for (std::string_view scene_name : facet::test::kFastPathScenes)
      for (Shading mode : kModes) {
        const Scene& scene = facet::test::builtin_scene(scene_name, z.flushes ? 150 : 15);
        // One thread where flushes are checked: how many a frame takes depends on which
        // worker ran which chunk (the pixels do not).
        auto r = make_renderer(z.w, z.h, z.budget, z.flushes ? 1 : 2);
        FrameBuffers rgba(z.w, z.h);
        REQUIRE(r->render(scene, mode, rgba.color_view(), rgba.depth_view()).ok());
        for (PixelFormat format : kFormats)
          for (std::ptrdiff_t extra : {std::ptrdiff_t(0), std::ptrdiff_t(7)}) {
            CAPTURE(scene_name);
            CAPTURE(facet::test::name(mode));
            CAPTURE(std::string(to_string(format)));
            CAPTURE(z.w);
            CAPTURE(extra);
            // close-light culls most of its triangles (its spheres are mostly off screen):
            // its frames fit the small budget whole.
            check_format(*r, scene, mode, rgba, format, extra, z.flushes && scene_name != "close-light");
          }
      }
}

TEST_CASE("the conversions are exact for every channel value") {
  // A row of 256 pixels r = g = b = i: each value once at each Bayer column.
  std::vector<std::uint8_t> rgba(256 * 4);
  for (int i = 0; i < 256; ++i) {
    rgba[4 * i] = std::uint8_t(i);
    rgba[4 * i + 1] = std::uint8_t(255 - i);
    rgba[4 * i + 2] = std::uint8_t(i ^ 0x5a);
    rgba[4 * i + 3] = i % 2 ? 255 : 0;
  }
  for (PixelFormat format : kFormats)
    for (int y = 0; y < 4; ++y)
      for (int x0 : {0, 1, 3}) {
        std::vector<std::uint8_t> out(256 * 4, kSentinel);
        pipeline::convert_row(rgba.data(), out.data(), 256, format, x0, y);
        int bad = 0;
        std::string first;
        for (int i = 0; i < 256; ++i) {
          const std::string why =
              mismatch(format, out.data() + bytes_per_pixel(format) * i, &rgba[4 * std::size_t(i)], x0 + i, y);
          if (!why.empty() && bad++ == 0) first = why;
        }
        CAPTURE(std::string(to_string(format)));
        CHECK_MESSAGE(bad == 0, first);
      }
  // The ends of the scale map to the ends of each channel, dithered or not.
  const std::uint8_t white[4] = {255, 255, 255, 255}, black[4] = {0, 0, 0, 255};
  for (PixelFormat format : {PixelFormat::rgb565, PixelFormat::rgb565_dither})
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y) {
        std::uint16_t w = 0, b = 1;
        pipeline::convert_row(white, reinterpret_cast<std::uint8_t*>(&w), 1, format, x, y);
        pipeline::convert_row(black, reinterpret_cast<std::uint8_t*>(&b), 1, format, x, y);
        CHECK(w == 0xffff);
        CHECK(b == 0);
      }
  // A flat mid-grey dithered over a 4x4 block averages to its exact level, 128 * 31 / 255.
  int sum = 0;
  const std::uint8_t grey[4] = {128, 128, 128, 255};
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) {
      std::uint16_t v = 0;
      pipeline::convert_row(grey, reinterpret_cast<std::uint8_t*>(&v), 1, PixelFormat::rgb565_dither, x, y);
      sum += v >> 11;
    }
  CHECK(std::abs(sum / 16.0 - 128 * 31 / 255.0) <= 1.0 / 32);
  // 16-bit depth: 65535 at the near plane, 0 for nothing drawn, clamped past the plane.
  const float inv_z[5] = {0.0f, 1.0f, 1.0000001f, 0.5f, 1.0f / 65535.0f};
  std::uint16_t d[5];
  pipeline::depth16_row(inv_z, d, 5);
  CHECK(d[0] == 0);
  CHECK(d[1] == 65535);
  CHECK(d[2] == 65535);
  CHECK(d[3] == 32768);
  CHECK(d[4] == 1);
}

TEST_CASE("pixel formats: bad views and settings are errors that name the problem") {
  auto r = make_renderer(64, 32, RendererSettings{}.bin_budget_bytes, 1);
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  std::vector<std::uint8_t> pixels(64 * 32 * 4);
  // A pitch enough for rgb565 but not for 4-byte pixels.
  Status st = r->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 128, PixelFormat::bgra8});
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("bgra8") != std::string::npos);
  CHECK(r->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 128, PixelFormat::rgb565}).ok());
  st = r->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 127, PixelFormat::rgb565});
  CHECK(st.code == StatusCode::invalid_argument);
  st = r->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 256, PixelFormat(9)});
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("PixelFormat") != std::string::npos);
  std::vector<std::uint16_t> d16(64 * 32);
  st = r->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 256},
                 DepthView{nullptr, 64, 32, 0, d16.data(), 63});
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("16-bit depth") != std::string::npos);

  // Without any_pixel_format, only rgba8 (and 16-bit depth, which needs no frame).
  RendererSettings s;
  s.max_width = 64;
  s.max_height = 32;
  s.threads = 1;
  std::unique_ptr<Renderer> plain;
  REQUIRE(Renderer::create(s, plain).ok());
  st = plain->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 128, PixelFormat::rgb565});
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("any_pixel_format") != std::string::npos);
  // rgba8 rows that are not 4-byte words (the tile stage stores 32-bit pixels): refused
  // without any_pixel_format, drawn through the renderer's frame with it, same pixels.
  std::vector<std::uint8_t> aligned(64 * 32 * 4), odd(64 * 32 * 4 + 32 * 3 + 1, 0);
  for (const std::ptrdiff_t offset : {0, 1})
    for (const std::ptrdiff_t pitch : {256 + 3, 256}) {
      if (offset == 0 && pitch == 256) continue;
      CAPTURE(offset);
      CAPTURE(pitch);
      const ColorView view{odd.data() + offset, 64, 32, pitch};
      st = plain->render(scene, Shading::phong, view);
      CHECK(st.code == StatusCode::invalid_argument);
      CHECK(st.message.find("multiples of 4") != std::string::npos);
      REQUIRE(r->render(scene, Shading::phong, view).ok());
      REQUIRE(plain->render(scene, Shading::phong, ColorView{aligned.data(), 64, 32, 256}).ok());
      int differ = 0;
      for (int y = 0; y < 32; ++y) differ += std::memcmp(view.row(y), aligned.data() + 256 * y, 256) != 0;
      CHECK(differ == 0);
    }
  CHECK(plain
            ->render(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 256},
                     DepthView{nullptr, 64, 32, 0, d16.data(), 64})
            .ok());

  // The references write rgba8 and float depth only, and say so.
  st = render_reference(scene, Shading::flat, ColorView{pixels.data(), 64, 32, 128, PixelFormat::rgb565});
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find("reference renderer") != std::string::npos);

  // The RGBA8 frame costs exactly 4 bytes a pixel of the capacity.
  std::size_t with = 0, without = 0;
  s.max_width = 1920;
  s.max_height = 1080;
  REQUIRE(Renderer::memory_required(s, without).ok());
  s.any_pixel_format = true;
  REQUIRE(Renderer::memory_required(s, with).ok());
  CHECK(with - without == std::size_t(4) * 1920 * 1080);
}
