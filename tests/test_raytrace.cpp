// The analytic ray tracer on small scenes whose pixels are computed by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/raytrace.hpp"
#include "support/frame_buffers.hpp"

namespace facet {  // found by argument-dependent lookup, so doctest can print colors
bool operator==(Color8 a, Color8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
doctest::String toString(Color8 c) {
  return ("(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")").c_str();
}
}  // namespace facet

using namespace facet;

namespace {

// Buffers filled with junk, so that the tests see what raytrace() writes.
struct Image : facet::test::FrameBuffers {
  Image(int w, int h) : FrameBuffers(w, h) { fill(7, -1.0f, 99); }
};

std::uint32_t add_sphere(Scene& s, Vec3 center, float radius, Color8 color, float specular = kMatte,
                         float reflective = 0) {
  s.models.push_back(make_sphere(8, color));
  Instance in;
  in.model = std::uint32_t(s.models.size() - 1);
  in.position = center;
  in.scale = radius;
  in.specular = specular;
  in.reflective = reflective;
  in.analytic_sphere = true;
  s.instances.push_back(in);
  return std::uint32_t(s.instances.size() - 1);
}

// A square in the plane z = `z`, half-size `half`, facing the camera (normal -z).
std::uint32_t add_wall(Scene& s, float z, float half, Color8 color, float reflective = 0) {
  Model m;
  m.name = "wall";
  m.positions = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  m.normals = {{0, 0, -1}};
  // cross(v1 - v0, v2 - v0) must point to -z, toward the camera.
  m.triangles = {{{0, 2, 1}, {0, 0, 0}, color}, {{0, 3, 2}, {0, 0, 0}, color}};
  compute_bounds(m);
  s.models.push_back(std::move(m));
  Instance in;
  in.model = std::uint32_t(s.models.size() - 1);
  in.reflective = reflective;
  s.instances.push_back(in);
  return std::uint32_t(s.instances.size() - 1);
}

Scene empty_scene() {
  Scene s;
  s.width = s.height = 5;
  return s;
}

}  // namespace

TEST_CASE("a sphere at the image center has the hand-computed color, depth and id") {
  Scene s = empty_scene();
  add_sphere(s, {0, 0, 3}, 1, {200, 100, 50});
  // The center pixel's ray (0, 0, 1) meets the sphere at P = (0, 0, 2), N = (0, 0, -1).
  s.lights = {{LightType::ambient, 0.125f, {}}, {LightType::directional, 0.5f, {0, 0, -1}}};
  Image img(5, 5);
  SUBCASE("matte: I = 0.125 + 0.5 <N, L> = 0.625") {
    REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{125, 63, 31});  // 62.5 rounds up, 31.25 down
  }
  SUBCASE("specular: R = V, so the term is the light's whole 0.5; I = 1.125") {
    s.instances[0].specular = 10;
    REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{225, 113, 56});  // 112.5 rounds up, 56.25 down
  }
  SUBCASE("a point light at the camera: L = (0, 0, -2), diffuse 0.5; over 255 clamps") {
    s.lights = {{LightType::ambient, 1.0f, {}}, {LightType::point, 0.5f, {0, 0, 0}}};
    REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{255, 150, 75});
  }
  CHECK(img.alpha(2, 2) == 255);
  CHECK(img.depth[2 * 5 + 2] == doctest::Approx(0.5));  // z = 2
  CHECK(img.ids[2 * 5 + 2] == 1);
}

TEST_CASE("a pixel that misses shows the background with alpha 0, depth 0 and id 0") {
  Scene s = empty_scene();
  s.background = {10, 20, 30};
  add_sphere(s, {0, 0, 3}, 1, {200, 100, 50});
  s.lights = {{LightType::ambient, 1.0f, {}}};
  Image img(5, 5);
  REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
  // Corner pixel: direction (-0.4, 0.4, 1), 29.5 degrees off axis; the sphere spans 19.5.
  CHECK(img.rgb(0, 0) == Color8{10, 20, 30});
  CHECK(img.alpha(0, 0) == 0);
  CHECK(img.depth[0] == 0);
  CHECK(img.ids[0] == 0);
  CHECK(img.rgb(2, 2) == Color8{200, 100, 50});
}

