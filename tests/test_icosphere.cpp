// The icosphere generator (docs/design.md section 3): counts, vertices on the sphere,
// exact outward normals, a closed and consistently wound mesh, and its image on the fast
// path against the analytic ray tracer.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/compare.hpp"
#include "facet/raytrace.hpp"
#include "facet/renderer.hpp"

using namespace facet;

namespace {

double dot(const double a[3], Vec3 b) { return a[0] * b.x + a[1] * b.y + a[2] * b.z; }

void face_cross(const Model& m, const Triangle& t, double n[3]) {
  const Vec3 a = m.positions[t.position[0]], b = m.positions[t.position[1]], c = m.positions[t.position[2]];
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
  n[0] = uy * vz - uz * vy, n[1] = uz * vx - ux * vz, n[2] = ux * vy - uy * vx;
}

}  // namespace

TEST_CASE("icosphere: 10 n^2 + 2 vertices, 20 n^2 triangles; frequency from divs by triangle count") {
  for (int n : {1, 2, 3, 4, 5, 8, 19}) {
    const Model m = make_icosphere(n, {0, 255, 0});
    CHECK(m.positions.size() == std::size_t(10 * n * n + 2));
    CHECK(m.normals.size() == m.positions.size());
    CHECK(m.triangles.size() == std::size_t(20 * n * n));
  }
  CHECK(make_icosphere(0, {}).triangles.size() == 20);  // clamped to 1
  CHECK(icosphere_frequency(3) == 1);
  CHECK(icosphere_frequency(15) == 5);
  CHECK(icosphere_frequency(60) == 19);
  CHECK(icosphere_frequency(8) == 2);  // 80 triangles against 128: nearer than 180
  CHECK(icosphere_frequency(4096) == 1295);
  // The chosen n is the best one: no other frequency is closer to 2 divs^2 triangles.
  for (int divs = 3; divs <= 600; ++divs) {
    const int n = icosphere_frequency(divs);
    const double want = 2.0 * divs * divs;
    for (int other : {n - 1, n + 1})
      if (other >= 1) CHECK(std::abs(20.0 * other * other - want) >= std::abs(20.0 * n * n - want));
  }
  // make_sphere's icosphere choice is that mesh.
  const Model via_rings = make_sphere(15, {1, 2, 3}, SphereRings::icosphere);
  const Model direct = make_icosphere(5, {1, 2, 3});
  REQUIRE(via_rings.triangles.size() == direct.triangles.size());
  CHECK(via_rings.positions.size() == direct.positions.size());
  for (std::size_t t = 0; t < direct.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) CHECK(via_rings.triangles[t].position[k] == direct.triangles[t].position[k]);
}

TEST_CASE("icosphere: vertices on the unit sphere, unit outward normals, closed, wound outward") {
  for (int n : {1, 2, 5, 16}) {
    INFO("frequency " << n);
    const Model m = make_icosphere(n, {0, 255, 0});
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      const Vec3 p = m.positions[v], nv = m.normals[v];
      CHECK(std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z) == doctest::Approx(1.0).epsilon(1e-6));
      CHECK(std::sqrt(double(nv.x) * nv.x + double(nv.y) * nv.y + double(nv.z) * nv.z) ==
            doctest::Approx(1.0).epsilon(1e-6));
      CHECK(nv.x * p.x + nv.y * p.y + nv.z * p.z > 0.999);  // the sphere's own normal: outward
      CHECK(std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z) <= m.bounds_radius);
    }
    // No two vertices coincide (a shared edge point made twice would leave a crack).
    std::map<std::tuple<float, float, float>, int> seen;
    for (const Vec3& p : m.positions) ++seen[{p.x, p.y, p.z}];
    CHECK(seen.size() == m.positions.size());
    // Closed and consistently wound: each directed edge once, its reverse once.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const Triangle& t : m.triangles) {
      for (int k = 0; k < 3; ++k) {
        CHECK(t.position[k] < m.positions.size());
        CHECK(t.normal[k] == t.position[k]);
        ++directed[{t.position[k], t.position[(k + 1) % 3]}];
      }
      // cross(v1 - v0, v2 - v0) points out of the sphere (design.md section 1): the fast
      // path's back-face test keeps the near side.
      double c[3];
      face_cross(m, t, c);
      const Vec3 a = m.positions[t.position[0]];
      CHECK(dot(c, a) > 0);
    }
    CHECK(directed.size() == 3 * m.triangles.size());
    for (const auto& [edge, count] : directed) {
      CHECK(count == 1);
      CHECK(directed.count({edge.second, edge.first}) == 1);
    }
  }
}

