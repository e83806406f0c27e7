// The rasterizers' rules (docs/design.md sections 1 and 4): the top-left fill rule,
// near-plane clipping, back-face culling, the depth test, clearing and argument checking.
// Coverage is counted per pixel, one render per triangle, never inferred from colors.
//
// The same program checks the reference rasterizer (the default) or the fast path at one
// forced ISA: FACET_RULES_RENDERER=fast:scalar|fast:sse4.2|fast:avx2|fast:avx512 (ctest
// runs it once per ISA as test_fast_rules_<isa>; an ISA the CPU lacks exits with 77,
// which ctest reports as skipped). Checks of the reference's own counters or internals are
// marked where they are left out for the fast path.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/raytrace.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "reference/raster_triangle.hpp"
#include "reference_test_helpers.hpp"

using namespace facet;
using facet::test::at_screen;
using facet::test::scene_of;
using facet::test::TriangleSoup;

namespace {

// The renderer under test, from FACET_RULES_RENDERER, read once.
struct RulesRenderer {
  bool fast = false;
  Isa isa = Isa::automatic;
};

const RulesRenderer& rules_renderer() {
  static const RulesRenderer chosen = [] {
    RulesRenderer r;
    const char* env = std::getenv("FACET_RULES_RENDERER");
    const std::string v = env ? env : "reference";
    if (v == "reference") return r;
    r.fast = true;
    for (const Isa isa : facet::test::kIsas)
      if (v == std::string("fast:") + to_string(isa)) r.isa = isa;
    if (r.isa == Isa::automatic) {
      std::fprintf(stderr, "FACET_RULES_RENDERER='%s': expected reference or fast:<isa>\n", v.c_str());
      std::exit(2);
    }
    if (!isa_supported(r.isa)) {
      std::printf("isa %s not supported by this CPU: skipped\n", to_string(r.isa));
      std::exit(77);
    }
    std::printf("rules checked on the fast path, isa %s\n", to_string(r.isa));
    return r;
  }();
  return chosen;
}
// Read at start-up, so that an unsupported ISA skips before any test runs.
[[maybe_unused]] const bool kRendererChosen = rules_renderer().fast;

bool on_fast_path() { return rules_renderer().fast; }

// Renders into caller views with the renderer under test. The fast path's counters are
// mapped onto the reference's: triangles_rasterized from triangles_binned (records after
// near and guard-band clipping; the fast path also culls triangles that cover no pixel
// center), fragments_shaded counts visible pixels (the fast path shades after the depth
// pass, so overdraw is not counted; these tests have none where they compare it).
Status render_views(const Scene& scene, Shading shading, const ColorView& color, const DepthView& depth,
                    const IdView& ids, ReferenceStats* stats) {
  if (!on_fast_path()) return render_reference(scene, shading, color, depth, ids, stats);
  if (Status st = validate(scene); !st.ok()) return st;
  RendererSettings settings;
  settings.max_width = color.width, settings.max_height = color.height;
  settings.threads = 1;
  settings.isa = rules_renderer().isa;
  settings.bin_budget_bytes = std::size_t(1) << 20;
  std::unique_ptr<Renderer> renderer;
  if (Status st = Renderer::create(settings, renderer); !st.ok()) return st;
  FrameStats f;
  if (Status st = renderer->render(scene, shading, color, depth, ids, &f); !st.ok()) return st;
  if (stats) {
    *stats = {};
    stats->triangles_in = f.triangles_in;
    stats->triangles_culled = f.triangles_culled;
    stats->triangles_clipped = f.triangles_clipped;
    stats->triangles_rasterized = f.triangles_binned;
    stats->fragments_shaded = f.fragments_shaded;
  }
  return Status::success();
}

// A frame rendered by the renderer under test.
struct Canvas : facet::test::FrameBuffers {
  using FrameBuffers::FrameBuffers;
  Status render(const Scene& scene, Shading shading, ReferenceStats* stats = nullptr) {
    return render_views(scene, shading, color_view(), depth_view(), id_view(), stats);
  }
};

}  // namespace

namespace {

constexpr Color8 kWhite{255, 255, 255};
const Vec3 kTowardCamera{0, 0, -1};

// How many of `triangles` (camera space, each rendered alone) cover each pixel.
std::vector<int> coverage_counts(const std::vector<std::array<Vec3, 3>>& triangles, int width, int height) {
  std::vector<int> counts(std::size_t(width) * height, 0);
  for (const auto& t : triangles) {
    TriangleSoup soup;
    soup.add(t, kTowardCamera, kWhite);
    Scene s = scene_of({soup.model});
    s.lights = {{LightType::ambient, 1.0f, {}}};
    Canvas c(width, height);
    ReferenceStats stats;
    REQUIRE(c.render(s, Shading::flat, &stats).ok());
    // The tests build front faces only. (The fast path also counts as culled a triangle
    // wholly nearer than z = 1 or covering no pixel center; the reference does not.)
    if (!on_fast_path()) REQUIRE(stats.triangles_culled == 0);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) counts[std::size_t(y) * width + x] += c.covered(x, y);
  }
  return counts;
}

