// Exactly once (docs/design.md section 12, README "Limits and guarantees"): over meshes
// that share edges, every pixel of the union is covered by exactly one triangle on the
// fast path, at every ISA this CPU has, threads 1 and 2, the smallest bin budget and the
// default one. The count is tests/support/coverage_count.hpp: the mesh rendered in classes
// of triangles with disjoint pixel boxes, coverage summed; ordinary render() calls, no
// test-only kernel. Per mesh and setting it checks:
//   - no pixel covered twice;
//   - no hole: a pixel the reference rasterizer covers with its whole 3x3 neighbourhood
//     (inside the canvas) is covered; no stray: a pixel covered where the reference's 3x3
//     neighbourhood is empty (the union's outline may move by snapping, 1/512 px, nothing
//     more);
//   - the whole mesh in one frame covers exactly the counted pixels, each by the triangle
//     that alone covers it (so the order of a full frame, flushes and threads change
//     nothing);
//   - across ISAs and settings the owners are identical.
// Meshes (tests/support/screen_meshes.hpp): jittered grids, fans of thousands of spokes,
// long slivers, rotated quads at 256x256 and 258x258 (as dEQP), sub-pixel cells, grids
// on pixel centers and tile borders, an inward sphere seen from its center (every pixel,
// through the near plane), quads whose corners lie at the guard band's limit and 6e8
// units off screen (clipped and fanned), on canvases 1x1, 1xN, Nx1, odd sizes and, in
// optimized builds, 8192x8192.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "binning/tile_bins.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "geometry/triangle_setup.hpp"
#include "support/build_flavor.hpp"
#include "support/coverage_count.hpp"
#include "support/screen_meshes.hpp"

using namespace facet;
using namespace facet::test;

namespace {

constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};

// The smallest budget create() accepts for a canvas: its bin blocks (one per tile plus one,
// or an eighth of the budget when that is more) and 16 + 2 kMaxPiecesPerTriangle records
// of the largest layout (lib/renderer/renderer.cpp).
std::size_t min_budget(int w, int h) {
  const std::size_t tiles = std::size_t(pipeline::tiles_for(w)) * std::size_t(pipeline::tiles_for(h));
  const std::size_t block = sizeof(pipeline::BinBlock);
  const std::size_t records = (16 + 2 * pipeline::kMaxPiecesPerTriangle) * pipeline::kTriangleRecordBytes;
  std::size_t budget = (tiles + 1) * block + records;
  while (budget < std::max(tiles + 1, budget / 8 / block) * block + records) budget += block;
  return budget;
}

struct Case {
  std::string name;
  int width, height;
  Scene scene;
};

Case screen_case(std::string name, int w, int h, const ScreenMesh& mesh) {
  REQUIRE_MESSAGE(!mesh.folded, name, ": the generator folded the mesh");
  return {std::move(name) + " " + std::to_string(w) + "x" + std::to_string(h), w, h, index_scene(mesh.model(w, h), w, h)};
}

