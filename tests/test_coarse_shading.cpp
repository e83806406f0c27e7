// The coarse shading level (ShadingRate::coarse, kQualityCoarse; docs/design.md section 2,
// "Coarse shading"), against the fastest level, whose arithmetic it shares, on every ISA
// this CPU has: coverage, depth and ids are the same; a sample pixel (every 4th column
// and row of a tile, and the tile's last ones) is fastest's bit for bit; a pixel whose
// samples are not all on its own instance is lit on its own, so it is fastest's too; a
// pixel whose two samples' illuminations lie more than kCoarseSpread apart likewise; and
// the rest, the blends, stay within a bound. Tiles are 64 pixels; the frame's last tiles
// are partial, with their own last column and row.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <memory>
#include <vector>

#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

constexpr int kTile = 64;
// The level's spread, as a test that reads colors sees it (tile_kernel_impl.hpp).
constexpr double kSpread = 8.0 / 255.0;

FrameBuffers draw(const Scene& scene, Shading mode, int width, int height, ShadingQuality quality, Isa isa) {
  RendererSettings s;
  s.max_width = width;
  s.max_height = height;
  s.threads = 2;
  s.isa = isa;
  s.quality = quality;
  std::unique_ptr<Renderer> r;
  const Status created = Renderer::create(s, r);
  REQUIRE_MESSAGE(created.ok(), facet::test::describe(created));
  FrameBuffers fb(width, height);
  fb.fill(0x5A, -7.0f, 0xDEADBEEF);
  const Status st = r->render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
  REQUIRE_MESSAGE(st.ok(), facet::test::describe(st));
  return fb;
}

bool same_color(const FrameBuffers& a, const FrameBuffers& b, int x, int y) { return a.pixel(x, y) == b.pixel(x, y); }

// The sample columns (or rows) a pixel at frame coordinate v reads, in a frame `size`
// pixels long: its own, or the two beside it in its tile (every 4th, and the tile's last).
void samples_of(int v, int size, int out[2], int& n) {
  const int t0 = v / kTile * kTile, last = std::min(t0 + kTile, size) - 1;
  n = 0;
  if ((v - t0) % 4 == 0 || v == last) {
    out[n++] = v;
  } else {
    const int left = t0 + (v - t0) / 4 * 4;
    out[n++] = left, out[n++] = std::min(left + 4, last);
  }
}

struct Findings {
  long samples = 0, foreign = 0, steep = 0, means = 0;
  double sum_sq = 0;
  int worst = 0;
  long off_by_8 = 0;  // channels
};

// The rules above, pixel by pixel.
Findings check_frame(const FrameBuffers& fastest, const FrameBuffers& coarse) {
  Findings k;
  const int w = fastest.width, h = fastest.height;
  CHECK(std::memcmp(fastest.depth.data(), coarse.depth.data(), fastest.depth.size() * sizeof(float)) == 0);
  CHECK(fastest.ids == coarse.ids);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      CHECK(fastest.alpha(x, y) == coarse.alpha(x, y));
      if (!fastest.covered(x, y)) {
        CHECK(same_color(fastest, coarse, x, y));
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(fastest.pixel(x, y)[c] - coarse.pixel(x, y)[c]);
        k.sum_sq += double(d) * d;
        k.worst = std::max(k.worst, d);
        k.off_by_8 += d > 8;
      }
      int xs[2], ys[2], nx = 0, ny = 0;
      samples_of(x, w, xs, nx);
      samples_of(y, h, ys, ny);
      if (nx * ny == 1) {
        ++k.samples;
        if (!same_color(fastest, coarse, x, y)) FAIL_CHECK("sample pixel (", x, ", ", y, ") is not fastest's");
        continue;
      }
      const std::uint32_t id = fastest.id_at(x, y);
      bool foreign = false;
      for (int a = 0; a < nx; ++a)
        for (int b = 0; b < ny; ++b)
          foreign = foreign || !fastest.covered(xs[a], ys[b]) || fastest.id_at(xs[a], ys[b]) != id;
      if (foreign) {
        ++k.foreign;
        if (!same_color(fastest, coarse, x, y))
          FAIL_CHECK("pixel (", x, ", ", y, ") has a sample off its instance but took the blend");
        continue;
      }
      // Two samples along one axis (the pixel's other coordinate on a sample): a channel's
      // colors round m I to the nearest level for a material value m <= 255, so colors more
      // than 255 spread + 1 apart, neither clamped at 255, mean illuminations more than the
      // spread apart.
      if (nx * ny == 2) {
        const int x0 = xs[0], y0 = ys[0], x1 = nx == 2 ? xs[1] : xs[0], y1 = ny == 2 ? ys[1] : ys[0];
        bool steep = false;
        for (int c = 0; c < 3; ++c) {
          const int a = fastest.pixel(x0, y0)[c], b = fastest.pixel(x1, y1)[c];
          if (a < 255 && b < 255 && std::abs(a - b) > 255.0 * kSpread + 1.0) steep = true;
        }
        if (steep) {
          ++k.steep;
          if (!same_color(fastest, coarse, x, y))
            FAIL_CHECK("pixel (", x, ", ", y, ") took the blend of samples further apart than the spread");
          continue;
        }
      }
      ++k.means;
    }
  return k;
}