// Where a point lies relative to a closed polygon given in screen space (exact for the
// dyadic coordinates the tests use).
enum class Side { inside, boundary, outside };

Side side_of_polygon(const std::vector<std::array<double, 2>>& poly, double px, double py) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double ax = poly[j][0], ay = poly[j][1], bx = poly[i][0], by = poly[i][1];
    const double cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    if (cross == 0 && std::min(ax, bx) <= px && px <= std::max(ax, bx) && std::min(ay, by) <= py &&
        py <= std::max(ay, by))
      return Side::boundary;
    if ((ay > py) != (by > py) && px < ax + (py - ay) * (bx - ax) / (by - ay)) inside = !inside;
  }
  return inside ? Side::inside : Side::outside;
}

// Each pixel center strictly inside the union is covered exactly once, each one strictly
// outside not at all, and none more than once. Returns how many lie on the boundary.
int check_union_covered_once(const std::vector<int>& counts, int width, int height,
                             const std::vector<std::array<double, 2>>& outline) {
  int boundary = 0, inside = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int n = counts[std::size_t(y) * width + x];
      const Side side = side_of_polygon(outline, x + 0.5, y + 0.5);
      INFO("pixel (" << x << ", " << y << ") covered " << n << " times");
      CHECK(n <= 1);
      if (side == Side::inside) {
        ++inside;
        CHECK(n == 1);
      } else if (side == Side::outside) {
        CHECK(n == 0);
      } else {
        ++boundary;
      }
    }
  CHECK(inside > 0);
  return boundary;
}

}  // namespace

// ---- fill rule ------------------------------------------------------------------------

TEST_CASE("fill rule: a square of two triangles, corners and diagonal on pixel centers") {
  // 16x16 canvas at z = 2: screen (xs, ys) is exact in float. Square corners at pixel
  // centers (2.5, 2.5) .. (10.5, 10.5); the shared diagonal runs through the centers
  // (k + 0.5, k + 0.5). Top and left edges are in, bottom and right out: exactly the
  // pixels 2..9 x 2..9, each once.
  const auto p = [](double x, double y) { return at_screen(x, y, 2, 16, 16); };
  const std::vector<std::array<Vec3, 3>> triangles = {{p(2.5, 2.5), p(10.5, 2.5), p(10.5, 10.5)},
                                                      {p(2.5, 2.5), p(10.5, 10.5), p(2.5, 10.5)}};
  const std::vector<int> counts = coverage_counts(triangles, 16, 16);
  int total = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      INFO("pixel (" << x << ", " << y << ")");
      const int n = counts[std::size_t(y) * 16 + x];
      CHECK(n == (x >= 2 && x <= 9 && y >= 2 && y <= 9 ? 1 : 0));
      total += n;
    }
  CHECK(total == 64);
  // Which triangle owns the diagonal's centers: it runs (10.5, 10.5) -> (2.5, 2.5) in the
  // first triangle, upward (dy < 0): a left edge, so they are the first's; in the second
  // it runs downward, a right edge. So the first covers x >= y, the second x < y.
  const std::vector<int> first = coverage_counts({triangles[0]}, 16, 16);
  for (int y = 2; y <= 9; ++y)
    for (int x = 2; x <= 9; ++x) {
      INFO("pixel (" << x << ", " << y << ")");
      CHECK(first[std::size_t(y) * 16 + x] == (x >= y ? 1 : 0));
    }
}

TEST_CASE("fill rule: a fan around a vertex on a pixel center, spokes through pixel centers") {
  // 32x32 at z = 2. Center (16.5, 16.5); spokes horizontal, vertical and diagonal through
  // pixel centers, and three in general directions. Outer corners in clockwise order as
  // seen on the y-down screen, so every (center, o_i, o_i+1) has positive area.
  const int size = 32;
  const std::vector<std::array<double, 2>> outer = {{28.5, 16.5}, {26.5, 26.5}, {16.5, 29.5}, {7.25, 23.75},
                                                    {3.5, 16.5},  {8.5, 8.5},   {16.5, 2.5},  {25.125, 6.375}};
  const auto p = [&](double x, double y) { return at_screen(x, y, 2, size, size); };
  std::vector<std::array<Vec3, 3>> fan;
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const auto& a = outer[i];
    const auto& b = outer[(i + 1) % outer.size()];
    fan.push_back({p(16.5, 16.5), p(a[0], a[1]), p(b[0], b[1])});
  }
  const std::vector<int> counts = coverage_counts(fan, size, size);
  CHECK(counts[16 * size + 16] == 1);  // the shared vertex itself
  const int boundary = check_union_covered_once(counts, size, size, outer);
  MESSAGE("fan of 8 around (16.5, 16.5): " << boundary << " pixel centers on the outline");
}

