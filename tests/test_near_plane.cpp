// Corners on and a hair in front of the near plane z = 1 (docs/design.md section 1): the
// fast path against the reference rasterizer, every mode and every ISA the CPU has, with
// the bars of tests/test_fast_accuracy.cpp (coverage, within 1 level, at most 4 levels).
// A corner exactly on z = 1 whose neighbour is behind it made the near clip emit the
// corner twice: the fast path built its planes from a zero-area first triple and dropped
// the triangle, the reference rasterized a zero-area piece. A corner one ulp in front of
// the plane gave the fast path ill-conditioned planes (Gouraud 24 levels off).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "facet/builtin_scenes.hpp"
#include "facet/reference.hpp"
#include "reference_test_helpers.hpp"
#include "support/describe.hpp"
#include "support/screen_meshes.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::kIsas;
using facet::test::name;
using facet::test::render_fast;
using facet::test::scene_of;
using facet::test::TriangleSoup;

namespace {

constexpr int kWidth = 256, kHeight = 192;
constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
// The bars of tests/test_fast_accuracy.cpp.
constexpr double kMinShareWithin1 = 0.999;
constexpr int kMaxAbsError = 4;

// Whether the triangle faces the camera at the origin (docs/design.md section 1).
bool faces_camera(const std::array<Vec3, 3>& t) {
  const double ax = t[1].x - t[0].x, ay = t[1].y - t[0].y, az = t[1].z - t[0].z;
  const double bx = t[2].x - t[0].x, by = t[2].y - t[0].y, bz = t[2].z - t[0].z;
  const double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
  return nx * t[0].x + ny * t[0].y + nz * t[0].z < 0;
}

// A behind the camera's near plane, B at depth `zb` (on the plane or just in front), C far.
// `mirror` negates x, which reverses the facing, so the corners are put in the order that
// faces the camera: with mirror false B follows A in winding order, with mirror true it
// precedes it. `rotation` starts the triangle at another corner (the clip walks from
// corner 0).
Scene near_triangle(float zb, bool mirror, int rotation) {
  const float s = mirror ? -1.0f : 1.0f;
  std::array<Vec3, 3> p = {Vec3{s * 0.5f, -0.4f, 0.5f}, Vec3{s * 0.2f, 0.1f, zb}, Vec3{s * -1.5f, -1.0f, 4.0f}};
  std::array<Vec3, 3> n = {Vec3{0.3f, 0, -1}, Vec3{0, 0.5f, -1}, Vec3{-0.6f, -0.2f, -1}};
  if (!faces_camera(p)) std::swap(p[1], p[2]), std::swap(n[1], n[2]);
  std::rotate(p.begin(), p.begin() + rotation, p.end());
  std::rotate(n.begin(), n.begin() + rotation, n.end());
  TriangleSoup soup;
  soup.add(p, n, {230, 200, 170});
  Scene scene = scene_of({soup.model}, 30);
  scene.width = kWidth, scene.height = kHeight;
  scene.lights = {{LightType::ambient, 0.15f, {}}, {LightType::point, 0.7f, {-0.5f, 0.5f, 0.2f}}};
  return scene;
}

struct Agreement {
  int covered_reference = 0, covered_both = 0, coverage_mismatch = 0, off_silhouette = 0;
  int within_1 = 0, max_error = 0;
};

// Coverage and color of `fast` against `ref`; a coverage mismatch is off the silhouette
// when no 3x3 neighbour of the reference's pixel differs from it in coverage.
Agreement compare(const FrameBuffers& ref, const FrameBuffers& fast) {
  Agreement a;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const bool r = ref.covered(x, y), f = fast.covered(x, y);
      a.covered_reference += r;
      if (r != f) {
        ++a.coverage_mismatch;
        bool silhouette = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u >= 0 && v >= 0 && u < kWidth && v < kHeight && ref.covered(u, v) != r) silhouette = true;
          }
        a.off_silhouette += !silhouette;
        continue;
      }
      if (!r) continue;
      ++a.covered_both;
      const auto p = ref.pixel(x, y), q = fast.pixel(x, y);
      int e = 0;
      for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(p[k] - q[k]));
      a.within_1 += e <= 1;
      a.max_error = std::max(a.max_error, e);
    }
  return a;
}