std::vector<Case> cases() {
  const bool small = kSanitized;
  std::vector<Case> out;
  for (int side : {256, 258}) {
    const double s = side;
    out.push_back(screen_case("jittered grid", side, side, jittered_grid(3.3, 2.7, 40, 40, (s - 6) / 40, 0.24, 1.5, 8.0, side)));
    out.push_back(screen_case("fan", side, side, fan(0.5 * s + 0.137, 0.5 * s - 0.291, 0.47 * s, small ? 300 : 2000, side)));
    out.push_back(screen_case("slivers", side, side, slivers(-5.3, 1.7, s - 1.9, 4.0, 0.23, int((s + 6) / 0.23))));
    // Angles 360 k / 64, each quad its own mesh (they overlap one another).
    for (int k = 0; k < 64; k += small ? 16 : 4) {
      ScreenMesh q;
      add_rotated_quad(q, 0.5 * s + 0.01 * k, 0.5 * s - 0.013 * k, 0.35 * s, k * 360.0 / 64 + 0.3, 2.0);
      out.push_back(screen_case("rotated quad " + std::to_string(k), side, side, q));
    }
    ScreenMesh small_quads;
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 16; ++c)
        add_rotated_quad(small_quads, (c + 0.5) * s / 16, (r + 0.5) * s / 16, s / 16 * 0.35, 7.0 * (r * 16 + c), 2.5);
    out.push_back(screen_case("rotated small quads", side, side, small_quads));
    out.push_back(screen_case("sub-pixel cells", side, side,
                              jittered_grid(50.2, 60.9, small ? 40 : 120, small ? 40 : 120, 0.35, 0.24, 2.0, 5.0, side + 1)));
  }
  out.push_back(screen_case("pixel-center grid", 256, 256, aligned_grid(0.5, 4.0, 63, 63, 2.0)));
  out.push_back(screen_case("tile-border grid", 256, 256, aligned_grid(0.0, 64.0, 4, 4, 4.0)));
  out.push_back(screen_case("tile-border grid, 8 px", 256, 256, aligned_grid(0.0, 8.0, 32, 32, 4.0)));
  // The sphere from its center: every pixel, through the near plane (corners behind the
  // camera, on both sides of z = 1).
  for (int side : {256, 258}) {
    for (int divs : {small ? 24 : 96, 7}) {
      Scene s = index_scene(inward_sphere(divs), side, side, {}, 8.0f);
      out.push_back({"inward sphere divs " + std::to_string(divs) + " " + std::to_string(side), side, side, s});
    }
  }
  // Canvases 1x1, 1xN, Nx1 and odd sizes: a jittered grid over each, and a quad far
  // beyond every side.
  const int sizes[][2] = {{1, 1}, {1, 37}, {37, 1}, {2, 3}, {63, 65}, {131, 67}, {65, 129}};
  for (const auto& wh : sizes) {
    const int w = wh[0], h = wh[1];
    out.push_back(screen_case("jittered grid", w, h, jittered_grid(-0.6, -0.4, 9, 9, (w + 1.2) / 9 + (h + 1.0) / 90, 0.24, 1.5, 4.0, w * 131 + h)));
    ScreenMesh q;
    add_rotated_quad(q, 0.5 * w + 0.1, 0.5 * h - 0.2, 5.0 * (w + h), 17.0, 2.0);
    out.push_back(screen_case("quad beyond the canvas", w, h, q));
  }
  // At the guard band: corners at exactly +-kGuardLimitPixels (snapped, not clipped: the
  // largest snapped coordinate, docs/design.md section 12), and corners 6e8 camera units
  // off screen at z = 1 (about 1.5e11 pixels: clipped to the band and fanned), the
  // diagonal through the view; 256x256 and, in optimized builds, the largest framebuffer.
  std::vector<int> big_sides = {256};
  if (!kSanitized) big_sides.push_back(kMaxFramebufferSize);
  for (int side : big_sides) {
    const double g = pipeline::kGuardLimitPixels, c = 0.5 * side;
    ScreenMesh at_band;
    const std::uint32_t a = at_band.add(-g, -g, 1.0), b = at_band.add(g, -g, 1.0), d = at_band.add(g, g, 1.0),
                        e = at_band.add(-g, g, 1.0);
    at_band.face(a, b, d);
    at_band.face(a, d, e);
    out.push_back(screen_case("quad at the guard limit", side, side, at_band));
    ScreenMesh far;
    const double r = 6e8 * side;  // screen pixels at z = 1 for camera-space 6e8
    const std::uint32_t p = far.add(c - r, c - r * 0.9, 1.0), q = far.add(c + r * 0.8, c - r, 1.0),
                        u = far.add(c + r, c + r * 0.7, 1.0), v = far.add(c - r * 0.6, c + r, 1.0);
    far.face(p, q, u);
    far.face(p, u, v);
    out.push_back(screen_case("quad 6e8 off screen", side, side, far));
  }
  return out;
}

// Per pixel, whether the reference covers it and all its in-canvas 3x3 neighbours, and
// whether it covers any of them.
struct ReferenceUnion {
  std::vector<std::uint8_t> solid, near;
};
ReferenceUnion reference_union(const Case& c) {
  ColorFrame ref(c.width, c.height);
  REQUIRE(render_reference(c.scene, Shading::flat, ref.view()).ok());
  ReferenceUnion u;
  u.solid.assign(ref.pixels(), 1);
  u.near.assign(ref.pixels(), 0);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int px = x + dx, py = y + dy;
          if (px < 0 || py < 0 || px >= c.width || py >= c.height) continue;
          const bool covered = owner_at(ref, std::size_t(py) * c.width + px) != 0;
          const std::size_t i = std::size_t(y) * c.width + x;
          u.solid[i] &= std::uint8_t(covered);
          u.near[i] |= std::uint8_t(covered);
        }
  return u;
}

struct Setting {
  Isa isa;
  int threads;
  bool min_budget;
};