TEST_CASE("fill rule: a jittered mesh with non-planar depths covers its rectangle exactly once") {
  // A 6x6 grid of quads, two triangles each, between pixel centers 2.5 and 29.5 (dyadic,
  // exact at z = 2). Interior vertices are moved at random and given random depths, so
  // the shared edges run in general directions; the outline stays the rectangle, whose
  // top and left edges are in and bottom and right out: pixels 2..28 x 2..28, each once.
  const int size = 32, cells = 6;
  const double lo = 2.5, step = 4.5;
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> jitter(-1.4, 1.4), depth(2.0, 7.0);
  std::vector<std::array<Vec3, cells + 1>> grid(cells + 1);
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const bool border = i == 0 || j == 0 || i == cells || j == cells;
      const double x = lo + i * step + (border ? 0 : jitter(rng));
      const double y = lo + j * step + (border ? 0 : jitter(rng));
      grid[j][i] = at_screen(x, y, border ? 2.0 : depth(rng), size, size);
    }
  std::vector<std::array<Vec3, 3>> triangles;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const Vec3 a = grid[j][i], b = grid[j][i + 1], c = grid[j + 1][i + 1], d = grid[j + 1][i];
      if ((i + j) % 2 == 0) {  // alternate the diagonal
        triangles.push_back({a, b, c});
        triangles.push_back({a, c, d});
      } else {
        triangles.push_back({a, b, d});
        triangles.push_back({b, c, d});
      }
    }
  const std::vector<int> counts = coverage_counts(triangles, size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      INFO("pixel (" << x << ", " << y << ")");
      CHECK(counts[std::size_t(y) * size + x] == (x >= 2 && x <= 28 && y >= 2 && y <= 28 ? 1 : 0));
    }
}

// The reference's screen-space rasterizer itself: nothing of the fast path runs here (its
// snapped integer edges are exact; the fill-rule tests above check it).
TEST_CASE("fill rule: shared edges through pixel centers up to rounding are exactly antisymmetric" *
          doctest::skip(on_fast_path())) {
  // The screen-space rasterizer on its own (lib/reference/raster_triangle.hpp). Each edge
  // A B is laid, in real numbers, through the pixel centers P0 + k (dx, dy), with
  // endpoints A = P0 - 0.3 d, B = P0 + 1.7 d that are not representable in binary; the
  // edge function at those centers is then a rounding residue whose sign depends on the
  // evaluation order. Triangles A B C1 and B A C2 on either side must still share every
  // center exactly once: the canonical order makes their values exact negatives.
  const int size = 64;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> start(16, 40), dir(-9, 9);
  std::uniform_real_distribution<double> side(2.0, 9.0);
  int on_edge = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double p0x = start(rng) + 0.5, p0y = start(rng) + 0.5;
    const int dx = dir(rng), dy = dir(rng);
    if (dx == 0 && dy == 0) continue;
    const double ax = p0x - 0.3 * dx, ay = p0y - 0.3 * dy, bx = p0x + 1.7 * dx, by = p0y + 1.7 * dy;
    const double len = std::hypot(dx, dy), mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
    const double nx = -dy / len, ny = dx / len, s1 = side(rng), s2 = side(rng);
    const auto positive = [](reference::ScreenTriangle t) {
      const double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
      if (area < 0) std::swap(t.x[1], t.x[2]), std::swap(t.y[1], t.y[2]);
      return t;
    };
    const reference::ScreenTriangle t1 = positive({{ax, bx, mx + s1 * nx}, {ay, by, my + s1 * ny}});
    const reference::ScreenTriangle t2 = positive({{bx, ax, mx - s2 * nx}, {by, ay, my - s2 * ny}});
    std::vector<int> counts(size * size, 0);
    for (const auto& t : {t1, t2})
      reference::rasterize_triangle(t, size, size, [&](int x, int y, const reference::Barycentric&) {
        ++counts[std::size_t(y) * size + x];
      });
    REQUIRE(*std::max_element(counts.begin(), counts.end()) <= 1);
    for (int k = 0; k <= 1; ++k) {  // the centers P0 and P0 + d lie strictly inside A B
      const int x = int(p0x - 0.5) + k * dx, y = int(p0y - 0.5) + k * dy;
      INFO("trial " << trial << ", edge through pixel (" << x << ", " << y << ")");
      CHECK(counts[std::size_t(y) * size + x] == 1);
      ++on_edge;
    }
  }
  CHECK(on_edge > 700);
}

// ---- near-plane clipping ----------------------------------------------------------------

