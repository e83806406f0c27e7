// Differential testing (docs/design.md section 5): seeded random scenes
// (tests/support/random_scene.hpp: jittered and pixel-aligned grid meshes, sub-pixel
// meshes, slivers and fans, corners behind and on the near plane, spheres, cubes and
// random triangles under random cameras, exact depth ties, canvases from 1x1 to 159x159)
// rendered by the reference rasterizer and by the fast path at every ISA this CPU has.
//
// The bars are those of tests/test_fast_accuracy.cpp and tests/test_near_plane.cpp, in the
// form a small random image needs. Snapping (1/256 px) moves an edge by up to 1/512 px
// against the unsnapped reference, so a pixel center that close to an edge may fall on
// its other side; what that can do is bounded, everything else is not allowed:
//   - no hole: a pixel the reference covers, with its whole 3x3 neighbourhood, that the
//     fast path leaves empty (the canvas border counts as an edge);
//   - coverage mismatches plus visibility flips (a pixel more than kMaxAbsError off the
//     reference's 3x3 neighbourhood where the ids differ or the reference has an edge) at
//     most kMaxEdgeFlipShare of the reference's edge pixels, or kSmallImageAllowance. A
//     stray pixel (covered by the fast path where the reference's neighbourhood is empty)
//     counts here: a sliver or sub-pixel triangle can pass that close to a lone center;
//   - at least 99.9% of the pixels covered in both within 1 level of the reference's 3x3
//     neighbourhood (kThinCanvasOver1Share on canvases 1 or 2 pixels on a side), and no
//     pixel but a visibility flip more than kMaxAbsError off it;
//   - `aligned` scenes, whose corners are exact in float and on half pixels (many pixel
//     centers lie exactly on edges and nothing is rounded): coverage and ids identical;
//   - exact depth ties (a second instance repeating the first's geometry): the second
//     instance wins no pixel, in either renderer.
// Across ISAs (each against the scalar build): coverage and ids identical, colors within
// kMaxIsaColorDifference, 1/z within kMaxIsaDepthRelative; in curved frames the pixels at
// an id edge over that color bar or with another coverage or id (a sphere patch's grazing
// rays, isa_difference) at most as many as the coverage bar allows, kMaxEdgeFlipShare of
// those edge pixels (kSmallImageAllowance at least).
//
// FACET_DIFF_SEEDS=N runs seeds 0..N-1 (default kDefaultSeeds, fewer in sanitizer builds);
// FACET_DIFF_SEED=S runs seed S alone and prints its scene. A failing seed prints its
// scene and the command that replays it.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "reference_test_helpers.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/random_scene.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::kIsas;
using facet::test::RandomScene;
using facet::test::SceneKind;

namespace {

constexpr int kDefaultSeeds = 20000;
constexpr int kDefaultSeedsSanitized = 2000;
constexpr int kMaxCanvas = 160;  // random_scene.hpp draws canvases up to this side
// The bars of tests/test_fast_accuracy.cpp.
constexpr double kMinShareWithin1 = 0.999;
constexpr int kMaxAbsError = 4;
constexpr double kMaxEdgeFlipShare = 0.02;
// Pixels a small image may have over a share bar (0.1% of 1000 pixels is 1).
constexpr long kSmallImageAllowance = 4;
constexpr double kThinCanvasOver1Share = 0.1;
// Across ISAs: FMA against two roundings and different 1/sqrt estimates
// (docs/design.md section 10). Measured over 30,000 seeds: colors 1 level, 1/z 1.2e-4
// relative (largest on slivers, whose steep 1/z planes are stepped in float).
constexpr int kMaxIsaColorDifference = 1;
constexpr double kMaxIsaDepthRelative = 1e-3;

struct Agreement {
  long covered_reference = 0, edges = 0, mismatch = 0, holes = 0, strays = 0;
  long common = 0, flips = 0, over_1 = 0, id_mismatch = 0;
  int max_error = 0, max_error_neighbourhood = 0, max_shading_error = 0;
};

int channel_error(const FrameBuffers& a, int ax, int ay, const FrameBuffers& b, int bx, int by) {
  const auto p = a.pixel(ax, ay), q = b.pixel(bx, by);
  int e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(p[k] - q[k]));
  return e;
}

// Whether the reference has an edge at (x, y): a 3x3 neighbour that differs in coverage,
// in id, or by more than kMaxAbsError in color.
// A pixel on the canvas border counts as an edge: its neighbourhood is cut off, and what
// lies beyond is unknown.
bool reference_edge(const FrameBuffers& ref, int x, int y) {
  if (x == 0 || y == 0 || x == ref.width - 1 || y == ref.height - 1) return true;
  const bool r = ref.covered(x, y);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= ref.width || v >= ref.height) continue;
      if (ref.covered(u, v) != r) return true;
      if (r && (ref.id_at(u, v) != ref.id_at(x, y) || channel_error(ref, u, v, ref, x, y) > kMaxAbsError)) return true;
    }
  return false;
}