namespace {

constexpr int kSize = 300;

// The spheres scene at divs 60 with the given sphere mesh.
Scene spheres_with(SphereRings rings) {
  BuiltinSceneOptions options;
  options.divs = 60;  // icosphere frequency 19: 7,220 triangles a sphere, against 7,200
  options.rings = rings;
  Scene scene;
  REQUIRE(make_builtin_scene("spheres", options, scene).ok());
  return scene;
}

}  // namespace

TEST_CASE("icosphere on the fast path: the spheres scene against the ray tracer, in every mode") {
  // The ray tracer draws true spheres, so its image is the same for every mesh.
  const Scene scene = spheres_with(SphereRings::icosphere);
  std::vector<std::uint8_t> traced(4 * kSize * kSize), fast(4 * kSize * kSize);
  std::vector<std::uint32_t> traced_ids(kSize * kSize), fast_ids(kSize * kSize);
  REQUIRE(
      raytrace(scene, {}, {traced.data(), kSize, kSize, 4 * kSize}, {}, {traced_ids.data(), kSize, kSize, kSize}).ok());
  // The spheres alone (ids 1..3): the floor's error is its two triangles', not the mesh's.
  for (std::uint32_t& id : traced_ids) id = id == 4 ? 0 : id;
  RendererSettings settings;
  settings.max_width = settings.max_height = kSize;
  settings.threads = 2;
  std::unique_ptr<Renderer> renderer;
  REQUIRE(Renderer::create(settings, renderer).ok());
  // Bars a little above what this machine measures (printed); Phong's the tightest, as
  // it converges to the exact image.
  auto error_of = [&](const Scene& s, Shading mode, FrameStats* stats) {
    REQUIRE(
        renderer
            ->render(s, mode, {fast.data(), kSize, kSize, 4 * kSize}, {}, {fast_ids.data(), kSize, kSize, kSize}, stats)
            .ok());
    for (std::uint32_t& id : fast_ids) id = id == 4 ? 0 : id;
    return compare_images({traced.data(), kSize, kSize, 4 * kSize, traced_ids.data(), kSize},
                          {fast.data(), kSize, kSize, 4 * kSize, fast_ids.data(), kSize}, 2);
  };
  const struct {
    Shading mode;
    double bar;
  } cases[] = {{Shading::flat, 3}, {Shading::gouraud, 2}, {Shading::phong, 0.5}};
  for (const auto& c : cases) {
    FrameStats stats;
    const ImageMetrics m = error_of(scene, c.mode, &stats);
    std::printf("icosphere %-7s divs 60 at %dx%d: interior RMSE %.3f, coverage mismatch %llu of %llu px\n",
                to_string(c.mode), kSize, kSize, m.rmse, static_cast<unsigned long long>(m.coverage_mismatch),
                static_cast<unsigned long long>(m.covered_a));
    INFO(to_string(c.mode));
    CHECK(m.pixels_compared > 10000);
    CHECK(m.rmse < c.bar);
    // A faceted silhouette sits within a hair of the true one.
    CHECK(m.coverage_mismatch < m.covered_a / 100);
    // About half of a closed mesh faces away and is culled.
    CHECK(stats.triangles_culled > stats.triangles_in * 2 / 5);
  }
  // Error per triangle, the reason for the mesh: at about the same count (7,220 a sphere
  // against the rings' 7,200) the icosphere's spheres are closer in every mode (printed).
  for (const auto& c : cases) {
    const double ico = error_of(scene, c.mode, nullptr).rmse;
    const double y = error_of(spheres_with(SphereRings::even_in_y), c.mode, nullptr).rmse;
    const double angle = error_of(spheres_with(SphereRings::even_in_angle), c.mode, nullptr).rmse;
    std::printf("%-7s divs 60 spheres, interior RMSE: rings y %.3f, rings angle %.3f, icosphere %.3f\n",
                to_string(c.mode), y, angle, ico);
    INFO(to_string(c.mode));
    CHECK(ico < y);
    CHECK(ico < angle);
  }
}