namespace {

// The expected coverage of a camera-space triangle by ray casting: pixel center (px, py)
// looks along (x', y', 1); it is covered if that ray meets the triangle at depth z >= 1
// (in front of the near plane), uncovered if it misses it or meets it nearer than z = 1.
// Pixels within `eps` of the triangle's edges or of the near plane are left undecided.
struct RayHit {
  bool decided = false, covered = false;
  double z = 0;           // depth of the hit
  std::array<double, 3> weight{};  // barycentrics of the hit in the original triangle
};

RayHit cast(const std::array<Vec3, 3>& t, int px, int py, int width, int height) {
  const double eps = 1e-9;
  const double d[3] = {((px + 0.5) / width - 0.5) * width / height, 0.5 - (py + 0.5) / height, 1.0};
  const double v0[3] = {t[0].x, t[0].y, t[0].z};
  const double e1[3] = {t[1].x - t[0].x, t[1].y - t[0].y, t[1].z - t[0].z};
  const double e2[3] = {t[2].x - t[0].x, t[2].y - t[0].y, t[2].z - t[0].z};
  const auto cross = [](const double* a, const double* b, double* out) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
  };
  const auto dot = [](const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  // Moller-Trumbore: origin + s d = v0 + u e1 + v e2.
  double pv[3], qv[3];
  cross(d, e2, pv);
  const double det = dot(e1, pv);
  RayHit hit;
  if (std::abs(det) < 1e-12) {  // ray parallel to the plane: misses (or grazes: undecided)
    hit.decided = true;
    return hit;
  }
  const double tv[3] = {-v0[0], -v0[1], -v0[2]};
  const double u = dot(tv, pv) / det;
  cross(tv, e1, qv);
  const double v = dot(d, qv) / det;
  const double s = dot(e2, qv) / det;  // the hit's z, since d.z = 1
  hit.z = s;
  hit.weight = {1 - u - v, u, v};
  const double least = std::min({1 - u - v, u, v});
  if (least > eps && s > 1 + eps) {
    hit.decided = hit.covered = true;
  } else if (least < -eps || s < 1 - eps) {
    hit.decided = true;
  }
  return hit;
}

// Orders the corners so that the triangle faces the camera at the origin.
std::array<Vec3, 3> facing_camera(std::array<Vec3, 3> t) {
  const double ax = t[1].x - t[0].x, ay = t[1].y - t[0].y, az = t[1].z - t[0].z;
  const double bx = t[2].x - t[0].x, by = t[2].y - t[0].y, bz = t[2].z - t[0].z;
  const double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
  if (nx * t[0].x + ny * t[0].y + nz * t[0].z > 0) std::swap(t[1], t[2]);
  return t;
}

struct ClipOutcome {
  int covered = 0, expected_covered = 0, undecided = 0;
  ReferenceStats stats;
};

// Renders one triangle (Gouraud, corner illuminations 0.7, 0.6, 0.5 from the corner
// normals and a light from the camera) and checks, pixel by pixel, coverage against the
// ray cast, 1/z against the hit's depth, and the color against the corner illuminations
// interpolated linearly in camera space at the hit point (what the cut must preserve).
ClipOutcome check_clipped(std::array<Vec3, 3> corners, int width = 64, int height = 48) {
  corners = facing_camera(corners);
  TriangleSoup soup;
  soup.add(corners, {Vec3{0, 0, -1}, Vec3{0.6f, 0, -0.8f}, Vec3{0.8f, 0, -0.6f}}, {200, 200, 200});
  Scene s = scene_of({soup.model});
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::directional, 0.5f, {0, 0, -1}}};
  Canvas c(width, height);
  ClipOutcome out;
  REQUIRE(c.render(s, Shading::gouraud, &out.stats).ok());
  const double corner_light[3] = {0.7, 0.6, 0.5};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const RayHit hit = cast(corners, x, y, width, height);
      out.covered += c.covered(x, y);
      if (!hit.decided) {
        ++out.undecided;
        continue;
      }
      INFO("pixel (" << x << ", " << y << "), ray hit at z = " << hit.z);
      CHECK(c.covered(x, y) == hit.covered);
      if (!hit.covered || !c.covered(x, y)) continue;
      ++out.expected_covered;
      CHECK(c.depth_at(x, y) == doctest::Approx(1.0 / hit.z).epsilon(1e-5));
      const double light = hit.weight[0] * corner_light[0] + hit.weight[1] * corner_light[1] +
                           hit.weight[2] * corner_light[2];
      CHECK(std::abs(c.pixel(x, y)[0] - 200 * light) <= 0.5 + 1e-6);
    }
  return out;
}

}  // namespace

TEST_CASE("near plane: one vertex between the camera and the near plane") {
  // The kept part is a quad: two triangles.
  const ClipOutcome r = check_clipped({Vec3{-1.5f, -1, 3}, Vec3{0.25f, 0.75f, 0.5f}, Vec3{1.5f, -0.75f, 2.5f}});
  MESSAGE("one vertex at z = 0.5: " << r.covered << " pixels covered, " << r.undecided << " undecided");
  CHECK(r.stats.triangles_clipped == 1);
  CHECK(r.stats.triangles_rasterized == 2);
  CHECK(r.expected_covered > 200);
  CHECK(r.undecided < 20);
}