TEST_CASE("shadows: a blocker between P and a point light removes that light's term only when on") {
  Scene s = empty_scene();
  add_wall(s, 5, 10, {100, 100, 100});
  // The center pixel sees P = (0, 0, 5) on the wall. The point light at (2, 0, 3) gives
  // L = (2, 0, -2), diffuse 0.6 * 2 / sqrt(8) = 0.42426; the directional light 0.1.
  s.lights = {{LightType::ambient, 0.2f, {}},
              {LightType::point, 0.6f, {2, 0, 3}},
              {LightType::directional, 0.1f, {0, 0, -1}}};
  const std::uint32_t blocker = add_sphere(s, {1, 0, 4}, 0.3f, {0, 255, 0});  // on P + 0.5 L
  Image img(5, 5);
  RaytraceOptions o;
  REQUIRE(raytrace(s, o, img.color_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{72, 72, 72});  // 100 * 0.72426
  o.shadows = true;
  REQUIRE(raytrace(s, o, img.color_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{30, 30, 30});  // 100 * (0.2 + 0.1)
  SUBCASE("a mesh blocks too, whichever side the shadow ray meets") {
    s.instances[blocker].position = {0, 0, 1000};  // out of the way
    const std::uint32_t square = add_wall(s, 0, 0.3f, {0, 255, 0});
    s.instances[square].position = {1, 0, 4};  // faces -z; the shadow ray meets its back
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{30, 30, 30});
  }
  SUBCASE("a sphere beyond the light (t > 1 along L) casts no shadow") {
    s.instances[blocker].position = {3, 0, 2};  // P + 1.5 L
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{72, 72, 72});
  }
  SUBCASE("a directional light is blocked at any distance") {
    s.lights[1].intensity = 0;  // the point light off
    s.instances[blocker].position = {0, 0, 1000};  // behind the wall: not blocking -z light
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{30, 30, 30});
    s.lights[2].vector = {1, 0, -1};  // now toward (1, 0, -1): a sphere at P + 100 L blocks
    s.instances[blocker].position = {100, 0, -95};
    s.instances[blocker].scale = 1;
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{20, 20, 20});
    o.shadows = false;
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{27, 27, 27});  // 100 * (0.2 + 0.1 / sqrt(2))
  }
}

