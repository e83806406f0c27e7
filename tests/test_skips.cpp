// The fast renderer's skips (RendererSettings::skips, view_cleared) and their counters
// (FrameStats):
//   - every skip switched off, alone and all together, gives bit-identical color, 1/z and
//     ids on the built-in scenes, an overdraw scene and a far sphere, in every mode;
//   - the counters are the same for 1 and 2 threads, and agree with what the scene must
//     produce: front-to-back overdraw of N view-filling layers rejects N-1 layers in every
//     tile by hierarchical depth, back to front rejects none; a closed sphere far away
//     faces about half its triangles away; causes add up to triangles_culled;
//   - view_cleared leaves the background to the caller, and a covered tile's clear is skipped;
//   - a frame without a depth view keeps its tiles' depth in cache (depth_in_cache) unless
//     it flushes: the same color and ids as with one, frame after frame;
//   - a block's hierarchical depth and the drop of a tile's earlier triangles give the same
//     pixels on every ISA built (the 8x8 blocks of scalar and SSE4.2 take partial
//     rectangles too), across flushes, with the counts the overdraw scenes must produce.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/isa.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"
#include "support/scene_cache.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::kSanitized;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
constexpr int kW = 256, kH = 192;  // 4 x 3 tiles
constexpr int kTiles = 12;

// `layers` instances of one triangle that covers the whole view, at depths 2, 3, ...
// (front to back) or the reverse; every layer front-facing, lit by ambient and a point light.
Scene overdraw_scene(int layers, bool front_to_back) {
  Scene s;
  s.name = "overdraw";
  s.width = kW, s.height = kH;
  s.background = {10, 20, 30};
  Model m;
  m.name = "view-filling triangle";
  // Corners (-1, -1), (-1, 3), (3, -1) cover [-1, 1]^2; at depth z with scale z that is
  // [-z, z]^2, twice the view's half-width there. This winding faces the camera.
  m.positions = {{-1, -1, 0}, {-1, 3, 0}, {3, -1, 0}};
  m.normals = {{0, 0, -1}};
  m.triangles = {Triangle{{0, 1, 2}, {0, 0, 0}, Color8{200, 120, 60}}};
  compute_bounds(m);
  s.models.push_back(m);
  for (int i = 0; i < layers; ++i) {
    const int k = front_to_back ? i : layers - 1 - i;
    Instance in;
    in.model = 0;
    in.scale = float(2 + k);
    in.position = {0, 0, float(2 + k)};
    in.specular = 10;
    s.instances.push_back(in);
  }
  s.lights = {Light{LightType::ambient, 0.2f, {}}, Light{LightType::point, 0.6f, {1, 2, 0}}};
  return s;
}

// The same with quads (two triangles each, split along a diagonal) reaching past the view:
// the tiles on the diagonal are covered by no one triangle, and walked in blocks.
Scene overdraw_quads(int layers, bool front_to_back) {
  Scene s = overdraw_scene(layers, front_to_back);
  s.name = front_to_back ? "overdraw quads, front to back" : "overdraw quads, back to front";
  Model& m = s.models[0];
  m.positions = {{-0.8f, -0.8f, 0}, {0.8f, -0.8f, 0}, {0.8f, 0.8f, 0}, {-0.8f, 0.8f, 0}};
  m.triangles = {Triangle{{0, 2, 1}, {0, 0, 0}, Color8{200, 120, 60}},
                 Triangle{{0, 3, 2}, {0, 0, 0}, Color8{60, 120, 200}}};
  compute_bounds(m);
  return s;
}