TEST_CASE("near plane: two vertices between the camera and the near plane") {
  const ClipOutcome r = check_clipped({Vec3{-0.6f, -0.5f, 0.75f}, Vec3{0.5f, 0.6f, 0.4f}, Vec3{0.5f, -0.5f, 3}});
  MESSAGE("two vertices at z = 0.75, 0.4: " << r.covered << " pixels covered, " << r.undecided << " undecided");
  CHECK(r.stats.triangles_clipped == 1);
  CHECK(r.stats.triangles_rasterized == 1);
  CHECK(r.expected_covered > 100);
  CHECK(r.undecided < 20);
}

TEST_CASE("near plane: vertices behind the camera, and triangles straddling z = 0") {
  SUBCASE("one vertex behind the camera (z = -2), two in front") {
    const ClipOutcome r = check_clipped({Vec3{-1, -0.8f, 3}, Vec3{0.5f, -0.6f, -2}, Vec3{1, 0.7f, 4}});
    MESSAGE("z = 3, -2, 4: " << r.covered << " covered, " << r.undecided << " undecided");
    CHECK(r.stats.triangles_rasterized == 2);
    CHECK(r.expected_covered > 200);
    CHECK(r.undecided < 20);
  }
  SUBCASE("two vertices behind the camera") {
    const ClipOutcome r = check_clipped({Vec3{-3, -0.5f, -1}, Vec3{2, 1.5f, -4}, Vec3{0.25f, -0.25f, 2}});
    MESSAGE("z = -1, -4, 2: " << r.covered << " covered, " << r.undecided << " undecided");
    CHECK(r.stats.triangles_rasterized == 1);
    CHECK(r.expected_covered > 50);
    CHECK(r.undecided < 20);
  }
  SUBCASE("a floor passing under the camera from behind it to far ahead") {
    // y = -0.5 plane, from z = -5 (behind) to z = 20: its near part fills the screen's
    // bottom rows down to the edge, where the cut at z = 1 projects to y' = -0.5.
    const ClipOutcome r = check_clipped({Vec3{-4, -0.5f, -5}, Vec3{4, -0.5f, -5}, Vec3{0, -0.5f, 20}});
    MESSAGE("floor from z = -5 to 20: " << r.covered << " covered, " << r.undecided << " undecided");
    CHECK(r.stats.triangles_clipped == 1);
    CHECK(r.expected_covered > 300);
    CHECK(r.undecided < 40);
  }
  SUBCASE("a vertex exactly on z = 0 and one exactly on the near plane") {
    const ClipOutcome r = check_clipped({Vec3{-1, -0.5f, 0}, Vec3{0.5f, 0.5f, 1}, Vec3{1, -1, 3}});
    MESSAGE("z = 0, 1, 3: " << r.covered << " covered, " << r.undecided << " undecided");
    CHECK(r.expected_covered > 50);
    CHECK(r.undecided < 40);
  }
  SUBCASE("huge screen coordinates: the kept part reaches far beyond the canvas") {
    const ClipOutcome r = check_clipped({Vec3{-500, -400, 1.0001f}, Vec3{600, -300, 1.0002f}, Vec3{0, 500, 1.5f}});
    MESSAGE("vertices projecting ~1e4 canvases away: " << r.covered << " covered");
    CHECK(r.covered == 64 * 48);
  }
}

TEST_CASE("near plane: triangles entirely nearer than z = 1 or behind the camera draw nothing") {
  for (const auto& t : {std::array<Vec3, 3>{Vec3{-1, -1, 0.5f}, Vec3{1, -1, 0.9f}, Vec3{0, 1, 0.99f}},
                        std::array<Vec3, 3>{Vec3{-1, -1, -1}, Vec3{1, -1, -2}, Vec3{0, 1, -3}},
                        std::array<Vec3, 3>{Vec3{-1, -1, -1}, Vec3{1, -1, 0.5f}, Vec3{0, 1, 0}}}) {
    const ClipOutcome r = check_clipped(t);
    CHECK(r.covered == 0);
    CHECK(r.stats.triangles_rasterized == 0);
    CHECK(r.stats.triangles_clipped == 0);
  }
}

TEST_CASE("a triangle whose plane passes through the camera is culled, wherever it lies") {
  // Corners (0,0,0) (the camera), (1,0,2), (0,1,2): <n, v0> = 0 exactly -> culled, not drawn.
  const ClipOutcome r = check_clipped({Vec3{0, 0, 0}, Vec3{1, 0, 2}, Vec3{0, 1, 2}});
  CHECK(r.covered == 0);
  CHECK(r.stats.triangles_culled == 1);
}