// `fast` against `ref`. Coverage: a mismatch away from any reference edge is a hole (the
// reference covers it) or a stray pixel. Color, for pixels covered in both: the error
// against the closest of the reference's covered 3x3 neighbours (the pixel included); a
// pixel more than kMaxAbsError off that way is a visibility flip when the ids differ or
// the reference has an edge there (snapping moved an edge across its center), and a
// shading error otherwise.
Agreement compare(const FrameBuffers& ref, const FrameBuffers& fast) {
  Agreement a;
  const int w = ref.width, h = ref.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool r = ref.covered(x, y), f = fast.covered(x, y);
      const bool edge = reference_edge(ref, x, y);
      a.covered_reference += r;
      a.edges += edge;
      if (r != f) {
        ++a.mismatch;
        a.holes += r && !edge;
        a.strays += f && !edge;
        continue;
      }
      if (!r) continue;
      ++a.common;
      const bool other_id = ref.id_at(x, y) != fast.id_at(x, y);
      a.id_mismatch += other_id;
      const int e = channel_error(ref, x, y, fast, x, y);
      a.max_error = std::max(a.max_error, e);
      int nearest = e;
      for (int dy = -1; dy <= 1 && nearest > 0; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u >= 0 && v >= 0 && u < w && v < h && ref.covered(u, v))
            nearest = std::min(nearest, channel_error(ref, u, v, fast, x, y));
        }
      a.max_error_neighbourhood = std::max(a.max_error_neighbourhood, nearest);
      if (nearest > kMaxAbsError && (other_id || edge)) {
        ++a.flips;
        continue;
      }
      a.max_shading_error = std::max(a.max_shading_error, nearest);
      a.over_1 += nearest > 1;
    }
  return a;
}

// Pixels of `img` showing instance 2 (the twin of instance 0 in a depth-tie scene).
long twin_pixels(const FrameBuffers& img) {
  long n = 0;
  for (const std::uint32_t id : img.ids) n += id == 2;
  return n;
}

// Whether (x, y) of `img` has a 3x3 neighbour with another id (the canvas border counts).
bool id_edge(const FrameBuffers& img, int x, int y) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= img.width || v >= img.height || img.id_at(u, v) != img.id_at(x, y)) return true;
    }
  return false;
}

// The cross-ISA difference of `b` against `a` (the scalar build). Curved frames
// (`silhouettes_apart`): where a view ray grazes a sphere patch, its hit moves by the
// square root of the rounding (the root of b^2 - a q near 0), and the ISAs' float
// arithmetic (fused or not, the root's estimate or IEEE) rounds differently, so there a
// pixel's color can differ by more than elsewhere, and rarely its coverage or id. Those
// pixels, at an id edge of `a`, are counted apart (silhouette_over: color over the bar,
// coverage or id different); `coverage`, `ids` and `color` are over the others.
struct IsaDifference {
  long coverage = 0, ids = 0, edges = 0, silhouette_over = 0;
  int color = 0;
  double depth_relative = 0;
};

IsaDifference isa_difference(const FrameBuffers& a, const FrameBuffers& b, bool silhouettes_apart) {
  IsaDifference d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool apart = silhouettes_apart && id_edge(a, x, y);
      d.edges += apart;
      if (a.covered(x, y) != b.covered(x, y)) {
        ++(apart ? d.silhouette_over : d.coverage);
        continue;
      }
      if (!a.covered(x, y)) continue;
      const int e = channel_error(a, x, y, b, x, y);
      if (apart) {
        d.silhouette_over += a.id_at(x, y) != b.id_at(x, y) || e > kMaxIsaColorDifference;
      } else {
        d.ids += a.id_at(x, y) != b.id_at(x, y);
        d.color = std::max(d.color, e);
      }
      const double za = a.depth_at(x, y), zb = b.depth_at(x, y);
      d.depth_relative = std::max(d.depth_relative, std::fabs(za - zb) / std::max(std::fabs(za), 1e-30));
    }
  return d;
}

std::string figures(const Agreement& a) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "reference covers %ld (edge pixels %ld); coverage mismatch %ld (holes %ld, strays %ld); common %ld, "
                "visibility flips %ld, over 1 level %ld, max error %d (3x3: %d; shading, flips left out: %d), ids "
                "differ %ld",
                a.covered_reference, a.edges, a.mismatch, a.holes, a.strays, a.common, a.flips, a.over_1, a.max_error,
                a.max_error_neighbourhood, a.max_shading_error, a.id_mismatch);
  return buf;
}