// Triangles in front, with edges along pixel rows and columns at every residue mod 8
// (blocks that are partly covered), tilted so that their 1/z varies across blocks, then a
// view-filling layer behind them all: the blocks the front triangles leave uncovered must
// keep the back layer.
Scene patchwork_scene() {
  Scene s = overdraw_scene(1, true);
  s.name = "patchwork";
  s.instances[0].position.z = 9, s.instances[0].scale = 9;
  Model m;
  m.name = "patches";
  // 8 right triangles in two rows of 4, apart, with legs of 0.3 (58 pixels: rectangles the
  // block level of scalar and SSE4.2 takes), their horizontal and vertical edges moved a
  // pixel (1/192: the viewport is 1 high) further per triangle, so that the rows and
  // columns they end at take every residue mod 8.
  for (int k = 0; k < 8; ++k) {
    const float x = -0.64f + 0.33f * float(k % 4) + float(k) / kH, y = (k < 4 ? -0.45f : 0.05f) + float(k) / kH;
    const float leg = 0.3f, c[3][2] = {{x, y}, {x + leg, y}, {x, y + leg}};
    const auto v = std::uint32_t(m.positions.size());
    for (const auto& p : c) m.positions.push_back({p[0], p[1], 0.3f * p[0] - 0.2f * p[1]});
    // Both windings, so that each faces the camera one way or the other.
    m.triangles.push_back(Triangle{{v, v + 1, v + 2}, {0, 0, 0}, Color8{40, 200, 90}});
    m.triangles.push_back(Triangle{{v, v + 2, v + 1}, {0, 0, 0}, Color8{40, 200, 90}});
  }
  m.normals = {{0, 0, -1}};
  compute_bounds(m);
  s.models.push_back(m);
  Instance front;
  front.model = 1;
  front.scale = 3, front.position = {0, 0, 3};
  s.instances.insert(s.instances.begin(), front);
  return s;
}

// One sphere of `divs` far down the view axis: it covers few pixels.
Scene far_sphere(int divs, double distance) {
  Scene s;
  s.name = "far sphere";
  s.width = kW, s.height = kH;
  s.models.push_back(make_sphere(divs, Color8{0, 200, 0}));
  Instance in;
  in.position = {0, 0, float(distance)};
  in.specular = 50;
  s.instances.push_back(in);
  s.lights = {Light{LightType::ambient, 0.2f, {}}, Light{LightType::directional, 0.6f, {1, 4, -4}}};
  return s;
}

std::unique_ptr<Renderer> make_renderer(const RendererSettings& settings) {
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(settings, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create: ", describe(st));
  return r;
}

RendererSettings settings_for(int threads, const SkipSettings& skips) {
  RendererSettings s;
  s.max_width = 600, s.max_height = 600, s.threads = threads;
  s.bin_budget_bytes = std::size_t(16) << 20;
  s.skips = skips;
  return s;
}

// Color, 1/z and ids, into buffers pre-filled with a pattern that no render writes, so
// that a pixel a skipped clear forgets shows. Of the scene prepared (PreparedScene), so
// that the clusters' skip runs too.
// `depth_view`: false passes no depth view (SkipSettings::depth_in_cache applies).
FrameBuffers render(Renderer& r, const Scene& scene, Shading mode, FrameStats* stats = nullptr,
                    bool depth_view = true) {
  FrameBuffers fb(scene.width, scene.height);
  fb.fill(0x5A, -7.0f, 0xDEADBEEF);
  PreparedScene prepared;
  const Status ready = PreparedScene::prepare(scene, prepared);
  REQUIRE_MESSAGE(ready.ok(), "prepare(", scene.name, "): ", describe(ready));
  const Status st =
      r.render(prepared, mode, fb.color_view(), depth_view ? fb.depth_view() : DepthView{}, fb.id_view(), stats);
  REQUIRE_MESSAGE(st.ok(), "render(", scene.name, ", ", name(mode), "): ", describe(st));
  return fb;
}

// Each skip off alone, then all of them off.
struct SkipCase {
  const char* name;
  SkipSettings skips;
};
std::vector<SkipCase> skips_off() {
  std::vector<SkipCase> out;
  SkipSettings s;
  s.instance_cull = false, out.push_back({"instance_cull", s}), s = {};
  s.cluster_cull = false, out.push_back({"cluster_cull", s}), s = {};
  s.small_triangle_cull = false, out.push_back({"small_triangle_cull", s}), s = {};
  s.accepted_rectangle = false, out.push_back({"accepted_rectangle", s}), s = {};
  s.block_level = false, out.push_back({"block_level", s}), s = {};
  s.tile_depth = false, out.push_back({"tile_depth", s}), s = {};
  s.covered_clear = false, out.push_back({"covered_clear", s}), s = {};
  s.block_depth = false, out.push_back({"block_depth", s}), s = {};
  s.covered_drop = false, out.push_back({"covered_drop", s}), s = {};
  s.depth_in_cache = false, out.push_back({"depth_in_cache", s}), s = {};
  s = SkipSettings{false, false, false, false, false, false, false, false, false, false};
  out.push_back({"all", s});
  return out;
}

std::vector<Scene> scenes() {
  std::vector<Scene> out;
  for (std::string_view n : facet::test::kFastPathScenes) out.push_back(facet::test::builtin_scene(n, 15));
  out.push_back(overdraw_scene(8, true));
  out.push_back(overdraw_scene(8, false));
  out.push_back(overdraw_quads(8, true));
  out.push_back(overdraw_quads(8, false));
  out.push_back(patchwork_scene());
  out.push_back(far_sphere(150, 40));
  // An instance behind the camera: culled whole, or (instance_cull off) triangle by triangle.
  Scene behind = facet::test::builtin_scene("spheres", 15);
  Instance back = behind.instances.front();
  back.position = {0, 0, -10};
  behind.instances.push_back(back);
  behind.name = "spheres + one behind";
  out.push_back(behind);
  return out;
}

// Every counter of FrameStats but the wall-clock split.
bool same_counts(const FrameStats& a, const FrameStats& b) {
  return a.instances_culled == b.instances_culled && a.triangles_in == b.triangles_in &&
         a.triangles_culled == b.triangles_culled && a.culled_back_face == b.culled_back_face &&
         a.culled_zero_area == b.culled_zero_area && a.culled_off_screen == b.culled_off_screen &&
         a.culled_between_centers == b.culled_between_centers && a.culled_back_cluster == b.culled_back_cluster &&
         a.culled_outside_cluster == b.culled_outside_cluster &&
         a.triangles_clipped == b.triangles_clipped &&
         a.triangles_binned == b.triangles_binned && a.tiles_rasterized == b.tiles_rasterized &&
         a.fragments_shaded == b.fragments_shaded && a.tiles_whole == b.tiles_whole &&
         a.tiles_partial == b.tiles_partial && a.tiles_empty == b.tiles_empty && a.clears_skipped == b.clears_skipped &&
         a.tile_pairs_out == b.tile_pairs_out && a.tile_pairs_partial == b.tile_pairs_partial &&
         a.tile_pairs_whole == b.tile_pairs_whole && a.blocks_accepted == b.blocks_accepted &&
         a.blocks_rejected == b.blocks_rejected && a.triangles_depth_culled == b.triangles_depth_culled &&
         a.blocks_depth_culled == b.blocks_depth_culled && a.triangles_dropped == b.triangles_dropped &&
         a.fragments_depth_rejected == b.fragments_depth_rejected && a.flushes == b.flushes;
}

}  // namespace