TEST_CASE("near plane: a mesh crossing it stays watertight") {
  // A floor y = -0.5 of 8 x 10 quads from z = -2 (behind the camera) to z = 8, x in
  // [-3, 3], each triangle rendered alone: no pixel twice, and every pixel whose ray meets
  // the floor strictly inside it at z > 1 exactly once (the same ray cast as above).
  const int width = 64, height = 48, nx = 8, nz = 10;
  const auto vertex = [](int i, int k) { return Vec3{-3 + 6.0f * i / nx, -0.5f, -2 + 10.0f * k / nz}; };
  std::vector<std::array<Vec3, 3>> triangles;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      triangles.push_back(facing_camera({vertex(i, k), vertex(i + 1, k), vertex(i + 1, k + 1)}));
      triangles.push_back(facing_camera({vertex(i, k), vertex(i + 1, k + 1), vertex(i, k + 1)}));
    }
  const std::vector<int> counts = coverage_counts(triangles, width, height);
  const std::array<Vec3, 3> half_a = {vertex(0, 0), vertex(nx, 0), vertex(nx, nz)};
  const std::array<Vec3, 3> half_b = {vertex(0, 0), vertex(nx, nz), vertex(0, nz)};
  int inside = 0, undecided = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int n = counts[std::size_t(y) * width + x];
      INFO("pixel (" << x << ", " << y << ") covered " << n << " times");
      CHECK(n <= 1);
      const RayHit a = cast(facing_camera(half_a), x, y, width, height);
      const RayHit b = cast(facing_camera(half_b), x, y, width, height);
      if (!a.decided || !b.decided) {
        ++undecided;  // near the floor's outline, its diagonal or the near plane
        continue;
      }
      inside += a.covered || b.covered;
      CHECK(n == (a.covered || b.covered ? 1 : 0));
    }
  MESSAGE("floor mesh crossing the near plane: " << inside << " pixels covered once, " << undecided << " undecided");
  CHECK(inside > 500);
}

// ---- back faces ---------------------------------------------------------------------------

TEST_CASE("back-face culling: the same triangle reversed draws nothing") {
  const std::array<Vec3, 3> front = {Vec3{-1, -1, 3}, Vec3{0, 1, 3}, Vec3{1, -1, 3}};
  for (const bool reversed : {false, true}) {
    TriangleSoup soup;
    soup.add(reversed ? std::array<Vec3, 3>{front[0], front[2], front[1]} : front, kTowardCamera, kWhite);
    Scene s = scene_of({soup.model});
    s.lights = {{LightType::ambient, 1.0f, {}}};
    Canvas c(16, 16);
    ReferenceStats stats;
    REQUIRE(c.render(s, Shading::phong, &stats).ok());
    int covered = 0;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) covered += c.covered(x, y);
    CHECK(stats.triangles_in == 1);
    if (reversed) {
      CHECK(covered == 0);
      CHECK(stats.triangles_culled == 1);
      CHECK(stats.triangles_rasterized == 0);
      CHECK(stats.fragments_shaded == 0);
    } else {
      CHECK(covered > 40);
      CHECK(stats.triangles_culled == 0);
      CHECK(stats.fragments_shaded == std::uint64_t(covered));
    }
  }
}

TEST_CASE("sphere pole triangles (exactly zero area) are culled") {
  // In sphere(8), triangle (i0, i1, i2) of the bottom band has i0 and i2 on the pole ring
  // (one point) and triangle (i0, i0 + divs, i1) of the top band has its last two there.
  const Model sphere = make_sphere(8, {255, 0, 0});
  Model poles = sphere;
  poles.triangles.clear();
  for (int i = 0; i < 8; ++i) {
    poles.triangles.push_back(sphere.triangles[std::size_t(2 * i)]);                // d = 0, first
    poles.triangles.push_back(sphere.triangles[std::size_t(2 * (7 * 8 + i) + 1)]);  // d = 7, second
  }
  for (const Triangle& t : poles.triangles) {
    const Vec3 a = sphere.positions[t.position[0]], b = sphere.positions[t.position[1]],
               c = sphere.positions[t.position[2]];
    const bool two_equal = (a.x == b.x && a.y == b.y && a.z == b.z) || (b.x == c.x && b.y == c.y && b.z == c.z) ||
                           (a.x == c.x && a.y == c.y && a.z == c.z);
    REQUIRE(two_equal);
  }
  Scene s = scene_of({poles});
  // Seen from above and from below, so that either pole cap faces the camera; the sphere
  // stays in the view frustum (|y| <= z / 2 at its pole), or the fast path culls the
  // instance whole before it looks at a triangle.
  for (const float y : {-1.2f, 1.2f}) {
    s.instances[0].position = {0, y, 3};
    s.lights = {{LightType::ambient, 1.0f, {}}};
    Canvas c(32, 32);
    ReferenceStats stats;
    REQUIRE(c.render(s, Shading::flat, &stats).ok());
    CHECK(stats.triangles_in == 16);
    CHECK(stats.triangles_culled == 16);
    CHECK(stats.fragments_shaded == 0);
  }
}

