// Curved shading (docs/design.md section 2, "Curved"): the sphere fitted to each triangle's
// corners and normals, met by the pixel's view ray. On the sphere meshes it is the true
// sphere, so against the analytic ray tracer the spheres' interior error all but vanishes;
// where the fit does not hold (a cube, creases, inconsistent normals) it is plain Phong or
// no worse than Phong is at silhouettes; coverage and ids are Phong's everywhere. The fast
// path against the reference rasterizer is in tests/test_fast_accuracy.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/compare.hpp"
#include "facet/raytrace.hpp"
#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "support/build_flavor.hpp"
#include "support/frame_buffers.hpp"

using namespace facet;
using facet::test::FrameBuffers;
using facet::test::kSanitized;

namespace {

constexpr int kSize = 600;

std::vector<Isa> isas() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
    if (isa_supported(isa)) out.push_back(isa);
  return out;
}

std::unique_ptr<Renderer> make_renderer(Isa isa, int size = kSize) {
  RendererSettings settings;
  settings.max_width = settings.max_height = size;
  settings.threads = 2;
  settings.isa = isa;
  std::unique_ptr<Renderer> r;
  REQUIRE(Renderer::create(settings, r).ok());
  return r;
}

// The spheres alone (ids 1..3): the floor is two triangles, flat in every mode.
FrameBuffers spheres_only(FrameBuffers f) {
  for (std::uint32_t& id : f.ids) id = id == 4 ? 0 : id;
  return f;
}

ImageView with_ids(const FrameBuffers& f) {
  return {f.color.data(), f.width, f.height, std::ptrdiff_t(f.width) * 4, f.ids.data(), f.width};
}

int channel_error(const FrameBuffers& a, const FrameBuffers& b, std::size_t i) {
  int e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(int(a.color[4 * i + k]) - int(b.color[4 * i + k])));
  return e;
}

}  // namespace

TEST_CASE("curved: spheres divs 8 and 15 at 600x600, interior RMSE against the ray tracer, every ISA") {
  for (int divs : {8, 15}) {
    Scene scene;
    REQUIRE(make_builtin_scene("spheres", divs, scene).ok());
    FrameBuffers traced(kSize, kSize);
    REQUIRE(raytrace(scene, {}, traced.color_view(), {}, traced.id_view()).ok());
    const FrameBuffers truth = spheres_only(traced);
    for (Isa isa : isas()) {
      auto renderer = make_renderer(isa);
      FrameBuffers phong(kSize, kSize), curved(kSize, kSize);
      REQUIRE(renderer->render(scene, Shading::phong, phong.color_view(), {}, phong.id_view()).ok());
      REQUIRE(renderer->render(scene, Shading::curved, curved.color_view(), {}, curved.id_view()).ok());
      CHECK(curved.ids == phong.ids);  // coverage and depth order are the mesh's
      const ImageMetrics p = compare_images(with_ids(truth), with_ids(spheres_only(phong)), 2);
      const ImageMetrics c = compare_images(with_ids(truth), with_ids(spheres_only(curved)), 2);
      const ImageMetrics all = compare_images(with_ids(traced), with_ids(curved), 2);
      std::printf(
          "curved %-6s divs %2d: spheres' interior RMSE %.4f (Phong %.4f), max %d (Phong %d); "
          "all objects %.3f\n",
          to_string(isa), divs, c.rmse, p.rmse, c.max_abs_error, p.max_abs_error, all.rmse);
      REQUIRE(c.pixels_compared > 90000);
      // The goal is 3.9 levels, aiming for 1; the sphere is exact up to float.
      CHECK(c.rmse <= 0.1);
      CHECK(c.rmse < p.rmse / 10);
    }
  }
}

TEST_CASE("curved: a cube's faces are plain Phong, bit for bit, every ISA") {
  // `shading` holds two cubes (ids 1 and 2) beside a sphere; `close-light` a cube face.
  for (const char* name : {"shading", "close-light"}) {
    Scene scene;
    REQUIRE(make_builtin_scene(name, 15, scene).ok());
    for (Isa isa : isas()) {
      INFO(name << " " << to_string(isa));
      auto renderer = make_renderer(isa);
      FrameBuffers phong(kSize, kSize), curved(kSize, kSize);
      REQUIRE(renderer->render(scene, Shading::phong, phong.color_view(), phong.depth_view(), phong.id_view()).ok());
      REQUIRE(
          renderer->render(scene, Shading::curved, curved.color_view(), curved.depth_view(), curved.id_view()).ok());
      CHECK(curved.ids == phong.ids);
      CHECK(curved.depth == phong.depth);
      std::size_t cube_pixels = 0, differ = 0;
      for (std::size_t i = 0; i < phong.ids.size(); ++i) {
        const bool cube =
            std::string_view(name) == "shading" ? phong.ids[i] == 1 || phong.ids[i] == 2 : phong.ids[i] == 1;
        if (!cube) continue;
        ++cube_pixels;
        differ += channel_error(phong, curved, i) != 0;
      }
      CHECK(cube_pixels > 1000);
      CHECK(differ == 0);
    }
  }
}