TEST_CASE("every skip switched off gives bit-identical color, depth and ids") {
  const std::vector<Scene> all = scenes();
  auto on = make_renderer(settings_for(2, {}));
  for (const SkipCase& c : skips_off()) {
    auto off = make_renderer(settings_for(2, c.skips));
    for (const Scene& scene : all) {
      for (Shading mode : kModes) {
        FrameStats on_stats, off_stats;
        const FrameBuffers want = render(*on, scene, mode, &on_stats);
        const FrameBuffers got = render(*off, scene, mode, &off_stats);
        INFO(std::string(c.name), " off, ", scene.name, ", ", name(mode));
        CHECK(got.identical(want));
        CHECK(off_stats.fragments_shaded == on_stats.fragments_shaded);
      }
    }
  }
}

TEST_CASE("counters are the same for 1 and 2 threads, and causes add up") {
  auto one = make_renderer(settings_for(1, {}));
  auto two = make_renderer(settings_for(2, {}));
  for (const Scene& scene : scenes()) {
    for (Shading mode : kModes) {
      FrameStats a, b;
      (void)render(*one, scene, mode, &a);
      (void)render(*two, scene, mode, &b);
      INFO(scene.name, ", ", name(mode));
      CHECK(same_counts(a, b));
      CHECK(a.culled_back_face + a.culled_zero_area + a.culled_off_screen + a.culled_between_centers +
                a.culled_back_cluster + a.culled_outside_cluster ==
            a.triangles_culled);
      CHECK(a.tiles_whole + a.tiles_partial == a.tiles_rasterized);
    }
  }
}