// ---- depth ---------------------------------------------------------------------------------

namespace {

// Two instances of one-triangle models, in the given order, rendered flat with ambient 1.
Canvas render_pair(const std::array<Vec3, 3>& first, Color8 first_color, const std::array<Vec3, 3>& second,
                   Color8 second_color) {
  TriangleSoup a, b;
  a.add(facing_camera(first), kTowardCamera, first_color);
  b.add(facing_camera(second), kTowardCamera, second_color);
  Scene s = scene_of({a.model, b.model});
  s.lights = {{LightType::ambient, 1.0f, {}}};
  Canvas c(32, 32);
  REQUIRE(c.render(s, Shading::flat).ok());
  return c;
}

constexpr Color8 kRed{255, 0, 0}, kBlue{0, 0, 255};

// A triangle covering the canvas center at depth z (the same screen footprint for any z).
std::array<Vec3, 3> centered(double z) {
  return {at_screen(4, 28, z, 32, 32), at_screen(16, 4, z, 32, 32), at_screen(28, 28, z, 32, 32)};
}

}  // namespace

TEST_CASE("depth: the nearer triangle wins in either submission order") {
  const Canvas near_first = render_pair(centered(2), kRed, centered(4), kBlue);
  const Canvas far_first = render_pair(centered(4), kBlue, centered(2), kRed);
  int overlap = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      if (!near_first.covered(x, y)) continue;
      ++overlap;
      INFO("pixel (" << x << ", " << y << ")");
      CHECK(near_first.pixel(x, y)[0] == 255);
      CHECK(far_first.pixel(x, y)[0] == 255);
      CHECK(near_first.id_at(x, y) == 1);
      CHECK(far_first.id_at(x, y) == 2);
      CHECK(near_first.depth_at(x, y) == doctest::Approx(0.5));
      CHECK(far_first.depth_at(x, y) == doctest::Approx(0.5));
    }
  CHECK(overlap > 200);
}

TEST_CASE("depth: at equal depth the first submitted triangle wins") {
  const Canvas red_first = render_pair(centered(3), kRed, centered(3), kBlue);
  const Canvas blue_first = render_pair(centered(3), kBlue, centered(3), kRed);
  int overlap = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      if (!red_first.covered(x, y)) continue;
      ++overlap;
      CHECK(red_first.pixel(x, y)[0] == 255);
      CHECK(blue_first.pixel(x, y)[2] == 255);
      CHECK(red_first.id_at(x, y) == 1);
      CHECK(blue_first.id_at(x, y) == 1);
    }
  CHECK(overlap > 200);
}

TEST_CASE("depth: at equal depth the first submitted wins on narrow triangles too") {
  // Slivers 1 to 16 pixel columns wide at several offsets: the fast path takes a short way
  // through a (triangle, tile) rectangle that fits in one vector (1, 4, 8 or 16 lanes by
  // ISA), with its own depth test; the wide triangles above take the others.
  int checked = 0;
  for (const double width : {0.7, 1.6, 3.6, 7.6, 15.6})
    for (const double x0 : {8.2, 9.3, 13.1}) {
      const std::array<Vec3, 3> sliver = {at_screen(x0, 3, 3, 32, 32), at_screen(x0 + width, 3, 3, 32, 32),
                                          at_screen(x0, 29, 3, 32, 32)};
      const Canvas red_first = render_pair(sliver, kRed, sliver, kBlue);
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          if (!red_first.covered(x, y)) continue;
          ++checked;
          INFO("sliver " << width << " px wide at x " << x0 << ", pixel (" << x << ", " << y << ")");
          CHECK(red_first.pixel(x, y)[0] == 255);
          CHECK(red_first.id_at(x, y) == 1);
        }
    }
  CHECK(checked > 300);
}

TEST_CASE("depth: interpenetrating triangles, the nearer surface at each pixel") {
  // One upright at z = 3, one tilted from z = 1.5 (left) to z = 5 (right): they cross at
  // about the middle. The visible instance at each pixel must be the one the ray meets first.
  const std::array<Vec3, 3> upright = centered(3);
  const std::array<Vec3, 3> tilted = {at_screen(2, 26, 1.5, 32, 32), at_screen(16, 2, 3, 32, 32),
                                      at_screen(30, 26, 5, 32, 32)};
  const Canvas c = render_pair(upright, kRed, tilted, kBlue);
  int checked = 0, red = 0, blue = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const RayHit a = cast(facing_camera(upright), x, y, 32, 32), b = cast(facing_camera(tilted), x, y, 32, 32);
      if (!a.decided || !b.decided || !a.covered || !b.covered || std::abs(a.z - b.z) < 1e-6) continue;
      ++checked;
      INFO("pixel (" << x << ", " << y << "): upright z " << a.z << ", tilted z " << b.z);
      CHECK(c.id_at(x, y) == (a.z < b.z ? 1u : 2u));
      (a.z < b.z ? red : blue)++;
    }
  MESSAGE("interpenetrating: " << checked << " pixels in both, nearer upright " << red << ", nearer tilted " << blue);
  CHECK(red > 20);
  CHECK(blue > 20);
}

