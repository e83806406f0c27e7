// Renderer::render on whatever the caller passes (docs/design.md section 11): a Scene built
// in code with any field out of range or non-finite, handed straight to render(), returns
// invalid_scene naming the field and where it is, writes nothing and reads nothing out of
// bounds (this program also runs under ASan and UBSan in CI); PreparedScene::prepare
// refuses the same scenes with the same status. And the prepared path gives the plain
// path's pixels bit for bit, at every ISA, also for normals of any length (its unit
// normals are made once per scene with the per-frame code's operations).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/renderer.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::name;

namespace {

constexpr int kSize = 32;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A valid scene every case breaks in one field: the cube in front of the camera, a point,
// a directional and an ambient light.
Scene good_scene() {
  Scene s;
  s.name = "safety";
  s.width = s.height = kSize;
  s.models.push_back(make_cube());
  Instance in;
  in.model = 0;
  in.position = {0, 0, 5};
  in.orientation = rotation_y(30);
  in.specular = 50;
  s.instances.push_back(in);
  s.lights.push_back({LightType::ambient, 0.2f, {}});
  s.lights.push_back({LightType::point, 0.6f, {2, 1, 0}});
  s.lights.push_back({LightType::directional, 0.2f, {1, 4, 4}});
  return s;
}

struct Case {
  const char* what;
  std::function<void(Scene&)> breaks;
  const char* message;  // a part of the message that names the field and where
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"position index", [](Scene& s) { s.models[0].triangles[3].position[1] = 8; },
       "model 0 'cube': triangle 3: position index 8 out of range (model has 8 positions)"},
      {"position index near 2^32", [](Scene& s) { s.models[0].triangles[0].position[2] = 0xffffffffu; },
       "triangle 0: position index 4294967295 out of range"},
      {"normal index", [](Scene& s) { s.models[0].triangles[11].normal[0] = 6; },
       "model 0 'cube': triangle 11: normal index 6 out of range (model has 6 normals)"},
      {"normals removed", [](Scene& s) { s.models[0].normals.clear(); }, "normal index 0 out of range"},
      {"positions removed", [](Scene& s) { s.models[0].positions.resize(2); }, "out of range (model has 2 positions)"},
      {"instance model index", [](Scene& s) { s.instances[0].model = 1; },
       "instance 0: model index 1 out of range (scene has 1 models)"},
      {"no models", [](Scene& s) { s.models.clear(); }, "instance 0: model index 0 out of range"},
      {"NaN position", [](Scene& s) { s.models[0].positions[5].y = kNaN; }, "model 0 'cube': position 5 is not finite"},
      {"infinite position", [](Scene& s) { s.models[0].positions[0].x = -kInf; }, "position 0 is not finite"},
      {"NaN normal", [](Scene& s) { s.models[0].normals[2].z = kNaN; }, "normal 2 is not finite"},
      {"zero normal",
       [](Scene& s) {
         s.models[0].normals[4] = {0, 0, 0};
       },
       "normal 4 is zero"},
      {"NaN bounds", [](Scene& s) { s.models[0].bounds_radius = kNaN; }, "call compute_bounds"},
      {"negative bounds", [](Scene& s) { s.models[0].bounds_radius = -1; }, "call compute_bounds"},
      {"infinite bounds center", [](Scene& s) { s.models[0].bounds_center.x = kInf; }, "call compute_bounds"},
      {"NaN instance position", [](Scene& s) { s.instances[0].position.z = kNaN; },
       "instance 0: position or orientation is not finite"},
      {"NaN instance orientation", [](Scene& s) { s.instances[0].orientation.row[1].y = kNaN; },
       "instance 0: position or orientation is not finite"},
      {"skewed orientation",
       [](Scene& s) {
         s.instances[0].orientation.row[0] = {1, 0.5f, 0};
       },
       "instance 0: orientation is not a rotation"},
      {"zero scale", [](Scene& s) { s.instances[0].scale = 0; }, "instance 0: scale must be positive"},
      {"NaN scale", [](Scene& s) { s.instances[0].scale = kNaN; }, "instance 0: scale must be positive"},
      {"tiny scale", [](Scene& s) { s.instances[0].scale = 1e-20f; }, "instance 0: scale 1e-20 is below"},
      {"far instance", [](Scene& s) { s.instances[0].position.x = 3e9f; }, "instance 0: position (3e+09, 0, 5)"},
      {"instance reach", [](Scene& s) { s.instances[0].scale = 1e9f; }, "instance 0: model 0 'cube' at scale 1e+09"},
      {"NaN specular", [](Scene& s) { s.instances[0].specular = kNaN; }, "instance 0: specular must be -1"},
      {"negative specular", [](Scene& s) { s.instances[0].specular = -2; }, "instance 0: specular must be -1"},
      {"reflective", [](Scene& s) { s.instances[0].reflective = 2; }, "instance 0: reflective must be in [0, 1]"},
      {"NaN camera", [](Scene& s) { s.camera.position.x = kNaN; }, "camera: position or orientation is not finite"},
      {"far camera", [](Scene& s) { s.camera.position.y = -2e9f; }, "camera: position (0, -2e+09, 0)"},
      {"camera orientation",
       [](Scene& s) {
         s.camera.orientation.row[2] = {0, 0, 2};
       },
       "camera: orientation is not a rotation"},
      {"light type", [](Scene& s) { s.lights[1].type = LightType(7); }, "light 1: unknown light type"},
      {"NaN intensity", [](Scene& s) { s.lights[0].intensity = kNaN; }, "light 0: intensity must be finite"},
      {"negative intensity", [](Scene& s) { s.lights[2].intensity = -1; }, "light 2: intensity must be finite"},
      {"huge intensity", [](Scene& s) { s.lights[1].intensity = 3e38f; }, "light 1: intensity 3e+38 is above"},
      {"NaN light vector", [](Scene& s) { s.lights[1].vector.z = kNaN; }, "light 1: position/direction is not finite"},
      {"zero direction",
       [](Scene& s) {
         s.lights[2].vector = {0, 0, 0};
       },
       "light 2: directional light has a zero"},
      {"tiny direction",
       [](Scene& s) {
         s.lights[2].vector = {1e-20f, 0, 0};
       },
       "light 2: direction (1e-20, 0, 0)"},
      {"far point light",
       [](Scene& s) {
         s.lights[1].vector = {0, 0, 1e10f};
       },
       "light 1: position (0, 0, 1e+10)"},
      {"canvas", [](Scene& s) { s.width = 0; }, "canvas size 0x32 is not positive"},
  };
  return all;
}