namespace {

// The spheres scene at divs 15 with every sphere normal turned by a random vector of
// length `noise` (then renormalized by the renderers): inconsistent normals, as in a
// model from the wild. The ray tracer still sees the true spheres.
Scene noisy_spheres(float noise, unsigned seed) {
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", 15, scene).ok());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (Model& m : scene.models) {
    if (m.normals.size() < 10) continue;  // the floor
    for (Vec3& n : m.normals) n = {n.x + noise * u(rng), n.y + noise * u(rng), n.z + noise * u(rng)};
  }
  return scene;
}

// A crease: two quads meeting at a right angle along x = 0, the shared corners' normals the
// mean of the two faces (what an OBJ exporter's smoothing writes over a hard edge).
Scene crease() {
  Scene scene;
  scene.width = scene.height = kSize;
  Model m;
  m.positions = {{-1, -1, 0}, {0, -1, -1}, {0, 1, -1}, {-1, 1, 0}, {1, -1, 0}, {1, 1, 0}};
  const float h = std::sqrt(0.5f);  // the faces' normals (-h, 0, -h) and (h, 0, -h), their mean (0, 0, -1)
  m.normals = {{-h, 0, -h}, {0, 0, -1}, {h, 0, -h}};
  m.triangles = {{{0, 3, 2}, {0, 0, 1}, {200, 200, 200}},
                 {{0, 2, 1}, {0, 1, 1}, {200, 200, 200}},
                 {{1, 2, 5}, {1, 1, 2}, {200, 200, 200}},
                 {{1, 5, 4}, {1, 2, 2}, {200, 200, 200}}};
  m.bounds_radius = 2;
  scene.models.push_back(m);
  Instance inst;
  inst.model = 0;
  inst.position = {0, 0, 4};
  inst.specular = 50;
  scene.instances.push_back(inst);
  scene.lights = {
      {LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {2, 1, 0}}, {LightType::directional, 0.2f, {1, 4, 4}}};
  return scene;
}

}  // namespace

TEST_CASE("curved: inconsistent normals and creases give finite output, no worse than Phong at silhouettes") {
  const Scene crease_scene = crease();
  REQUIRE(validate(crease_scene).ok());
  for (Isa isa : isas()) {
    auto renderer = make_renderer(isa);
    for (float noise : {0.02f, 0.3f}) {
      INFO(to_string(isa) << " noise " << noise);
      const Scene scene = noisy_spheres(noise, 7);
      FrameBuffers traced(kSize, kSize), phong(kSize, kSize), curved(kSize, kSize);
      REQUIRE(raytrace(scene, {}, traced.color_view(), {}, traced.id_view()).ok());
      REQUIRE(renderer->render(scene, Shading::phong, phong.color_view(), {}, phong.id_view()).ok());
      REQUIRE(renderer->render(scene, Shading::curved, curved.color_view(), {}, curved.id_view()).ok());
      CHECK(curved.ids == phong.ids);
      // Phong's own error where a sphere meets its silhouette: pixels within 2 of a change
      // of id in the truth, showing that sphere in both.
      int phong_silhouette = 0, worst = 0;
      for (int y = 2; y < kSize - 2; ++y)
        for (int x = 2; x < kSize - 2; ++x) {
          const std::size_t i = std::size_t(y) * kSize + x;
          const std::uint32_t id = traced.ids[i];
          if (id == 0 || id == 4 || phong.ids[i] != id) continue;
          bool edge = false;
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) edge = edge || traced.ids[i + dy * kSize + dx] != id;
          if (edge) phong_silhouette = std::max(phong_silhouette, channel_error(traced, phong, i));
        }
      std::size_t uncovered = 0;
      for (std::size_t i = 0; i < phong.ids.size(); ++i) {
        if (phong.ids[i] == 0) continue;
        uncovered += curved.color[4 * i + 3] != 255;
        worst = std::max(worst, channel_error(phong, curved, i));
      }
      CHECK(uncovered == 0);
      std::printf("curved %-6s noise %.2f: largest difference from Phong %d levels (Phong at silhouettes: %d)\n",
                  to_string(isa), noise, worst, phong_silhouette);
      CHECK(worst <= phong_silhouette);
    }
    FrameBuffers phong(kSize, kSize), curved(kSize, kSize);
    REQUIRE(renderer->render(crease_scene, Shading::phong, phong.color_view(), {}, phong.id_view()).ok());
    REQUIRE(renderer->render(crease_scene, Shading::curved, curved.color_view(), {}, curved.id_view()).ok());
    CHECK(curved.ids == phong.ids);
    CHECK(curved.color == phong.color);  // the crease's fit misses the corners: Phong
  }
}

TEST_CASE("curved: the reference rasterizer's sphere against the ray tracer") {
  const int size = kSanitized ? 200 : 300;
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", 15, scene).ok());
  scene.width = scene.height = size;
  FrameBuffers traced(size, size), ref(size, size);
  REQUIRE(raytrace(scene, {}, traced.color_view(), {}, traced.id_view()).ok());
  REQUIRE(render_reference(scene, Shading::curved, ref.color_view(), {}, ref.id_view()).ok());
  const ImageMetrics m = compare_images(with_ids(spheres_only(traced)), with_ids(spheres_only(ref)), 2);
  std::printf("curved reference divs 15 at %dx%d: spheres' interior RMSE %.4f\n", size, size, m.rmse);
  CHECK(m.pixels_compared > 5000);
  CHECK(m.rmse <= 0.1);
}