// ---- clearing and arguments ---------------------------------------------------------------

TEST_CASE("clears to the background with alpha 0, depth 0 and id 0, and respects the pitch") {
  TriangleSoup soup;
  soup.add(centered(3), kTowardCamera, kWhite);
  Scene s = scene_of({soup.model});
  s.background = {10, 20, 30};
  s.lights = {{LightType::ambient, 1.0f, {}}};
  const int w = 32, h = 32, pitch = 4 * w + 12;
  std::vector<std::uint8_t> rgba(std::size_t(pitch) * h, 0xAB);
  std::vector<float> depth(std::size_t(w) * h, 7.0f);
  std::vector<std::uint32_t> ids(std::size_t(w + 3) * h, 99);
  REQUIRE(render_views(s, Shading::gouraud, ColorView{rgba.data(), w, h, pitch}, DepthView{depth.data(), w, h, w},
                       IdView{ids.data(), w, h, w + 3}, nullptr)
              .ok());
  int background = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &rgba[std::size_t(y) * pitch + 4 * x];
      if (p[3] == 255) {
        CHECK(ids[std::size_t(y) * (w + 3) + x] == 1);
        continue;
      }
      ++background;
      CHECK(p[3] == 0);
      CHECK(p[0] == 10);
      CHECK(p[1] == 20);
      CHECK(p[2] == 30);
      CHECK(depth[std::size_t(y) * w + x] == 0.0f);
      CHECK(ids[std::size_t(y) * (w + 3) + x] == 0);
    }
    for (int b = 4 * w; b < pitch; ++b) CHECK(rgba[std::size_t(y) * pitch + b] == 0xAB);  // padding untouched
    for (int x = w; x < w + 3; ++x) CHECK(ids[std::size_t(y) * (w + 3) + x] == 99);
  }
  CHECK(background > 100);
}

TEST_CASE("bad views and bad scenes are refused with a clear status") {
  TriangleSoup soup;
  soup.add(centered(3), kTowardCamera, kWhite);
  Scene s = scene_of({soup.model});
  std::vector<std::uint8_t> rgba(16 * 16 * 4);
  std::vector<float> depth(16 * 16);
  std::vector<std::uint32_t> ids(16 * 16);
  const ColorView good{rgba.data(), 16, 16, 64};
  // Every renderer checks views with the same check_views(), so all three say the same.
  std::unique_ptr<facet::Renderer> fast;
  facet::RendererSettings small;
  small.max_width = small.max_height = 64;
  small.threads = 1;
  small.bin_budget_bytes = std::size_t(1) << 20;
  REQUIRE(facet::Renderer::create(small, fast).ok());
  const auto refused = [&](const ColorView& c, const DepthView& d, const IdView& i, const char* message) {
    const Status st = render_reference(s, Shading::flat, c, d, i);
    CHECK(st.code == StatusCode::invalid_argument);
    CHECK(st.message == message);
    const Status traced = facet::raytrace(s, {}, c, d, i);
    CHECK(traced.code == StatusCode::invalid_argument);
    CHECK(traced.message == message);
    const Status rendered = fast->render(s, Shading::flat, c, d, i);
    CHECK(rendered.code == StatusCode::invalid_argument);
    CHECK(rendered.message == message);
  };
  refused({nullptr, 16, 16, 64}, {}, {}, "color view has no pixels");
  refused({rgba.data(), 0, 16, 64}, {}, {}, "color view size must be positive, got 0x16");
  refused({rgba.data(), 16, -1, 64}, {}, {}, "color view size must be positive, got 16x-1");
  refused({rgba.data(), 16, 16, 60}, {}, {}, "color view pitch 60 bytes is less than 4 * width = 64");
  refused(good, {depth.data(), 16, 8, 16}, {}, "depth view is 16x8, color view is 16x16");
  refused(good, {depth.data(), 16, 16, 15}, {}, "depth view pitch 15 floats is less than its width 16");
  refused(good, {}, {ids.data(), 8, 16, 16}, "id view is 8x16, color view is 16x16");
  refused(good, {}, {ids.data(), 16, 16, 4}, "id view pitch 4 elements is less than its width 16");
  CHECK(render_reference(s, Shading::flat, good, {depth.data(), 16, 16, 16}, {ids.data(), 16, 16, 16}).ok());

  s.instances[0].model = 3;  // no such model
  const Status st = render_reference(s, Shading::flat, good);
  CHECK(st.code == StatusCode::invalid_scene);
  CHECK_FALSE(st.message.empty());
}