// A canvas 1 or 2 pixels on a side: one pixel spans the whole viewport across, so a
// neighbouring triangle that snapping puts on a pixel center is rarely in the reference's
// (cut-off) neighbourhood; there the within-1 bar is kThinCanvasOver1Share.
bool thin_canvas(const Scene& s) { return s.width <= 2 || s.height <= 2; }

// Whether `a` meets the bars; `why` names the first one it misses.
bool meets_bar(const RandomScene& rs, const Agreement& a, std::string& why) {
  const long allowed_flips = std::max<long>(kSmallImageAllowance, long(kMaxEdgeFlipShare * double(a.edges)));
  const double over_1_share = thin_canvas(rs.scene) ? kThinCanvasOver1Share : 1 - kMinShareWithin1;
  const long allowed_over_1 = std::max<long>(kSmallImageAllowance, long(over_1_share * double(a.common)));
  if (a.holes != 0) return why = "hole: a pixel inside the reference's coverage is not covered", false;
  if (a.mismatch + a.flips > allowed_flips)
    return why = "coverage mismatches and visibility flips above the bar", false;
  if (a.over_1 > allowed_over_1) return why = "share within 1 level below 99.9%", false;
  if (a.max_shading_error > kMaxAbsError) return why = "shading more than 4 levels off (3x3)", false;
  if (rs.kind == SceneKind::aligned && (a.mismatch != 0 || a.id_mismatch != 0))
    return why = "aligned scene: coverage or ids not identical", false;
  return true;
}

std::unique_ptr<Renderer> make_renderer(Isa isa) {
  RendererSettings settings;
  settings.max_width = kMaxCanvas, settings.max_height = kMaxCanvas;
  settings.threads = 1;
  settings.isa = isa;
  settings.bin_budget_bytes = std::size_t(4) << 20;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(settings, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create: ", describe(st));
  return r;
}

struct Totals {
  long scenes = 0, pixels = 0, compared = 0, mismatch = 0, flips = 0, over_1 = 0, failures = 0;
  int worst_error = 0, worst_error_neighbourhood = 0, worst_shading_error = 0;
  double worst_mismatch_share = 0;  // of the silhouette
  std::uint64_t worst_mismatch_seed = 0, worst_error_seed = 0;
  std::map<std::string, long> kinds;
  IsaDifference isa;  // the largest over all seeds
};

}  // namespace

