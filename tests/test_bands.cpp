// Bands (docs/design.md, "Pixel formats and bands"): a render of a sub-rectangle of a frame
// (FrameRegion) gives, bit for bit, the same rows and columns of a render of the whole
// frame: color in every pixel format, float and 16-bit depth, ids; for bands of any height
// (tile multiples or not) stitched over the frame, tiles at odd rows, every mode, every ISA
// this CPU has, threads 1 and 2, and with a renderer only as large as the band. Bad bands
// are refused with nothing written.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::kSanitized;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
constexpr PixelFormat kFormats[] = {PixelFormat::rgba8, PixelFormat::bgra8, PixelFormat::rgb565,
                                    PixelFormat::rgb565_dither};
// Not a multiple of the tile size either way, so that the last band and tile column are partial.
constexpr int kFrameW = 300, kFrameH = 250;
constexpr std::uint8_t kSentinel = 0xcd;

const char* mode_name(Shading s) { return s == Shading::flat ? "flat" : s == Shading::gouraud ? "gouraud" : "phong"; }

std::vector<Isa> isas_here() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_supported(isa)) out.push_back(isa);
  return out;
}

std::unique_ptr<Renderer> make_renderer(int w, int h, Isa isa, int threads, bool any_format) {
  RendererSettings s;
  s.max_width = w;
  s.max_height = h;
  s.threads = threads;
  s.isa = isa;
  s.any_pixel_format = any_format;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(s, r);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return r;
}

// One picture's planes in one format, each row padded by 3 sentinel bytes or elements.
struct Planes {
  int width = 0, height = 0;
  PixelFormat format = PixelFormat::rgba8;
  std::ptrdiff_t pitch = 0;
  std::vector<std::uint8_t> color;
  std::vector<float> depth;
  std::vector<std::uint16_t> depth16;
  std::vector<std::uint32_t> ids;

  Planes(int w, int h, PixelFormat f)
      : width(w),
        height(h),
        format(f),
        pitch(std::ptrdiff_t(w) * bytes_per_pixel(f) + 4),
        color(std::size_t(pitch) * h, kSentinel),
        depth(std::size_t(w + 3) * h, -1.0f),
        depth16(std::size_t(w + 3) * h, 0xcdcd),
        ids(std::size_t(w + 3) * h, 0xcdcdcdcdu) {}
  ColorView color_view() { return {color.data(), width, height, pitch, format}; }
  DepthView depth_view() { return {depth.data(), width, height, width + 3, depth16.data(), width + 3}; }
  IdView id_view() { return {ids.data(), width, height, width + 3}; }
};

Status render_into(Renderer& r, const Scene& scene, Shading mode, Planes& p, const FrameRegion* band,
                   FrameStats* stats = nullptr) {
  return r.render(scene, mode, p.color_view(), p.depth_view(), p.id_view(), stats, band);
}

// Rows of `band` (at (x, y) in the frame) against the whole frame's, bytes and bits; the
// padding of every row untouched. Returns how many pixels differ; `first` names one.
std::size_t differing(const Planes& whole, const Planes& band, int x, int y, std::string& first) {
  const int bpp = bytes_per_pixel(band.format);
  std::size_t n = 0;
  for (int j = 0; j < band.height; ++j) {
    const std::uint8_t* b = band.color.data() + std::ptrdiff_t(j) * band.pitch;
    const std::uint8_t* w = whole.color.data() + std::ptrdiff_t(y + j) * whole.pitch + std::ptrdiff_t(x) * bpp;
    const std::size_t bi = std::size_t(j) * std::size_t(band.width + 3);
    const std::size_t wi = std::size_t(y + j) * std::size_t(whole.width + 3) + std::size_t(x);
    for (int i = 0; i < band.width; ++i) {
      const bool same = std::memcmp(b + i * bpp, w + i * bpp, std::size_t(bpp)) == 0 &&
                        std::memcmp(&band.depth[bi + i], &whole.depth[wi + i], sizeof(float)) == 0 &&
                        band.depth16[bi + i] == whole.depth16[wi + i] && band.ids[bi + i] == whole.ids[wi + i];
      if (!same && n == 0) {
        char text[160];
        std::snprintf(text, sizeof text, "first at (%d, %d): 1/z %.9g against %.9g, id %u against %u", x + i, y + j,
                      double(band.depth[bi + i]), double(whole.depth[wi + i]), band.ids[bi + i], whole.ids[wi + i]);
        first = text;
      }
      n += same ? 0 : 1;
    }
    for (int k = 0; k < 4; ++k) n += b[band.width * bpp + k] == kSentinel ? 0 : 1;
    n += band.ids[bi + band.width] == 0xcdcdcdcdu ? 0 : 1;
  }
  return n;
}