void check_against_reference(float zb) {
  int worst_mismatch = 0, worst_error = 0, cells = 0;
  double worst_share = 1;
  for (const bool mirror : {false, true})
    for (int rotation = 0; rotation < 3; ++rotation)
      for (const Shading mode : kModes) {
        const Scene scene = near_triangle(zb, mirror, rotation);
        REQUIRE(validate(scene).ok());
        FrameBuffers ref(kWidth, kHeight);
        ReferenceStats ref_stats;
        const Status st = render_reference(scene, mode, ref.color_view(), ref.depth_view(), ref.id_view(), &ref_stats);
        REQUIRE_MESSAGE(st.ok(), describe(st));
        // The kept part is a triangle (B on the plane) or a quad with one sliver piece.
        CHECK(ref_stats.triangles_clipped == 1);
        if (zb == 1.0f) CHECK(ref_stats.triangles_rasterized == 1);
        for (const Isa isa : kIsas) {
          if (!isa_supported(isa)) continue;
          FrameBuffers fast(kWidth, kHeight);
          FrameStats stats;
          const Status fs = render_fast(scene, mode, isa, fast, &stats);
          REQUIRE_MESSAGE(fs.ok(), describe(fs));
          const Agreement a = compare(ref, fast);
          char label[256];
          std::snprintf(label, sizeof label,
                        "z_B = %.9g%s, rotation %d, %s, isa %s: reference covers %d, mismatch %d (%d off the "
                        "silhouette), within 1 %d of %d, max error %d",
                        double(zb), mirror ? ", mirrored" : "", rotation, to_string(mode), to_string(isa),
                        a.covered_reference, a.coverage_mismatch, a.off_silhouette, a.within_1, a.covered_both,
                        a.max_error);
          INFO(std::string(label));
          CHECK(a.covered_reference > 4000);
          CHECK(stats.triangles_clipped == 1);
          // Coverage: the bar is 0.01% of covered pixels; against one triangle's outline of
          // unsnapped cut points a pixel center can be within the 1/512 px snap of an edge,
          // so up to 2 pixels on the reference's silhouette are allowed, none elsewhere.
          CHECK(a.off_silhouette == 0);
          CHECK(a.coverage_mismatch <= std::max(2, int(1e-4 * a.covered_reference)));
          CHECK(a.within_1 >= kMinShareWithin1 * a.covered_both);
          CHECK(a.max_error <= kMaxAbsError);
          ++cells;
          worst_mismatch = std::max(worst_mismatch, a.coverage_mismatch);
          worst_error = std::max(worst_error, a.max_error);
          worst_share = std::min(worst_share, double(a.within_1) / std::max(1, a.covered_both));
        }
      }
  char summary[200];
  std::snprintf(summary, sizeof summary,
                "z_B = %.9g: %d cells (windings x rotations x modes x ISAs), worst coverage mismatch %d px, "
                "worst share within 1 level %.5f, worst error %d levels",
                double(zb), cells, worst_mismatch, worst_share, worst_error);
  MESSAGE(std::string(summary));
}

}  // namespace

TEST_CASE("near plane: a corner exactly on z = 1 next to one behind the camera") { check_against_reference(1.0f); }

TEST_CASE("near plane: a corner one ulp in front of z = 1 next to one behind the camera") {
  check_against_reference(std::nextafter(1.0f, 2.0f));
  check_against_reference(1.0f + 4 * std::numeric_limits<float>::epsilon());
}

// The camera inside a closed mesh: a sphere of radius 5 around the camera, faces turned
// inward, lit by a point light inside it. Every pixel is covered, most triangles at the
// sides cross the near plane, and the fast path must match the reference with the bars of
// tests/test_fast_accuracy.cpp: coverage identical, at least 99.9% of pixels within 1
// level, and none more than 4 levels off the reference's 3x3 neighbourhood (flat
// triangles' colours jump at their shared edges, where a pixel centre within the snap of
// an edge may fall to the other triangle).
TEST_CASE("camera inside a closed mesh: the fast path matches the reference, every mode and ISA") {
  Scene scene = scene_of({facet::test::inward_sphere(24)}, 20);
  scene.instances[0].scale = 5;
  scene.width = kWidth, scene.height = kHeight;
  scene.lights = {{LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {1.0f, 1.5f, 2.0f}},
                  {LightType::directional, 0.2f, {0.3f, -1.0f, 0.4f}}};
  REQUIRE(validate(scene).ok());
  for (const Shading mode : kModes) {
    FrameBuffers ref(kWidth, kHeight);
    ReferenceStats ref_stats;
    REQUIRE(render_reference(scene, mode, ref.color_view(), ref.depth_view(), ref.id_view(), &ref_stats).ok());
    CHECK(ref_stats.triangles_clipped > 0);
    for (const Isa isa : kIsas) {
      if (!isa_supported(isa)) continue;
      FrameBuffers fast(kWidth, kHeight);
      FrameStats stats;
      REQUIRE(render_fast(scene, mode, isa, fast, &stats).ok());
      int covered = 0, mismatch = 0, within_1 = 0, worst = 0;
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          covered += ref.covered(x, y);
          if (ref.covered(x, y) != fast.covered(x, y)) {
            ++mismatch;
            continue;
          }
          const auto q = fast.pixel(x, y);
          auto error_to = [&](int u, int v) {
            const auto p = ref.pixel(u, v);
            int e = 0;
            for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(p[k] - q[k]));
            return e;
          };
          within_1 += error_to(x, y) <= 1;
          int nearest = error_to(x, y);
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int u = x + dx, v = y + dy;
              if (u >= 0 && v >= 0 && u < kWidth && v < kHeight) nearest = std::min(nearest, error_to(u, v));
            }
          worst = std::max(worst, nearest);
        }
      INFO(std::string(to_string(mode)), " isa ", std::string(to_string(isa)), ": ", covered, " covered, mismatch ", mismatch, ", within 1 ",
           within_1, ", worst (3x3) ", worst, ", clipped ", stats.triangles_clipped);
      CHECK(covered == kWidth * kHeight);
      CHECK(stats.triangles_clipped > 0);
      CHECK(mismatch == 0);
      CHECK(within_1 >= kMinShareWithin1 * covered);
      CHECK(worst <= kMaxAbsError);
    }
  }
}
