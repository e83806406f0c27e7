// Unchanged tiles across frames (RendererSettings::keep_unchanged_tiles): over sequences of
// frames drawn into the same views, every frame must equal, bit for bit (color, 1/z, ids),
// a full render of it by a renderer without the flag, into fresh buffers:
//   - one small object moving, the light moving, nothing moving, and the small object's
//     color, specular exponent or normals changing in place, in every mode;
//   - counters: a static frame leaves every tile unchanged; a moving object changes at
//     least the tiles its pixels are in, now or before, and at most those its box is in;
//     a moving light changes every tile; the same for 1 and 2 threads;
//   - another view, mode, background, id view or a reserve() draws every tile
//     (unchanged_no_history); a frame that flushes draws every tile and keeps no history
//     (unchanged_flushed); the other pixel formats, drawn through the renderer's frame.
// No allocation per frame: tests/test_fast_allocations.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};
constexpr int kTile = 64;
const int kFrames = facet::test::kSanitized ? 8 : 20;

std::unique_ptr<Renderer> make_renderer(bool keep, int threads, std::size_t budget = std::size_t(16) << 20) {
  RendererSettings s;
  s.max_width = 600, s.max_height = 600, s.threads = threads;
  s.bin_budget_bytes = budget;
  s.keep_unchanged_tiles = keep;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(s, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create: ", describe(st));
  return r;
}

// `spheres` (divs 15) with one more instance: a small sphere in front of the others,
// whose id is the scene's instance count.
Scene with_small_sphere() {
  Scene s = facet::test::builtin_scene("spheres", 15);
  s.models.push_back(make_sphere(8, Color8{250, 240, 40}));
  Instance in;
  in.model = std::uint32_t(s.models.size() - 1);
  in.scale = 0.12f;
  in.specular = 20;
  s.instances.push_back(in);
  return s;
}

// Frame `i` of the small sphere's path: left to right in front of the big spheres, a few
// pixels a frame.
Vec3 small_sphere_at(int i) { return Vec3{-0.8f + 0.06f * float(i), 0.6f, 2.6f}; }

// What a sequence changes from frame to frame.
enum class Change { object_moves, light_moves, nothing, object_color, object_specular, object_normals };
const char* change_name(Change c) {
  switch (c) {
    case Change::object_moves: return "object moves";
    case Change::light_moves: return "light moves";
    case Change::nothing: return "nothing moves";
    case Change::object_color: return "object color";
    case Change::object_specular: return "object specular";
    case Change::object_normals: return "object normals";
  }
  return "?";
}

void apply(Scene& s, Change c, int i) {
  Instance& small = s.instances.back();
  small.position = small_sphere_at(c == Change::object_moves ? i : 0);
  if (c == Change::light_moves)
    for (Light& l : s.lights)
      if (l.type == LightType::point) l.vector.x = 2.0f + 0.05f * float(i);
  Model& m = s.models[small.model];
  if (c == Change::object_color)
    for (Triangle& t : m.triangles) t.color = Color8{250, std::uint8_t(240 - 7 * i), 40};
  if (c == Change::object_specular) small.specular = 20.0f + float(i);
  if (c == Change::object_normals)  // the same positions, shaded as if tilted
    for (Vec3& n : m.normals) n.y += 0.02f;
}

// Tiles of a 600x600 view (10 x 10) that hold a pixel of instance id `id`, and those its
// pixels' box, one pixel wider each way, reaches: every triangle of the (convex) sphere
// binned lies inside that box, and one covering a pixel is binned to the pixel's tile.
void object_tiles(const FrameBuffers& fb, std::uint32_t id, std::set<int>& pixels, std::set<int>& box) {
  int x0 = fb.width, y0 = fb.height, x1 = -1, y1 = -1;
  const int tiles_x = (fb.width + kTile - 1) / kTile;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x)
      if (fb.id_at(x, y) == id) {
        pixels.insert(y / kTile * tiles_x + x / kTile);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  REQUIRE_MESSAGE(x1 >= 0, "the small sphere must be in view");
  x0 = std::max(0, x0 - 1), y0 = std::max(0, y0 - 1);
  x1 = std::min(fb.width - 1, x1 + 1), y1 = std::min(fb.height - 1, y1 + 1);
  for (int ty = y0 / kTile; ty <= y1 / kTile; ++ty)
    for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) box.insert(ty * tiles_x + tx);
}

// A full render of `scene` by `full` into buffers pre-filled with a pattern no render writes.
FrameBuffers full_render(Renderer& full, const Scene& scene, Shading mode) {
  FrameBuffers fb(scene.width, scene.height);
  fb.fill(0x5A, -7.0f, 0xDEADBEEF);
  const Status st = full.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return fb;
}

Status render_into(Renderer& r, const Scene& scene, Shading mode, FrameBuffers& fb, FrameStats& stats) {
  return r.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view(), &stats);
}

constexpr std::uint64_t kTiles = 100;  // 600x600

}  // namespace