// The whole frame drawn as bands of `rows` rows, each checked against `whole`.
void check_stitched(Renderer& r, const Scene& scene, Shading mode, const Planes& whole, int rows) {
  for (int y = 0; y < kFrameH; y += rows) {
    const int h = std::min(rows, kFrameH - y);
    Planes band(kFrameW, h, whole.format);
    const FrameRegion region{kFrameW, kFrameH, 0, y};
    const Status st = render_into(r, scene, mode, band, &region);
    REQUIRE_MESSAGE(st.ok(), describe(st));
    std::string first;
    const std::size_t bad = differing(whole, band, 0, y, first);
    CHECK_MESSAGE(bad == 0, bad, " pixels of the band at row ", y, " (", rows, " rows) differ from the whole frame, ",
                  first);
  }
}

}  // namespace

TEST_CASE("stitched bands give the whole frame's pixels, every mode and ISA, threads 1 and 2") {
  const std::vector<int> heights = kSanitized ? std::vector<int>{7, 100} : std::vector<int>{1, 7, 64, 100, kFrameH};
  int threads = 1;
  for (Isa isa : isas_here()) {
    for (const char* name : {"spheres", "close-light"}) {
      const Scene& scene = test::builtin_scene(name, 15);
      for (Shading mode : kModes) {
        const std::string isa_s = to_string(isa);
        CAPTURE(isa_s);
        const std::string name_s = name;
        CAPTURE(name_s);
        const std::string mode_s = mode_name(mode);
        CAPTURE(mode_s);
        auto full = make_renderer(kFrameW, kFrameH, isa, 2, false);
        Planes whole(kFrameW, kFrameH, PixelFormat::rgba8);
        REQUIRE(render_into(*full, scene, mode, whole, nullptr).ok());
        // A renderer as large as the tallest band only, threads alternating.
        auto banded = make_renderer(kFrameW, 100, isa, threads, false);
        threads = 3 - threads;
        for (int rows : heights) {
          if (rows == 1 && std::string(name) != "spheres") continue;  // 250 frames a cell: one scene
          CAPTURE(rows);
          if (rows > 100) {
            check_stitched(*full, scene, mode, whole, rows);
          } else {
            check_stitched(*banded, scene, mode, whole, rows);
          }
        }
      }
    }
  }
}

TEST_CASE("sub-rectangles at odd rows, every pixel format and depth plane") {
  struct Rect {
    int x, y, w, h;
  };
  // A tile at an odd row, a rectangle of odd size reaching the frame's right edge, one
  // pixel, and one column of tiles the height of the frame.
  const Rect rects[] = {{64, 37, 64, 64}, {192, 101, 108, 33}, {128, 249, 1, 1}, {256, 0, 44, kFrameH}};
  const Scene& scene = test::builtin_scene("shading", 15);
  for (Isa isa : isas_here()) {
    if (kSanitized && isa != isas_here().back()) continue;
    auto full = make_renderer(kFrameW, kFrameH, isa, 2, true);
    auto small = make_renderer(128, kFrameH, isa, 1, true);
    for (PixelFormat format : kFormats) {
      for (Shading mode : kModes) {
        const std::string isa_s = to_string(isa);
        CAPTURE(isa_s);
        const std::string format_s = to_string(format);
        CAPTURE(format_s);
        const std::string mode_s = mode_name(mode);
        CAPTURE(mode_s);
        Planes whole(kFrameW, kFrameH, format);
        REQUIRE(render_into(*full, scene, mode, whole, nullptr).ok());
        for (const Rect& q : rects) {
          CAPTURE(q.x);
          CAPTURE(q.y);
          Planes band(q.w, q.h, format);
          const FrameRegion region{kFrameW, kFrameH, q.x, q.y};
          FrameStats stats;
          const Status st = render_into(*small, scene, mode, band, &region, &stats);
          REQUIRE_MESSAGE(st.ok(), describe(st));
          std::string first;
          const std::size_t bad = differing(whole, band, q.x, q.y, first);
          CHECK_MESSAGE(bad == 0, bad, " pixels differ, ", first);
        }
      }
    }
  }
}