TEST_CASE("fast path matches the reference on random scenes, at every ISA") {
  const char* one = std::getenv("FACET_DIFF_SEED");
  const char* many = std::getenv("FACET_DIFF_SEEDS");
  std::uint64_t first = 0, count = facet::test::kSanitized ? kDefaultSeedsSanitized : kDefaultSeeds;
  if (one) first = std::strtoull(one, nullptr, 10), count = 1;
  else if (many) count = std::strtoull(many, nullptr, 10);

  std::vector<Isa> isas;
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const Isa isa : kIsas)
    if (isa_supported(isa)) isas.push_back(isa), renderers.push_back(make_renderer(isa));

  Totals t;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    const RandomScene rs = facet::test::make_random_scene(seed);
    const Scene& scene = rs.scene;
    const std::string replay = "replay: FACET_DIFF_SEED=" + std::to_string(seed) + " build/test_differential";
    if (one) MESSAGE("seed ", seed, ": ", rs.summary());
    const Status valid = validate(scene);
    if (!valid.ok()) {
      ++t.failures;
      FAIL_CHECK("seed ", seed, ": scene fails validate(): ", describe(valid), "\n", rs.summary(), replay);
      continue;
    }
    FrameBuffers ref(scene.width, scene.height);
    const Status rst = render_reference(scene, rs.shading, ref.color_view(), ref.depth_view(), ref.id_view());
    REQUIRE_MESSAGE(rst.ok(), "seed ", seed, ": render_reference: ", describe(rst));
    ++t.scenes;
    ++t.kinds[facet::test::to_string(rs.kind)];
    t.pixels += long(scene.width) * scene.height;

    std::vector<FrameBuffers> outputs;
    std::string report;
    bool ok = true;
    if (rs.depth_tie && twin_pixels(ref) != 0)
      ok = false,
      report += "reference: the second of two tied instances wins " + std::to_string(twin_pixels(ref)) + " px\n";
    for (std::size_t k = 0; k < isas.size(); ++k) {
      FrameBuffers out(scene.width, scene.height);
      const Status fs = renderers[k]->render(scene, rs.shading, out.color_view(), out.depth_view(), out.id_view());
      REQUIRE_MESSAGE(fs.ok(), "seed ", seed, ": Renderer::render: ", describe(fs));
      const Agreement a = compare(ref, out);
      std::string why;
      if (!meets_bar(rs, a, why))
        ok = false, report += to_string(isas[k]) + std::string(": ") + why + ": " + figures(a) + "\n";
      if (rs.depth_tie && twin_pixels(out) != 0)
        ok = false, report += to_string(isas[k]) + std::string(": the second of two tied instances wins ") +
                              std::to_string(twin_pixels(out)) + " px\n";
      if (one) MESSAGE(to_string(isas[k]), ": ", figures(a));
      t.compared += a.common;
      t.mismatch += a.mismatch;
      t.over_1 += a.over_1;
      t.flips += a.flips;
      if (a.max_shading_error > t.worst_shading_error) t.worst_error_seed = seed;
      t.worst_error = std::max(t.worst_error, a.max_error);
      t.worst_error_neighbourhood = std::max(t.worst_error_neighbourhood, a.max_error_neighbourhood);
      t.worst_shading_error = std::max(t.worst_shading_error, a.max_shading_error);
      const double share = a.edges ? double(a.mismatch + a.flips) / double(a.edges) : 0;
      if (share > t.worst_mismatch_share) t.worst_mismatch_share = share, t.worst_mismatch_seed = seed;
      outputs.push_back(std::move(out));
    }
    for (std::size_t k = 1; k < outputs.size(); ++k) {
      const IsaDifference d = isa_difference(outputs[0], outputs[k], rs.shading == Shading::curved);
      t.isa.coverage = std::max(t.isa.coverage, d.coverage);
      t.isa.ids = std::max(t.isa.ids, d.ids);
      t.isa.color = std::max(t.isa.color, d.color);
      t.isa.silhouette_over += d.silhouette_over;
      t.isa.depth_relative = std::max(t.isa.depth_relative, d.depth_relative);
      const long silhouette_allowed = std::max<long>(kSmallImageAllowance, long(kMaxEdgeFlipShare * double(d.edges)));
      if (d.coverage != 0 || d.ids != 0 || d.color > kMaxIsaColorDifference ||
          d.silhouette_over > silhouette_allowed || d.depth_relative > kMaxIsaDepthRelative) {
        ok = false;
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "%s vs %s: coverage differs at %ld px, ids at %ld, color by %d, curved silhouette pixels over "
                      "%d levels or of another coverage or id %ld, 1/z by %.3g\n",
                      to_string(isas[k]), to_string(isas[0]), d.coverage, d.ids, d.color, kMaxIsaColorDifference,
                      d.silhouette_over, d.depth_relative);
        report += buf;
      }
    }
    if (!ok) {
      ++t.failures;
      if (t.failures <= 10) FAIL_CHECK("seed ", seed, ": ", rs.summary(), report, replay);
      else FAIL_CHECK("seed ", seed, " fails (details left out after 10 failures); ", replay);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string kinds;
  for (const auto& [k, n] : t.kinds) kinds += " " + k + " " + std::to_string(n);
  char buf[900];
  std::snprintf(buf, sizeof buf,
                "%ld scenes (seeds %llu..%llu;%s), %ld canvas pixels, %zu ISAs, %ld covered pixels compared "
                "(summed over ISAs) in %.1f s;\ncoverage mismatches %ld and visibility flips %ld in all, worst %.2f%% "
                "of the edge pixels "
                "(seed %llu); pixels over 1 level (3x3) %ld; worst error %d strict, %d against the 3x3 neighbourhood, "
                "%d leaving out flips (seed %llu);\nacross ISAs vs scalar: coverage %ld px, ids %ld px, color %d "
                "levels (curved silhouette pixels over it or of another coverage or id: %ld in all), 1/z %.3g "
                "relative (largest over all scenes); %ld failing seeds",
                t.scenes, static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + count - 1),
                kinds.c_str(), t.pixels, isas.size(), t.compared, seconds, t.mismatch, t.flips,
                100 * t.worst_mismatch_share, static_cast<unsigned long long>(t.worst_mismatch_seed), t.over_1,
                t.worst_error, t.worst_error_neighbourhood, t.worst_shading_error,
                static_cast<unsigned long long>(t.worst_error_seed), t.isa.coverage, t.isa.ids, t.isa.color,
                t.isa.silhouette_over, t.isa.depth_relative, t.failures);
  MESSAGE(std::string(buf));
  CHECK(t.failures == 0);
}