// One renderer per setting, kept while consecutive cases share a canvas size (creating
// one per case and setting cost more than the renders).
struct Renderers {
  int width = 0, height = 0;
  std::vector<std::unique_ptr<Renderer>> list;
  std::vector<const Setting*> of;
  Renderer* get(const Setting& s, int w, int h) {
    if (w != width || h != height) list.clear(), of.clear(), width = w, height = h;
    for (std::size_t i = 0; i < of.size(); ++i)
      if (of[i] == &s) return list[i].get();
    RendererSettings rs;
    rs.max_width = w, rs.max_height = h;
    rs.threads = s.threads;
    rs.isa = s.isa;
    if (s.min_budget) rs.bin_budget_bytes = min_budget(w, h);
    std::unique_ptr<Renderer> r;
    if (!Renderer::create(rs, r).ok()) return nullptr;
    list.push_back(std::move(r));
    of.push_back(&s);
    return list.back().get();
  }
};

std::string describe(const Case& c, const Setting& s) {
  return c.name + ", isa " + std::string(to_string(s.isa)) + ", threads " + std::to_string(s.threads) + ", budget " +
         (s.min_budget ? "min" : "default");
}

}  // namespace

TEST_CASE("exactly once: every pixel of a mesh's union is covered by exactly one triangle") {
  std::vector<Setting> settings;
  for (Isa isa : kAllIsas) {
    if (!isa_supported(isa)) {
      MESSAGE("skipped ISA ", to_string(isa), ": this CPU lacks it");
      continue;
    }
    // Sanitizer builds (several times slower): threads 1 with the smallest budget and
    // threads 2 with the default one.
    for (int threads : {1, 2})
      for (bool min : {true, false})
        if (!kSanitized || min == (threads == 1)) settings.push_back({isa, threads, min});
  }
  Renderers renderers;
  long meshes = 0, triangles = 0, renders = 0, pixels = 0, union_pixels = 0;
  const char* only = std::getenv("FACET_ONCE_ONLY");  // a substring of the case names to run
  for (const Case& c : cases()) {
    if (only && c.name.find(only) == std::string::npos) continue;
    const auto start = std::chrono::steady_clock::now();
    CAPTURE(c.name);
    REQUIRE(validate(c.scene).ok());
    const ReferenceUnion ref = reference_union(c);
    const std::vector<Scene> classes = class_scenes(c.scene);
    ++meshes;
    triangles += long(c.scene.models[0].triangles.size());
    std::vector<std::uint32_t> first_owner;
    for (const Setting& s : settings) {
      // The largest canvas (67M pixels a frame) at two settings: the first and the last.
      if (c.width > 1024 && &s != &settings.front() && &s != &settings.back()) continue;
      CAPTURE(describe(c, s));
      Renderer* renderer = renderers.get(s, c.width, c.height);
      REQUIRE(renderer);
      ColorFrame frame(c.width, c.height);
      CoverageCount count;
      Status st;
      REQUIRE_MESSAGE(count_coverage(*renderer, classes, frame, count, st), st.message);
      renders += long(classes.size()) + 1;
      long twice = 0, holes = 0, strays = 0, full_mismatch = 0, covered = 0;
      ColorFrame full(c.width, c.height);
      REQUIRE(renderer->render(c.scene, Shading::flat, full.view()).ok());
      for (std::size_t i = 0; i < count.count.size(); ++i) {
        twice += count.count[i] > 1;
        holes += count.count[i] == 0 && ref.solid[i];
        strays += count.count[i] > 0 && !ref.near[i];
        covered += count.count[i] == 1;
        const std::uint32_t expected = count.count[i] == 1 ? count.owner[i] : 0;
        full_mismatch += owner_at(full, i) != expected;
      }
      CHECK_MESSAGE(twice == 0, twice, " pixels covered more than once");
      CHECK_MESSAGE(holes == 0, holes, " holes");
      CHECK_MESSAGE(strays == 0, strays, " stray pixels");
      CHECK_MESSAGE(full_mismatch == 0, full_mismatch, " pixels of the whole frame differ from the count's owners");
      if (first_owner.empty()) {
        first_owner = count.owner;
        pixels += long(count.count.size());
        union_pixels += covered;
      } else {
        CHECK_MESSAGE(count.owner == first_owner, "owners differ from the first setting's");
      }
    }
    if (only)
      std::printf("%s: %zu classes, %.2f s\n", c.name.c_str(), classes.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  MESSAGE("exactly once: ", meshes, " meshes, ", triangles, " triangles, ", settings.size(), " settings, ", renders,
          " frames; ", pixels, " canvas pixels, ", union_pixels, " of them covered (once per setting)");
}