TEST_CASE("every frame of a sequence equals a full render; tiles unchanged are the ones its input kept") {
  auto full = make_renderer(false, 2);
  for (Change change : {Change::object_moves, Change::light_moves, Change::nothing, Change::object_color,
                        Change::object_specular, Change::object_normals})
    for (Shading mode : kModes) {
      const std::string what = std::string(change_name(change)) + ", " + name(mode);
      CAPTURE(what);
      auto kept1 = make_renderer(true, 1), kept2 = make_renderer(true, 2);
      Scene scene = with_small_sphere();
      const std::uint32_t small_id = std::uint32_t(scene.instances.size());
      FrameBuffers fb1(scene.width, scene.height), fb2(scene.width, scene.height);
      fb1.fill(0x5A, -7.0f, 0xDEADBEEF), fb2.fill(0x5A, -7.0f, 0xDEADBEEF);
      FrameBuffers before;
      // Material changes: fewer frames (each frame changes the same way).
      const bool material =
          change != Change::object_moves && change != Change::light_moves && change != Change::nothing;
      const int frames = material ? std::min(kFrames, 6) : kFrames;
      for (int i = 0; i < frames; ++i) {
        CAPTURE(i);
        apply(scene, change, i);
        FrameStats s1, s2;
        REQUIRE(render_into(*kept1, scene, mode, fb1, s1).ok());
        REQUIRE(render_into(*kept2, scene, mode, fb2, s2).ok());
        const FrameBuffers expected = full_render(*full, scene, mode);
        REQUIRE_MESSAGE(fb1.identical(expected), fb1.differing_pixels(expected), " pixels differ (1 thread)");
        REQUIRE_MESSAGE(fb2.identical(expected), fb2.differing_pixels(expected), " pixels differ (2 threads)");
        CHECK(s1.tiles_unchanged == s2.tiles_unchanged);
        CHECK(s1.fragments_shaded == s2.fragments_shaded);
        CHECK(s1.unchanged_flushed == 0);
        CHECK(s1.unchanged_no_history == (i == 0 ? 1u : 0u));
        if (i == 0) {
          CHECK(s1.tiles_unchanged == 0);
        } else if (change == Change::nothing) {
          CHECK(s1.tiles_unchanged == kTiles);  // every tile, the empty ones too
          CHECK(s1.fragments_shaded == 0);
          CHECK(s1.tiles_rasterized == 0);
          CHECK(s1.tiles_empty == 0);
        } else if (change == Change::light_moves) {
          CHECK(s1.tiles_unchanged == 0);  // the lights are every tile's input
        } else {
          std::set<int> pixels, box;
          object_tiles(expected, small_id, pixels, box);
          if (change == Change::object_moves) object_tiles(before, small_id, pixels, box);
          const std::uint64_t changed = kTiles - s1.tiles_unchanged;
          CHECK(changed >= pixels.size());
          CHECK(changed <= box.size());
          CHECK(s1.tiles_unchanged + s1.tiles_rasterized + s1.tiles_empty == kTiles);
        }
        before = expected;
      }
    }
}

TEST_CASE("another view, mode, background, id view or a reserve() draws every tile again") {
  auto full = make_renderer(false, 2);
  auto kept = make_renderer(true, 2);
  const Scene scene = with_small_sphere();
  FrameBuffers fb(scene.width, scene.height), other(scene.width, scene.height);
  FrameStats st;
  // Renders `s` in `mode` into `into` (with or without ids), checks it against a full
  // render, and returns the stats.
  auto frame = [&](const Scene& s, Shading mode, FrameBuffers& into, bool with_ids = true) {
    const IdView ids = with_ids ? into.id_view() : IdView{};
    REQUIRE(kept->render(s, mode, into.color_view(), into.depth_view(), ids, &st).ok());
    FrameBuffers expected = full_render(*full, s, mode);
    if (!with_ids) expected.ids = into.ids;
    CHECK_MESSAGE(into.identical(expected), into.differing_pixels(expected), " pixels differ");
    return st;
  };
  auto check_redrawn = [&](const FrameStats& s) {
    CHECK(s.unchanged_no_history == 1);
    CHECK(s.tiles_unchanged == 0);
  };
  auto check_kept = [&](const FrameStats& s) {
    CHECK(s.unchanged_no_history == 0);
    CHECK(s.tiles_unchanged == kTiles);
  };
  check_redrawn(frame(scene, Shading::phong, fb));
  check_kept(frame(scene, Shading::phong, fb));
  SUBCASE("another color, depth and id view") {
    check_redrawn(frame(scene, Shading::phong, other));
    check_kept(frame(scene, Shading::phong, other));
    check_redrawn(frame(scene, Shading::phong, fb));
  }
  SUBCASE("a depth view alone changes") {
    FrameBuffers depth_only(scene.width, scene.height);
    REQUIRE(kept->render(scene, Shading::phong, fb.color_view(), depth_only.depth_view(), fb.id_view(), &st).ok());
    check_redrawn(st);
  }
  SUBCASE("another mode") {
    check_redrawn(frame(scene, Shading::gouraud, fb));
    check_kept(frame(scene, Shading::gouraud, fb));
  }
  SUBCASE("another background") {
    Scene dark = scene;
    dark.background = Color8{1, 2, 3};
    check_redrawn(frame(dark, Shading::phong, fb));
    check_kept(frame(dark, Shading::phong, fb));
  }
  SUBCASE("no id view") {
    check_redrawn(frame(scene, Shading::phong, fb, false));
    check_kept(frame(scene, Shading::phong, fb, false));
    check_redrawn(frame(scene, Shading::phong, fb));
  }
  SUBCASE("reserve()") {
    REQUIRE(kept->reserve(kept->settings()).ok());
    check_redrawn(frame(scene, Shading::phong, fb));
    check_kept(frame(scene, Shading::phong, fb));
  }
  SUBCASE("a frame that fails validation keeps the history") {
    Scene bad = scene;
    bad.instances.back().scale = 0;
    CHECK(kept->render(bad, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view(), &st).code ==
          StatusCode::invalid_scene);
    check_kept(frame(scene, Shading::phong, fb));
  }
}