int covered(const FrameBuffers& fb) {
  int n = 0;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x) n += fb.covered(x, y) ? 1 : 0;
  return n;
}

std::unique_ptr<Renderer> make_renderer(Isa isa = Isa::automatic) {
  RendererSettings settings;
  settings.max_width = settings.max_height = kSize;
  settings.threads = 2;
  settings.bin_budget_bytes = std::size_t(1) << 20;
  settings.isa = isa;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(settings, r);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return r;
}

}  // namespace

TEST_CASE("the unbroken scene renders, plain and prepared") {
  std::unique_ptr<Renderer> r = make_renderer();
  FrameBuffers plain(kSize, kSize), prepared(kSize, kSize);
  const Scene scene = good_scene();
  REQUIRE(r->render(scene, Shading::phong, plain.color_view(), plain.depth_view(), plain.id_view()).ok());
  PreparedScene p;
  REQUIRE(PreparedScene::prepare(scene, p).ok());
  REQUIRE(r->render(p, Shading::phong, prepared.color_view(), prepared.depth_view(), prepared.id_view()).ok());
  CHECK(covered(plain) > 100);
  CHECK(plain.identical(prepared));
}

TEST_CASE("every field out of range, passed straight to render(), is refused by name") {
  std::unique_ptr<Renderer> r = make_renderer();
  for (const Case& c : cases()) {
    CAPTURE(c.what);
    Scene scene = good_scene();
    c.breaks(scene);
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      CAPTURE(name(mode));
      FrameBuffers fb(kSize, kSize);
      fb.fill(0x5a, 0.25f, 77);
      const FrameBuffers before = fb;
      const Status st = r->render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
      CHECK_MESSAGE(st.code == StatusCode::invalid_scene, describe(st));
      CHECK_MESSAGE(st.message.find(c.message) != std::string::npos, "message: ", st.message);
      CHECK_MESSAGE(fb.identical(before), "render wrote pixels on error");
    }
    PreparedScene prepared;
    const Status st = PreparedScene::prepare(scene, prepared);
    CHECK_MESSAGE(st.code == StatusCode::invalid_scene, describe(st));
    CHECK_MESSAGE(st.message.find(c.message) != std::string::npos, "message: ", st.message);
    CHECK_MESSAGE(prepared.scene().models.empty(), "prepare changed its output on error");
  }
}

TEST_CASE("a failed prepare leaves the prepared scene as it was") {
  PreparedScene p;
  REQUIRE(PreparedScene::prepare(good_scene(), p).ok());
  Scene bad = good_scene();
  bad.models[0].triangles[0].position[0] = 100;
  CHECK(PreparedScene::prepare(bad, p).code == StatusCode::invalid_scene);
  REQUIRE(p.scene().models.size() == 1);
  CHECK(p.scene().models[0].triangles[0].position[0] == 0);
}

// The prepared path reads normals made unit once per scene; the plain path makes them unit
// per frame. The same bits either way, on the built-in scenes and on normals far from
// unit length (huge, denormal, long), in every mode and at every ISA this CPU has.
TEST_CASE("render(PreparedScene) gives render(Scene)'s pixels bit for bit") {
  std::vector<Scene> scenes;
  for (const char* builtin : {"spheres", "shading", "close-light"}) {
    Scene s;
    REQUIRE(make_builtin_scene(builtin, 12, s).ok());
    scenes.push_back(std::move(s));
  }
  for (float factor : {3e38f, 1e-41f, 10.0f}) {
    Scene s;
    REQUIRE(make_builtin_scene("spheres", 12, s).ok());
    s.name = "spheres, normals x " + std::to_string(factor);
    for (Model& m : s.models)
      for (Vec3& n : m.normals) n = {n.x * factor, n.y * factor, n.z * factor};
    scenes.push_back(std::move(s));
  }
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
    if (!isa_supported(isa)) continue;
    CAPTURE(name(isa));
    RendererSettings settings;
    settings.max_width = settings.max_height = 200;
    settings.threads = 2;
    settings.isa = isa;
    std::unique_ptr<Renderer> r;
    REQUIRE(Renderer::create(settings, r).ok());
    for (const Scene& scene : scenes) {
      CAPTURE(scene.name);
      PreparedScene prepared;
      REQUIRE(PreparedScene::prepare(scene, prepared).ok());
      for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
        CAPTURE(name(mode));
        FrameBuffers plain(200, 200), cached(200, 200);
        REQUIRE(r->render(scene, mode, plain.color_view(), plain.depth_view(), plain.id_view()).ok());
        REQUIRE(r->render(prepared, mode, cached.color_view(), cached.depth_view(), cached.id_view()).ok());
        CHECK(covered(plain) > 1000);
        CHECK_MESSAGE(plain.identical(cached), plain.differing_pixels(cached), " pixels differ");
      }
    }
  }
}