std::vector<Isa> isas_here() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_built(isa) && isa_supported(isa)) out.push_back(isa);
  return out;
}

}  // namespace

TEST_CASE("coarse shading: fastest's samples, fastest's pixels off an instance or across steep light, bounded means") {
  struct Case {
    const char* scene;
    int divs, width, height;
    Shading mode;
  };
  std::vector<Case> cases = {{"spheres", 15, 600, 600, Shading::phong},
                             {"spheres", 60, 200, 150, Shading::phong},  // partial tiles at the right and bottom
                             {"spheres", 15, 300, 300, Shading::curved},
                             {"close-light", 15, 256, 256, Shading::phong},
                             {"shading", 15, 600, 600, Shading::phong}};  // creases inside an instance
  if (facet::test::kSanitized) cases.resize(2);
  for (Isa isa : isas_here()) {
    if (facet::test::kSanitized && isa != Isa::automatic && isa != isas_here().back()) continue;
    for (const Case& c : cases) {
      INFO(c.scene, " divs ", c.divs, " ", c.width, "x", c.height, " ", name(c.mode), " isa ", name(isa));
      const Scene& scene = facet::test::builtin_scene(c.scene, c.divs);
      const FrameBuffers fastest = draw(scene, c.mode, c.width, c.height, kQualityFastest, isa);
      const FrameBuffers coarse = draw(scene, c.mode, c.width, c.height, kQualityCoarse, isa);
      const Findings k = check_frame(fastest, coarse);
      // Every rule was exercised, and most pixels took the blend (the level does something).
      CHECK(k.samples > 500);
      CHECK(k.foreign > 50);
      CHECK(k.means > 2 * k.samples);
      // The blends' error against fastest, over the covered pixels' channels.
      // No bound holds on the largest error: a feature narrower than the samples' spacing
      // (a thin highlight, a sliver of another part of the same instance) can lie between
      // two samples that agree. It stays rare: under 0.1% of the channels are off by more
      // than 8 levels.
      const double channels = 3.0 * double(k.samples + k.foreign + k.steep + k.means);
      const double rmse = std::sqrt(k.sum_sq / channels);
      CHECK(rmse < 0.25);
      CHECK(double(k.off_by_8) < 1e-3 * channels);
      if (std::string_view(c.scene) == "spheres" && c.divs == 15 && c.mode == Shading::phong) CHECK(k.steep > 20);
      MESSAGE("samples ", k.samples, ", off instance ", k.foreign, ", steep ", k.steep, ", means ", k.means,
              ", rmse ", rmse, ", max ", k.worst, ", channels off by > 8: ", k.off_by_8);
    }
  }
}