TEST_CASE("overdraw: front to back, hierarchical depth rejects N - 1 layers in every tile") {
  for (int n : {1, 4, 16}) {
    auto on = make_renderer(settings_for(2, {}));
    SkipSettings no_hiz;
    no_hiz.tile_depth = false;
    auto off = make_renderer(settings_for(2, no_hiz));
    for (Shading mode : kModes) {
      INFO("N = ", n, ", ", name(mode));
      FrameStats f2b, b2f, plain;
      (void)render(*on, overdraw_scene(n, true), mode, &f2b);
      (void)render(*on, overdraw_scene(n, false), mode, &b2f);
      (void)render(*off, overdraw_scene(n, true), mode, &plain);
      // Every layer's one triangle covers every tile whole.
      CHECK(f2b.tiles_whole == kTiles);
      CHECK(f2b.tiles_partial == 0);
      CHECK(f2b.tiles_empty == 0);
      CHECK(f2b.clears_skipped == kTiles);  // each tile covered whole: never cleared
      CHECK(f2b.triangles_depth_culled == std::uint64_t(n - 1) * kTiles);
      CHECK(f2b.tile_pairs_whole == kTiles);  // only the front layer rasterized
      CHECK(f2b.fragments_depth_rejected == 0);
      CHECK(f2b.fragments_shaded == std::uint64_t(kW) * kH);
      CHECK(f2b.triangles_dropped == 0);  // each layer is behind the first
      // Back to front every layer is nearer than the last: none rejected, and the last,
      // covering every tile and nearer than all before it, drops the N - 1 others.
      CHECK(b2f.triangles_depth_culled == 0);
      CHECK(b2f.triangles_dropped == std::uint64_t(n - 1) * kTiles);
      CHECK(b2f.tile_pairs_whole == kTiles);
      CHECK(b2f.fragments_depth_rejected == 0);
      CHECK(b2f.fragments_shaded == std::uint64_t(kW) * kH);
      // Without hierarchical depth the N - 1 hidden layers fail the depth test pixel by pixel.
      CHECK(plain.triangles_depth_culled == 0);
      CHECK(plain.fragments_depth_rejected == std::uint64_t(n - 1) * kW * kH);
    }
  }
}

TEST_CASE("overdraw back to front without the drop: every layer rasterized, each shaded once") {
  SkipSettings no_drop;
  no_drop.covered_drop = false;
  auto r = make_renderer(settings_for(2, no_drop));
  for (int n : {1, 4, 16}) {
    FrameStats st;
    (void)render(*r, overdraw_scene(n, false), Shading::gouraud, &st);
    INFO("N = ", n);
    CHECK(st.triangles_dropped == 0);
    CHECK(st.tile_pairs_whole == std::uint64_t(n) * kTiles);
    CHECK(st.fragments_depth_rejected == 0);
  }
}

// Every (triangle, tile) pair is counted once: out, partial, whole, rejected by the
// tile's depth or dropped.
std::uint64_t pairs(const FrameStats& s) {
  return s.tile_pairs_out + s.tile_pairs_partial + s.tile_pairs_whole + s.triangles_depth_culled + s.triangles_dropped;
}

TEST_CASE("overdraw quads: the diagonal's blocks keep their depth, the other tiles drop or reject whole") {
  SkipSettings no_block_depth, no_drop;
  no_block_depth.block_depth = false;
  no_drop.covered_drop = false;
  auto on = make_renderer(settings_for(2, {}));
  auto off = make_renderer(settings_for(2, no_block_depth));
  auto keep = make_renderer(settings_for(2, no_drop));
  for (int n : {1, 4, 16}) {
    for (Shading mode : kModes) {
      INFO("N = ", n, ", ", name(mode));
      FrameStats f2b, plain, b2f, kept;
      (void)render(*on, overdraw_quads(n, true), mode, &f2b);
      (void)render(*off, overdraw_quads(n, true), mode, &plain);
      (void)render(*on, overdraw_quads(n, false), mode, &b2f);
      (void)render(*keep, overdraw_quads(n, false), mode, &kept);
      // Front to back: in the tiles the diagonal crosses, each of the front quad's blocks
      // accepted whole gives its block a bound, and the 2 (N - 1) triangles behind skip
      // every such block; the tiles one triangle covers reject the later layers whole.
      REQUIRE(f2b.blocks_accepted > 0);
      CHECK(f2b.blocks_depth_culled == 2 * std::uint64_t(n - 1) * f2b.blocks_accepted);
      CHECK(plain.blocks_depth_culled == 0);
      CHECK(plain.blocks_accepted == std::uint64_t(n) * f2b.blocks_accepted);
      CHECK(f2b.fragments_shaded == plain.fragments_shaded);
      // Only with N = 1, where the quad's covering triangle comes second: the first, rejected.
      CHECK(f2b.triangles_dropped <= (n == 1 ? f2b.tiles_whole : 0));
      // Back to front: a tile one triangle covers drops every earlier layer's two (the
      // last layer's other triangle too when it comes first); no block is behind a bound.
      CHECK(b2f.blocks_depth_culled == 0);
      CHECK(b2f.tiles_whole * 2 * std::uint64_t(n - 1) <= b2f.triangles_dropped);
      CHECK(b2f.triangles_dropped <= b2f.tiles_whole * (2 * std::uint64_t(n - 1) + 1));
      CHECK(kept.triangles_dropped == 0);
      CHECK(pairs(b2f) == pairs(kept));
      CHECK(pairs(f2b) == pairs(plain));
    }
  }
}