TEST_CASE("a band culls what lies outside it, off screen") {
  const Scene& scene = test::builtin_scene("spheres", 15);
  auto r = make_renderer(kFrameW, kFrameH, Isa::automatic, 1, false);
  Planes whole(kFrameW, kFrameH, PixelFormat::rgba8);
  FrameStats all, top;
  REQUIRE(render_into(*r, scene, Shading::phong, whole, nullptr, &all).ok());
  Planes band(kFrameW, 7, PixelFormat::rgba8);
  const FrameRegion region{kFrameW, kFrameH, 0, 0};
  REQUIRE(render_into(*r, scene, Shading::phong, band, &region, &top).ok());
  CHECK(top.triangles_in == all.triangles_in);
  CHECK(top.triangles_binned < all.triangles_binned / 4);
  CHECK(top.triangles_culled == all.triangles_culled + (all.triangles_binned - top.triangles_binned));
  CHECK(top.culled_off_screen - all.culled_off_screen == top.triangles_culled - all.triangles_culled);
}

TEST_CASE("bad bands are refused with a reason, and nothing is written") {
  auto r = make_renderer(128, 64, Isa::automatic, 1, false);
  const Scene& scene = test::builtin_scene("spheres", 15);
  struct Case {
    FrameRegion band;
    int w, h;
    StatusCode code;
    const char* says;
  };
  const Case cases[] = {
      {{300, 250, 0, 200}, 128, 64, StatusCode::invalid_argument, "outside the frame"},
      {{300, 250, 256, 0}, 64, 64, StatusCode::invalid_argument, "outside the frame"},
      {{300, 250, 0, -1}, 64, 64, StatusCode::invalid_argument, "outside the frame"},
      {{300, 250, 32, 0}, 64, 64, StatusCode::invalid_argument, "multiple of kBandColumnStep"},
      {{0, 250, 0, 0}, 64, 64, StatusCode::invalid_argument, "frame 0x250"},
      {{9000, 250, 0, 0}, 64, 64, StatusCode::invalid_argument, "must be in [1, 8192]"},
      {{300, 250, 0, 0}, 300, 64, StatusCode::capacity_exceeded, "exceeds the renderer's capacity"},
      {{300, 250, 0, 0}, 128, 65, StatusCode::capacity_exceeded, "exceeds the renderer's capacity"},
  };
  for (const Case& c : cases) {
    Planes p(c.w, c.h, PixelFormat::rgba8);
    const Status st = render_into(*r, scene, Shading::phong, p, &c.band);
    CAPTURE(st.message);
    CHECK(st.code == c.code);
    CHECK(std::string(st.message).find(c.says) != std::string::npos);
    CHECK(std::all_of(p.color.begin(), p.color.end(), [](std::uint8_t b) { return b == kSentinel; }));
  }
  Planes empty(64, 64, PixelFormat::rgba8);
  ColorView none = empty.color_view();
  none.height = 0;
  const FrameRegion band{300, 250, 0, 0};
  CHECK(r->render(scene, Shading::phong, none, {}, {}, nullptr, &band).code == StatusCode::invalid_argument);
}