TEST_CASE("reflections blend local * (1 - r) + reflected * r, to the given depth") {
  // A mirror wall at z = 5 (r = 0.5, local color 100, 0, 0 under ambient 0.5) seen head-on:
  // its reflected ray goes straight back, past the camera, to a blue sphere behind it
  // (ambient: 0, 0, 100) that camera rays (t >= 1) never see.
  Scene s = empty_scene();
  s.lights = {{LightType::ambient, 0.5f, {}}};
  add_wall(s, 5, 10, {200, 0, 0}, 0.5f);
  const std::uint32_t sphere = add_sphere(s, {0, 0, -3}, 1, {0, 0, 200});
  Image img(5, 5);
  RaytraceOptions o;
  REQUIRE(raytrace(s, o, img.color_view(), {}, img.id_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{100, 0, 0});
  o.reflections = true;
  o.reflection_depth = 1;
  REQUIRE(raytrace(s, o, img.color_view(), {}, img.id_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{50, 0, 50});
  CHECK(img.ids[2 * 5 + 2] == 1);  // the id is the primary hit's, the mirror
  o.reflection_depth = 0;
  REQUIRE(raytrace(s, o, img.color_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{100, 0, 0});
  SUBCASE("a reflective sphere reflects the mirror back: depth 2 sees three bounces") {
    s.instances[sphere].reflective = 0.5f;
    o.reflection_depth = 1;
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{50, 0, 50});
    o.reflection_depth = 2;
    // sphere: 0.5 * (0, 0, 100) + 0.5 * mirror local (100, 0, 0) = (50, 0, 50);
    // mirror: 0.5 * (100, 0, 0) + 0.5 * (50, 0, 50) = (75, 0, 25).
    REQUIRE(raytrace(s, o, img.color_view()).ok());
    CHECK(img.rgb(2, 2) == Color8{75, 0, 25});
  }
}

TEST_CASE("near plane: nothing in front of z = 1 is seen, what is behind it is") {
  Scene s = empty_scene();
  s.lights = {{LightType::ambient, 1.0f, {}}};
  add_sphere(s, {0, 0, 0.5f}, 0.2f, {255, 0, 0});  // z in [0.3, 0.7]
  add_sphere(s, {0, 0, 5}, 1, {0, 0, 255});
  Image img(5, 5);
  REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{0, 0, 255});
  CHECK(img.ids[2 * 5 + 2] == 2);
  CHECK(img.depth[2 * 5 + 2] == doctest::Approx(0.25));
  SUBCASE("a sphere cut by the near plane shows neither its front (clipped) nor its inside") {
    s.instances[0].position = {0, 0, 1};
    s.instances[0].scale = 0.5f;  // z in [0.5, 1.5]: the front cap is clipped away
    REQUIRE(raytrace(s, {}, img.color_view(), {}, img.id_view()).ok());
    CHECK(img.ids[2 * 5 + 2] == 2);
  }
}

TEST_CASE("a triangle mesh is shaded with normals interpolated by barycentric weights") {
  Scene s = empty_scene();
  Model m;
  m.name = "tri";
  // The center ray meets z = 2 at (0, 0, 2): weights 0.25 (v0), 0.5 (v1), 0.25 (v2).
  m.positions = {{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}};
  m.normals = {{0, 0, -1}, {4, 0, -1}};
  m.triangles = {{{0, 1, 2}, {0, 0, 1}, {255, 255, 255}}};
  compute_bounds(m);
  s.models.push_back(m);
  Instance in;
  in.position = {0, 0, 2};  // the instance transform places it
  s.instances.push_back(in);
  Image img(5, 5);
  // N = 0.75 (0, 0, -1) + 0.25 (4, 0, -1) = (1, 0, -1): 45 degrees from the face normal.
  s.lights = {{LightType::directional, 1.0f, {0, 0, -1}}};
  REQUIRE(raytrace(s, {}, img.color_view(), img.depth_view(), img.id_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{180, 180, 180});  // 255 cos 45 = 180.3
  CHECK(img.depth[2 * 5 + 2] == doctest::Approx(0.5));
  CHECK(img.ids[2 * 5 + 2] == 1);
  s.lights = {{LightType::directional, 1.0f, {1, 0, -1}}};  // along N: full light
  REQUIRE(raytrace(s, {}, img.color_view()).ok());
  CHECK(img.rgb(2, 2) == Color8{255, 255, 255});
  SUBCASE("seen from behind, a triangle is culled like the rasterizer's back faces") {
    std::swap(s.models[0].triangles[0].position[1], s.models[0].triangles[0].position[2]);
    REQUIRE(raytrace(s, {}, img.color_view()).ok());
    CHECK(img.alpha(2, 2) == 0);
  }
}

TEST_CASE("the camera transform: moving and turning the camera moves the image") {
  Scene a = empty_scene();
  a.lights = {{LightType::ambient, 0.25f, {}}, {LightType::directional, 0.5f, {0, 1, -1}}};
  add_sphere(a, {0, 0, 3}, 1, {255, 255, 255}, 20);
  Image ia(5, 5), ib(5, 5);
  REQUIRE(raytrace(a, {}, ia.color_view()).ok());
  Scene b = a;  // everything turned 90 degrees about y and moved: the same view
  b.camera.position = {1, 2, 3};
  b.camera.orientation = rotation_y(90);  // camera forward +z becomes world (-1, 0, 0)
  b.instances[0].position = {1 - 3, 2, 3};
  b.lights[1].vector = {1, 1, 0};  // world image of camera-space (0, 1, -1)
  REQUIRE(raytrace(b, {}, ib.color_view()).ok());
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const Color8 ca = ia.rgb(x, y), cb = ib.rgb(x, y);
      CHECK(std::abs(ca.r - cb.r) <= 1);
      CHECK(ia.alpha(x, y) == ib.alpha(x, y));
    }
}

TEST_CASE("supersampling averages an n x n grid; thread count does not change the image") {
  Scene s;
  s.width = s.height = 50;
  s.lights = {{LightType::ambient, 0.3f, {}}, {LightType::point, 0.7f, {2, 1, 0}}};
  add_sphere(s, {0, 0, 3}, 1, {255, 128, 0}, 100);
  Image one(50, 50), many(50, 50), fine(50, 50);
  RaytraceOptions o;
  o.threads = 1;
  REQUIRE(raytrace(s, o, one.color_view()).ok());
  o.threads = 0;
  REQUIRE(raytrace(s, o, many.color_view()).ok());
  CHECK(one.color == many.color);
  o.samples_per_axis = 3;
  REQUIRE(raytrace(s, o, fine.color_view()).ok());
  // The sphere's apparent radius is 50 tan(asin(1/3)) / 1 = 17.68 pixels, so on row 25
  // its left edge is at x = 7.33: pixel 7's center (7.5) and its sample columns 7.5 and
  // 7.83 hit, the column at 7.17 misses; a third of the samples show the background.
  CHECK(one.alpha(6, 25) == 0);
  CHECK(one.alpha(7, 25) == 255);
  const double c1 = one.rgb(7, 25).r, c3 = fine.rgb(7, 25).r;
  CHECK(c3 == doctest::Approx(c1 * 2.0 / 3.0).epsilon(0.08));
  CHECK(std::abs(one.rgb(25, 25).r - fine.rgb(25, 25).r) <= 2);  // smooth interior
  CHECK(fine.alpha(6, 25) == 0);  // coverage follows the pixel center
}

TEST_CASE("bad views, options or scenes are refused") {
  Scene s = empty_scene();
  add_sphere(s, {0, 0, 3}, 1, {255, 0, 0});
  Image img(5, 5);
  CHECK(raytrace(s, {}, ColorView{}).code == StatusCode::invalid_argument);
  CHECK(raytrace(s, {}, ColorView{img.color.data(), 5, 5, 19}).code == StatusCode::invalid_argument);
  CHECK(raytrace(s, {}, ColorView{img.color.data(), 0, 5, 20}).code == StatusCode::invalid_argument);
  CHECK(raytrace(s, {}, img.color_view(), DepthView{img.depth.data(), 4, 5, 5}).code == StatusCode::invalid_argument);
  CHECK(raytrace(s, {}, img.color_view(), {}, IdView{img.ids.data(), 5, 5, 4}).code == StatusCode::invalid_argument);
  RaytraceOptions o;
  o.samples_per_axis = 0;
  CHECK(raytrace(s, o, img.color_view()).code == StatusCode::invalid_argument);
  o = {};
  o.threads = -1;
  CHECK(raytrace(s, o, img.color_view()).code == StatusCode::invalid_argument);
  o = {};
  o.reflection_depth = -1;
  CHECK(raytrace(s, o, img.color_view()).code == StatusCode::invalid_argument);
  s.instances[0].scale = 0;
  CHECK(raytrace(s, {}, img.color_view()).code == StatusCode::invalid_scene);
}