TEST_CASE("block depth and the drop give the same pixels on every ISA built, and across flushes") {
  std::vector<Isa> isas;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_built(isa) && isa_supported(isa)) isas.push_back(isa);
  // Back to front behind one layer in front of them all, drawn first: with a small budget
  // the later flushes drop their earlier layers behind the tile's depth of the first.
  Scene sandwich = overdraw_scene(kSanitized ? 60 : 240, false);
  sandwich.name = "sandwich";
  Instance front = sandwich.instances.back();
  front.scale = front.position.z = 1.5f;
  sandwich.instances.insert(sandwich.instances.begin(), front);
  const Scene scenes[] = {patchwork_scene(),        overdraw_quads(6, true), overdraw_quads(6, false),
                          overdraw_scene(6, false), sandwich,                facet::test::builtin_scene("spheres", 15)};
  SkipSettings none;
  none.block_depth = none.covered_drop = false;
  for (Isa isa : isas) {
    for (bool flushing : {false, true}) {
      RendererSettings with = settings_for(1, {}), without = settings_for(1, none);
      with.isa = without.isa = isa;
      // Near the smallest budget create() takes: spheres and sandwich flush many times.
      if (flushing) {
        with.bin_budget_bytes = std::size_t(32) << 10;
        for (std::unique_ptr<Renderer> probe; !Renderer::create(with, probe).ok();) with.bin_budget_bytes *= 2;
        with.bin_budget_bytes *= 2;
        without.bin_budget_bytes = with.bin_budget_bytes;
      }
      auto a = make_renderer(with);
      auto b = make_renderer(without);
      for (const Scene& scene : scenes) {
        for (Shading mode : kModes) {
          INFO(std::string(to_string(isa)), ", budget ", with.bin_budget_bytes, ", ", scene.name, ", ", name(mode));
          FrameStats sa, sb;
          const FrameBuffers want = render(*b, scene, mode, &sb);
          const FrameBuffers got = render(*a, scene, mode, &sa);
          CHECK(got.identical(want));
          CHECK(sa.fragments_shaded == sb.fragments_shaded);
          CHECK(pairs(sa) == pairs(sb));
          // The patches' rectangles are smaller than a tile: the block level of 4 lanes or fewer.
          const bool few_lanes = isa == Isa::scalar || isa == Isa::sse4_2 || isa == Isa::neon;
          if (scene.name == std::string("patchwork") && few_lanes) CHECK(sa.blocks_depth_culled > 0);
          if (flushing && scene.name == std::string("sandwich")) {
            CHECK(sa.flushes > 0);
            CHECK(sa.triangles_dropped > 0);
          }
        }
      }
    }
  }
}

TEST_CASE("a closed sphere faces about half its triangles away; culled instances are counted") {
  auto r = make_renderer(settings_for(2, {}));
  const Scene s = far_sphere(150, 20);
  const std::uint64_t n = s.models[0].triangles.size();
  FrameStats st;
  (void)render(*r, s, Shading::gouraud, &st);
  // Seen from 20 radii a sphere shows a cap of (1 - 1/20) / 2 of its surface, and its
  // triangles (rings even in y, Archimedes) have equal areas: 52.5% face away, up to the
  // zero-area poles and the silhouette's snapping; most of them in clusters skipped whole.
  CHECK(st.triangles_in == n);
  CHECK(std::abs(double(st.culled_back_face + st.culled_back_cluster) - 0.525 * double(n)) < 0.01 * double(n));
  CHECK(st.culled_back_cluster > st.culled_back_face);
  CHECK(st.culled_between_centers > 0);  // a sphere of ~8 px radius with 45k triangles
  CHECK(st.triangles_binned < n / 10);

  // The spheres of `spheres` (not its floor, which reaches past the camera) behind it.
  Scene behind = facet::test::builtin_scene("spheres", 15);
  std::erase_if(behind.instances, [&](const Instance& in) { return behind.models[in.model].triangles.size() <= 2; });
  REQUIRE(behind.instances.size() == 3);
  for (Instance& in : behind.instances) in.position.z = -in.position.z - 20;
  FrameStats culled;
  (void)render(*r, behind, Shading::flat, &culled);
  CHECK(culled.instances_culled == behind.instances.size());
  CHECK(culled.triangles_in == 0);
  CHECK(culled.tiles_empty == std::uint64_t(((600 + 63) / 64) * ((600 + 63) / 64)));
  SkipSettings no_cull;
  no_cull.instance_cull = false;
  auto r2 = make_renderer(settings_for(2, no_cull));
  FrameStats all;
  (void)render(*r2, behind, Shading::flat, &all);
  CHECK(all.instances_culled == 0);
  CHECK(all.triangles_in > 0);
  CHECK(all.triangles_culled == all.triangles_in);  // every one behind the camera
}