TEST_CASE("coarse shading: instances past the color's tag test their ids, with the same rules") {
  // A lit record's color carries its instance's id where it fits (with_instance_tag);
  // instances 255 and up carry none, and pass 2 fetches their ids instead. 441 small
  // spheres: the rules above hold for all, and the untagged ones take blends too.
  Scene scene = facet::test::builtin_scene("spheres", 15);
  const Instance sphere = scene.instances.at(0);
  scene.instances.clear();
  for (int a = 0; a < 21; ++a)
    for (int b = 0; b < 21; ++b) {
      Instance in = sphere;
      in.position = {-2.0f + 0.2f * float(a), -2.0f + 0.2f * float(b), 5.0f};
      in.scale = 0.095f;
      in.specular = (a + b) % 2 ? 10.0f : kMatte;
      scene.instances.push_back(in);
    }
  const FrameBuffers fastest = draw(scene, Shading::phong, 600, 600, kQualityFastest, Isa::automatic);
  const FrameBuffers coarse = draw(scene, Shading::phong, 600, 600, kQualityCoarse, Isa::automatic);
  const Findings k = check_frame(fastest, coarse);
  CHECK(k.foreign > 50);
  long untagged = 0, untagged_blends = 0;
  for (int y = 0; y < 600; ++y)
    for (int x = 0; x < 600; ++x)
      if (fastest.covered(x, y) && fastest.id_at(x, y) > 255) {
        ++untagged;
        untagged_blends += !same_color(fastest, coarse, x, y);
      }
  CHECK(untagged > 10000);
  CHECK(untagged_blends > untagged / 40);
  MESSAGE("untagged pixels ", untagged, ", of them blends that differ from fastest ", untagged_blends);
}

TEST_CASE("coarse shading is deterministic across thread counts and runs and changes only Phong and curved") {
  const Scene& scene = facet::test::builtin_scene("spheres", 15);
  for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved}) {
    INFO(name(mode));
    RendererSettings one, three;
    one.max_width = three.max_width = 600;
    one.max_height = three.max_height = 600;
    one.threads = 1, three.threads = 3;
    one.quality = three.quality = kQualityCoarse;
    std::unique_ptr<Renderer> r1, r3;
    REQUIRE(Renderer::create(one, r1).ok());
    REQUIRE(Renderer::create(three, r3).ok());
    auto frame = [&](Renderer& r) {
      FrameBuffers fb(600, 600);
      REQUIRE(r.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view()).ok());
      return fb;
    };
    const FrameBuffers a = frame(*r1), b = frame(*r3);
    CHECK(a.identical(b));
    CHECK(frame(*r3).identical(b));
    const FrameBuffers fastest = draw(scene, mode, 600, 600, kQualityFastest, Isa::automatic);
    // Flat and Gouraud light per triangle or corner: the rate has nothing to change there.
    CHECK(a.identical(fastest) == (mode == Shading::flat || mode == Shading::gouraud));
  }
}

TEST_CASE("coarse shading without ambient light: means near a terminator stay dark") {
  // Directional light alone: the diffuse term falls to 0 at each sphere's terminator, the
  // steepest the illumination gets on a smooth surface; every pixel stays within 16 levels
  // of the fastest level's (a sample extrapolated past a tile's edge, as an earlier version
  // did, fell below 0 there and came out white). Many sphere positions across the tiles.
  Scene scene = facet::test::builtin_scene("spheres", 30);
  scene.lights = {{LightType::directional, 1.0f, {1, 0.3f, -0.2f}}};
  for (int size : {600, 448}) {
    INFO("size ", size);
    const FrameBuffers fastest = draw(scene, Shading::phong, size, size, kQualityFastest, Isa::automatic);
    const FrameBuffers coarse = draw(scene, Shading::phong, size, size, kQualityCoarse, Isa::automatic);
    int worst = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(fastest.pixel(x, y)[c] - coarse.pixel(x, y)[c]));
    CHECK(worst <= 16);
  }
}
