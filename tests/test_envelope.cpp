// The supported numeric envelope (docs/design.md section 12, include/facet/scene.hpp):
// validate() refuses what lies outside it with a message naming the object and field, and
// at its edges the fast path (every ISA the CPU has) agrees with the reference within the
// bars of tests/test_fast_accuracy.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "facet/reference.hpp"
#include "reference_test_helpers.hpp"
#include "support/describe.hpp"

using namespace facet;
using facet::test::at_screen;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::kIsas;
using facet::test::name;
using facet::test::render_fast;
using facet::test::scene_of;
using facet::test::TriangleSoup;

namespace {

constexpr int kSize = 64;
constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

// A front-facing triangle over most of the canvas at z 3 to 4, normals fanned toward the
// camera, ambient and a point light.
Scene triangle_scene() {
  TriangleSoup soup;
  soup.add({at_screen(4, 60, 3, kSize, kSize), at_screen(32, 3, 3.5, kSize, kSize), at_screen(61, 50, 4, kSize, kSize)},
           {Vec3{0, 0, -1}, Vec3{0.6f, 0, -0.8f}, Vec3{0, 0.6f, -0.8f}}, {200, 0, 100});
  Scene s = scene_of({soup.model}, 10);
  s.width = s.height = kSize;
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {1, 2, -1}}};
  return s;
}

// Reference and fast path at every supported ISA agree: coverage differs only on the
// reference's silhouette and on at most 2 pixels (the snap), colors within 1 level on
// 99.9% and within 4 everywhere. Returns the reference's covered pixels.
int check_fast_matches_reference(const Scene& scene, Shading mode) {
  REQUIRE_MESSAGE(validate(scene).ok(), describe(validate(scene)));
  FrameBuffers ref(kSize, kSize);
  REQUIRE(render_reference(scene, mode, ref.color_view(), ref.depth_view(), ref.id_view()).ok());
  int covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) covered += ref.covered(x, y);
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    FrameBuffers fast(kSize, kSize);
    REQUIRE(render_fast(scene, mode, isa, fast).ok());
    int mismatch = 0, both = 0, within_1 = 0, worst = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        if (ref.covered(x, y) != fast.covered(x, y)) {
          ++mismatch;
          continue;
        }
        if (!ref.covered(x, y)) continue;
        ++both;
        const auto p = ref.pixel(x, y), q = fast.pixel(x, y);
        int e = 0;
        for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(p[k] - q[k]));
        within_1 += e <= 1;
        worst = std::max(worst, e);
      }
    INFO(name(mode) << ", isa " << name(isa) << ": reference covers " << covered << ", mismatch " << mismatch
                    << ", within 1 level " << within_1 << " of " << both << ", worst " << worst);
    CHECK(mismatch <= 2);
    CHECK(within_1 >= 0.999 * both);
    CHECK(worst <= 4);
  }
  return covered;
}

void check_refused(const Scene& s, const std::string& message) {
  const Status st = validate(s);
  CHECK(st.code == StatusCode::invalid_scene);
  CHECK(st.message == message);
}

}  // namespace