TEST_CASE("a frame that flushes draws every tile and keeps no history") {
  auto full = make_renderer(false, 2, std::size_t(1) << 20);
  auto kept = make_renderer(true, 2, std::size_t(1) << 20);
  const Scene& big = facet::test::builtin_scene("spheres", facet::test::kSanitized ? 60 : 150);
  const Scene small = with_small_sphere();
  FrameBuffers fb(600, 600);
  FrameStats st;
  for (int i = 0; i < 2; ++i) {
    REQUIRE(render_into(*kept, big, Shading::phong, fb, st).ok());
    CHECK(st.flushes > 0);
    CHECK(st.unchanged_flushed == 1);
    CHECK(st.tiles_unchanged == 0);
    const FrameBuffers expected = full_render(*full, big, Shading::phong);
    CHECK_MESSAGE(fb.identical(expected), fb.differing_pixels(expected), " pixels differ");
  }
  REQUIRE(render_into(*kept, small, Shading::phong, fb, st).ok());
  CHECK(st.flushes == 0);
  CHECK(st.unchanged_flushed == 0);
  CHECK(st.unchanged_no_history == 1);
  REQUIRE(render_into(*kept, small, Shading::phong, fb, st).ok());
  CHECK(st.tiles_unchanged == kTiles);
  const FrameBuffers expected = full_render(*full, small, Shading::phong);
  CHECK_MESSAGE(fb.identical(expected), fb.differing_pixels(expected), " pixels differ");
  // A flush after history was kept: drawn whole, and the history is gone.
  REQUIRE(render_into(*kept, big, Shading::phong, fb, st).ok());
  CHECK(st.unchanged_flushed == 1);
  CHECK(st.tiles_unchanged == 0);
  REQUIRE(render_into(*kept, small, Shading::phong, fb, st).ok());
  CHECK(st.unchanged_no_history == 1);
  CHECK(fb.identical(expected));
}

TEST_CASE("other pixel formats and 16-bit depth: unchanged tiles come from the renderer's frame") {
  RendererSettings s;
  s.max_width = s.max_height = 600, s.threads = 2;
  s.any_pixel_format = true;
  std::unique_ptr<Renderer> full, kept;
  REQUIRE(Renderer::create(s, full).ok());
  s.keep_unchanged_tiles = true;
  REQUIRE(Renderer::create(s, kept).ok());
  for (PixelFormat format : {PixelFormat::rgb565_dither, PixelFormat::bgra8}) {
    const std::string format_name = to_string(format);
    CAPTURE(format_name);
    Scene scene = with_small_sphere();
    const std::size_t n = std::size_t(600) * 600;
    std::vector<std::uint8_t> a(n * 4, 0x5A), b(n * 4);
    std::vector<std::uint16_t> da(n), db(n);
    const ColorView ca{a.data(), 600, 600, 600 * bytes_per_pixel(format), format};
    const ColorView cb{b.data(), 600, 600, 600 * bytes_per_pixel(format), format};
    const DepthView za{nullptr, 600, 600, 0, da.data(), 600}, zb{nullptr, 600, 600, 0, db.data(), 600};
    std::uint64_t unchanged = 0;
    for (int i = 0; i < 6; ++i) {
      apply(scene, Change::object_moves, i / 2);  // moves every other frame
      FrameStats st;
      REQUIRE(kept->render(scene, Shading::phong, ca, za, {}, &st).ok());
      std::fill(b.begin(), b.end(), std::uint8_t(0x5A));
      std::fill(db.begin(), db.end(), std::uint16_t(0x5A5A));
      REQUIRE(full->render(scene, Shading::phong, cb, zb).ok());
      CHECK(a == b);
      CHECK(da == db);
      unchanged += st.tiles_unchanged;
    }
    CHECK(unchanged > 0);
  }
}
