// Curved shading (docs/design.md section 2, "Curved" and "Sphere patches"): the sphere
// fitted to each triangle's corners and normals, met by the pixel's view ray, and drawn as
// a patch with the sphere's coverage and depth where the fit is convex. On the sphere
// meshes it is the true sphere, so against the analytic ray tracer the whole image's error
// all but vanishes, silhouettes and intersections included; where the fit does not hold (a
// cube, creases) it is plain Phong, and with inconsistent normals it covers all that Phong
// covers and is no worse than Phong against the truth. The fast path against the
// reference rasterizer is in tests/test_fast_accuracy.cpp and tests/test_differential.cpp.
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

TEST_CASE("curved: spheres divs 8 and 15 at 600x600, the whole image against the ray tracer, every ISA") {
  for (int divs : {8, 15}) {
    Scene scene;
    REQUIRE(make_builtin_scene("spheres", divs, scene).ok());
    FrameBuffers traced(kSize, kSize);
    REQUIRE(raytrace(scene, {}, traced.color_view(), {}, traced.id_view()).ok());
    const FrameBuffers truth = spheres_only(traced);
    for (Isa isa : isas()) {
      auto renderer = make_renderer(isa);
      FrameBuffers phong(kSize, kSize), curved(kSize, kSize);
      FrameStats stats;
      REQUIRE(renderer->render(scene, Shading::phong, phong.color_view(), {}, phong.id_view()).ok());
      REQUIRE(renderer->render(scene, Shading::curved, curved.color_view(), {}, curved.id_view(), &stats).ok());
      const ImageMetrics p = compare_images(with_ids(truth), with_ids(spheres_only(phong)), 2);
      const ImageMetrics c = compare_images(with_ids(truth), with_ids(spheres_only(curved)), 2);
      const ImageMetrics all = compare_images(with_ids(traced), with_ids(curved), 2);
      const ImageMetrics all_phong = compare_images(with_ids(traced), with_ids(phong), 2);
      std::size_t ids_off = 0;
      for (std::size_t i = 0; i < traced.ids.size(); ++i) ids_off += curved.ids[i] != traced.ids[i];
      std::printf(
          "curved %-6s divs %2d: all objects' interior RMSE %.4f (Phong %.3f), max %d; spheres' %.4f (Phong "
          "%.4f); ids unlike the ray tracer's at %zu px (Phong's sphere outlines: %lld px off), %llu patches\n",
          to_string(isa), divs, all.rmse, all_phong.rmse, all.max_abs_error, c.rmse, p.rmse, ids_off,
          static_cast<long long>(all_phong.coverage_mismatch), static_cast<unsigned long long>(stats.curved_patches));
      REQUIRE(c.pixels_compared > 90000);
      // The goal was 3.9 levels over the whole image, aiming for 1: the patches draw the
      // true spheres, silhouettes and the floor's intersections included, up to float.
      CHECK(all.rmse <= 0.1);
      CHECK(all.max_abs_error <= 2);
      CHECK(all.coverage_mismatch == 0);
      CHECK(ids_off <= 20);
      CHECK(c.rmse <= 0.1);
      CHECK(c.rmse < p.rmse / 10);
      CHECK(stats.curved_patches > 0);
    }
  }
}

TEST_CASE("curved: a cube's faces are plain Phong, bit for bit, every ISA") {
  // `shading` holds two cubes (ids 1 and 2) beside a sphere (3); `close-light` a cube face
  // (1) and a small sphere at the light (2).
  // Where curved shows a cube, it is Phong's pixel; a cube pixel curved does not show is
  // the sphere's, whose true outline reaches past its mesh's.
  for (const char* name : {"shading", "close-light"}) {
    Scene scene;
    REQUIRE(make_builtin_scene(name, 15, scene).ok());
    const bool two_cubes = std::string_view(name) == "shading";
    for (Isa isa : isas()) {
      INFO(name << " " << to_string(isa));
      auto renderer = make_renderer(isa);
      FrameBuffers phong(kSize, kSize), curved(kSize, kSize);
      REQUIRE(renderer->render(scene, Shading::phong, phong.color_view(), phong.depth_view(), phong.id_view()).ok());
      REQUIRE(
          renderer->render(scene, Shading::curved, curved.color_view(), curved.depth_view(), curved.id_view()).ok());
      auto is_cube = [&](std::uint32_t id) { return two_cubes ? id == 1 || id == 2 : id == 1; };
      std::size_t cube_pixels = 0, differ = 0, taken = 0, other = 0;
      for (std::size_t i = 0; i < phong.ids.size(); ++i) {
        if (is_cube(curved.ids[i])) {
          ++cube_pixels;
          differ += curved.ids[i] != phong.ids[i] || curved.depth[i] != phong.depth[i] ||
                    channel_error(phong, curved, i) != 0;
        } else if (is_cube(phong.ids[i])) {
          ++taken;
          other += curved.ids[i] != (two_cubes ? 3u : 2u);
        }
      }
      CHECK(cube_pixels > 1000);
      CHECK(differ == 0);
      CHECK(other == 0);
      CHECK(taken * 100 <= cube_pixels);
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
      // Curved covers every pixel Phong covers (a patch's triangle keeps its mesh), is no
      // worse than Phong against the truth over the whole image, and where both show the
      // same sphere away from the truth's outlines differs from Phong by no more than
      // Phong's own error at those outlines.
      int phong_silhouette = 0, worst = 0;
      std::size_t uncovered = 0;
      for (int y = 2; y < kSize - 2; ++y)
        for (int x = 2; x < kSize - 2; ++x) {
          const std::size_t i = std::size_t(y) * kSize + x;
          const std::uint32_t id = traced.ids[i];
          if (id == 0 || id == 4 || phong.ids[i] != id) continue;
          bool edge = false;
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) edge = edge || traced.ids[i + dy * kSize + dx] != id;
          if (edge) phong_silhouette = std::max(phong_silhouette, channel_error(traced, phong, i));
          else if (curved.ids[i] == id) worst = std::max(worst, channel_error(phong, curved, i));
        }
      for (std::size_t i = 0; i < phong.ids.size(); ++i) uncovered += phong.ids[i] != 0 && curved.ids[i] == 0;
      const ImageMetrics mp = compare_images(with_ids(traced), with_ids(phong), 2);
      const ImageMetrics mc = compare_images(with_ids(traced), with_ids(curved), 2);
      std::printf(
          "curved %-6s noise %.2f: interior RMSE against the truth %.3f (Phong %.3f); largest difference from Phong "
          "inside the spheres %d levels (Phong at silhouettes: %d)\n",
          to_string(isa), noise, mc.rmse, mp.rmse, worst, phong_silhouette);
      CHECK(uncovered == 0);
      CHECK(mc.rmse <= mp.rmse);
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
  ReferenceStats stats;
  REQUIRE(render_reference(scene, Shading::curved, ref.color_view(), {}, ref.id_view(), &stats).ok());
  const ImageMetrics m = compare_images(with_ids(traced), with_ids(ref), 0);
  std::printf("curved reference divs 15 at %dx%d: every pixel against the ray tracer, RMSE %.4f, max %d, %lld "
              "covered by one only, %llu patches\n",
              size, size, m.rmse, m.max_abs_error, static_cast<long long>(m.coverage_mismatch),
              static_cast<unsigned long long>(stats.patches));
  CHECK(m.pixels_compared > 5000);
  // Both evaluate the same equation at the same sphere point in double.
  CHECK(m.max_abs_error <= 1);
  CHECK(m.coverage_mismatch == 0);
  CHECK(stats.patches > 0);
}