TEST_CASE("outside the envelope: refused, naming the object and the field") {
  const Scene good = triangle_scene();
  REQUIRE(validate(good).ok());
  Scene s = good;
  SUBCASE("light intensity") {
    s.lights[1].intensity = 3e38f;
    check_refused(s, "light 1: intensity 3e+38 is above the supported maximum 1e+06");
  }
  SUBCASE("point light position") {
    s.lights[1].vector = {0, 2e9f, 0};
    check_refused(s,
                  "light 1: position (0, 2e+09, 0) is outside the supported range: each coordinate at most "
                  "1e+09 in magnitude");
  }
  SUBCASE("directional light direction, too long and too short") {
    s.lights.push_back({LightType::directional, 0.5f, {0, 0, -3e38f}});
    check_refused(s,
                  "light 2: direction (0, 0, -3e+38) is outside the supported range: largest |component| in "
                  "[1e-09, 1e+09]");
    s.lights[2].vector = {1e-20f, 0, 0};
    CHECK(validate(s).code == StatusCode::invalid_scene);
  }
  SUBCASE("camera position") {
    s.camera.position = {1e10f, 0, 0};
    check_refused(s,
                  "camera: position (1e+10, 0, 0) is outside the supported range: each coordinate at most 1e+09 "
                  "in magnitude");
  }
  SUBCASE("instance position") {
    s.instances[0].position = {0, 0, -5e9f};
    check_refused(s,
                  "instance 0: position (0, 0, -5e+09) is outside the supported range: each coordinate at most "
                  "1e+09 in magnitude");
  }
  SUBCASE("instance scale: too large for the model, and below the minimum") {
    s.instances[0].scale = 1e37f;
    const Status st = validate(s);
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message.starts_with("instance 0: model 0 '' at scale 1e+37 reaches "));
    CHECK(st.message.find("from the world origin, outside the supported range (at most 1e+09)") != std::string::npos);
    s.instances[0].scale = 1e-13f;
    check_refused(s, "instance 0: scale 1e-13 is below the supported minimum 1e-12");
  }
  SUBCASE("a model far from its own origin") {
    for (Vec3& p : s.models[0].positions) p.x += 2e9f;
    compute_bounds(s.models[0]);
    CHECK(validate(s).code == StatusCode::invalid_scene);
  }
}

TEST_CASE("at the envelope's edges both rasterizers agree") {
  for (const Shading mode : kModes) {
    SUBCASE("intensities at the maximum: lit channels saturate, zero channels stay zero") {
      // Before the bound, 3e38 overflowed the fast path's sum to inf and 0 * inf turned the
      // zero green channel white.
      Scene s = triangle_scene();
      s.lights = {{LightType::ambient, float(kMaxIntensity), {}}, {LightType::point, float(kMaxIntensity), {1, 2, -1}}};
      for (int i = 0; i < 15; ++i) s.lights.push_back({LightType::point, float(kMaxIntensity), {-1, 2, float(i)}});
      CHECK(check_fast_matches_reference(s, mode) > 1000);
      FrameBuffers fast(kSize, kSize);
      REQUIRE(render_fast(s, mode, Isa::automatic, fast).ok());
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
          if (fast.covered(x, y)) {
            INFO("pixel (" << x << ", " << y << ")");
            CHECK(fast.pixel(x, y)[0] == 255);
            CHECK(fast.pixel(x, y)[1] == 0);
            CHECK(fast.pixel(x, y)[2] == 255);
          }
    }
    SUBCASE("instance and camera at the coordinate bound, the offset on the instance") {
      Scene s = triangle_scene();
      s.instances[0].position = {-0.99e9f, 0.5e9f, 0.99e9f};
      s.camera.position = s.instances[0].position;
      for (Light& l : s.lights)
        if (l.type == LightType::point) l.vector = {l.vector.x - 0.99e9f, l.vector.y + 0.5e9f, l.vector.z + 0.99e9f};
      CHECK(check_fast_matches_reference(s, mode) > 1000);
    }
    SUBCASE("corners 6e8 camera units off screen, covering the whole canvas") {
      TriangleSoup soup;
      soup.add({Vec3{-6e8f, -6e8f, 2}, Vec3{0, 6e8f, 2}, Vec3{6e8f, -6e8f, 2}}, Vec3{0, 0, -1}, {200, 0, 100});
      Scene s = scene_of({soup.model}, 10);
      s.width = s.height = kSize;
      s.lights = triangle_scene().lights;
      CHECK(check_fast_matches_reference(s, mode) == kSize * kSize);
    }
    SUBCASE("the smallest scale with a model at the largest coordinates") {
      Scene s = triangle_scene();
      for (Vec3& p : s.models[0].positions) p = {p.x * 1e12f, p.y * 1e12f, p.z * 1e12f};
      compute_bounds(s.models[0]);
      s.instances[0].scale = float(kMinScale);
      CHECK(check_fast_matches_reference(s, mode) > 1000);
    }
  }
}