TEST_CASE("view_cleared: tiles are not cleared, only their depth") {
  const Scene scene = facet::test::builtin_scene("spheres", 15);
  auto normal = make_renderer(settings_for(2, {}));
  RendererSettings cleared = settings_for(2, {});
  cleared.view_cleared = true;
  auto precleared = make_renderer(cleared);
  for (Shading mode : kModes) {
    const FrameBuffers want = render(*normal, scene, mode);
    // The caller's views already hold the background (alpha 0) and id 0.
    FrameBuffers fb(scene.width, scene.height);
    for (std::size_t i = 0; i < fb.color.size(); i += 4) {
      fb.color[i] = scene.background.r, fb.color[i + 1] = scene.background.g, fb.color[i + 2] = scene.background.b;
      fb.color[i + 3] = 0;
    }
    FrameStats st;
    REQUIRE(precleared->render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view(), &st).ok());
    INFO(name(mode));
    CHECK(fb.identical(want));
    CHECK(st.clears_skipped == std::uint64_t(((600 + 63) / 64) * ((600 + 63) / 64)));
    // A view not so cleared keeps what it held where nothing is drawn.
    const FrameBuffers stale = render(*precleared, scene, mode);
    CHECK(stale.alpha(0, 0) == 0x5A);
  }
}

TEST_CASE("depth in cache: without a depth view, frames drawn in one pass keep each tile's depth in its scratch") {
  // The same color and ids as a frame with a depth view (whose depth goes through the
  // renderer's buffer to the resolve), on one renderer alternating the two, so that a
  // tile's depth left over from an earlier tile or frame would show; frames that flush
  // keep their depth in the renderer's buffer.
  const std::vector<Scene> all = scenes();
  RendererSettings flushing = settings_for(2, {});
  flushing.bin_budget_bytes = std::size_t(32) << 10;
  for (std::unique_ptr<Renderer> probe; !Renderer::create(flushing, probe).ok();) flushing.bin_budget_bytes *= 2;
  SkipSettings off;
  off.depth_in_cache = false;
  for (const RendererSettings& settings : {settings_for(2, {}), settings_for(1, {}), flushing, settings_for(2, off)}) {
    auto r = make_renderer(settings);
    int flushed = 0;
    for (const Scene& scene : all) {
      for (Shading mode : kModes) {
        INFO(scene.name, ", ", name(mode), ", ", settings.threads, " threads, budget ", settings.bin_budget_bytes,
             ", depth_in_cache ", settings.skips.depth_in_cache);
        FrameStats with_stats, without_stats, again_stats;
        const FrameBuffers without = render(*r, scene, mode, &without_stats, false);
        const FrameBuffers with = render(*r, scene, mode, &with_stats);
        const FrameBuffers again = render(*r, scene, mode, &again_stats, false);
        CHECK(without.color == with.color);
        CHECK(without.ids == with.ids);
        CHECK(again.color == with.color);
        CHECK(with_stats.depth_in_cache == 0);
        const bool cached = settings.skips.depth_in_cache && without_stats.flushes == 0;
        CHECK(without_stats.depth_in_cache == std::uint64_t(cached));
        CHECK(again_stats.depth_in_cache == without_stats.depth_in_cache);
        CHECK(without_stats.fragments_shaded == with_stats.fragments_shaded);
        flushed += without_stats.flushes > 0;
      }
    }
    // The small budget flushes some scenes (there the depth stays in the renderer's buffer).
    if (settings.bin_budget_bytes == flushing.bin_budget_bytes) CHECK(flushed > 0);
  }
}
