// Clusters skipped whole (SkipSettings::cluster_cull, facet::TriangleCluster), facing away
// or outside the view:
//   - a cluster's bounds hold what they claim: the ball every corner, the spread every
//     unit normal, the half heights and edges every triangle with area; three distinct
//     collinear corners rule the cluster out; the position range and pairing;
//   - over dense meshes seen from many places (far, close enough to cross the near plane,
//     grazing, off to a side), scaled, turned and mirrored instances and every mode, the
//     skip gives bit-identical color, 1/z and ids, and every triangle it skips is one the
//     cull drops: drawn and clipped counts are unchanged, and where no cluster is outside
//     the view, off-screen and between-centers too, and back + zero-area + cluster counts
//     add up to the same;
//   - it skips most back faces of a dense sphere, the same for 1 and 2 threads, none of a
//     plain Scene (no prepared clusters) or a curved frame.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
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

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

double dist(const Vec3& a, const float c[3]) {
  const double d[3] = {double(a.x) - c[0], double(a.y) - c[1], double(a.z) - c[2]};
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

std::unique_ptr<Renderer> make_renderer(int threads, bool cluster_cull) {
  RendererSettings s;
  s.max_width = 640, s.max_height = 640, s.threads = threads;
  s.skips.cluster_cull = cluster_cull;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(s, r);
  REQUIRE_MESSAGE(st.ok(), "Renderer::create: ", describe(st));
  return r;
}

template <class S>
FrameBuffers render(Renderer& r, const S& scene, int w, int h, Shading mode, FrameStats& stats) {
  FrameBuffers fb(w, h);
  fb.fill(0x5A, -7.0f, 0xDEADBEEF);
  const Status st = r.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view(), &stats);
  REQUIRE_MESSAGE(st.ok(), "render: ", describe(st));
  return fb;
}

Mat3 rotation(double ax, double ay) {  // about x, then y
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay);
  Mat3 m;
  m.row[0] = {float(cy), float(sy * sx), float(sy * cx)};
  m.row[1] = {0.0f, float(cx), float(-sx)};
  m.row[2] = {float(-sy), float(cy * sx), float(cy * cx)};
  return m;
}

// One dense mesh (a sphere of `rings`, or a tessellated floor) seen from `view` cases.
struct ViewCase {
  const char* what;
  Vec3 position;
  float scale;
  Mat3 orientation;
  bool mirror;
};

Scene one_instance(const Model& model, const ViewCase& v, int w, int h) {
  Scene s;
  s.name = v.what;
  s.width = w, s.height = h;
  s.models.push_back(model);
  Instance in;
  in.position = v.position;
  in.scale = v.scale;
  in.orientation = v.orientation;
  if (v.mirror) in.orientation.row[0] = {-in.orientation.row[0].x, -in.orientation.row[0].y, -in.orientation.row[0].z};
  in.specular = 30;
  s.instances.push_back(in);
  s.lights = {Light{LightType::ambient, 0.2f, {}}, Light{LightType::point, 0.5f, {2, 1, 0}},
              Light{LightType::directional, 0.3f, {1, 4, 4}}};
  return s;
}

std::vector<ViewCase> view_cases() {
  return {
      {"far", {0, 0, 60}, 1, {}, false},
      {"far and small", {0.3f, -0.2f, 400}, 1, {}, false},
      {"middle", {0, 0, 4}, 1, {}, false},
      {"close, filling the view", {0, 0, 1.6f}, 1, rotation(0.3, 0.7), false},
      {"crossing the near plane", {0.2f, 0.1f, 1.2f}, 1, rotation(1.1, 0.2), false},
      {"off to the side", {3.5f, 1.2f, 5}, 1, rotation(0.5, -0.4), false},
      {"scaled up, turned", {0, -1, 12}, 3.5f, rotation(-0.8, 2.1), false},
      {"scaled down", {0.1f, 0.05f, 1.8f}, 0.25f, rotation(0.2, 0.2), false},
      {"mirrored", {0.4f, 0, 3}, 1, rotation(0.6, 1.3), true},
      {"grazing the edge of the view", {2.2f, 0, 3}, 1, rotation(1.4, 0.1), false},
      {"half out of the view, right", {2.6f, 0.3f, 4}, 1, rotation(0.2, 0.9), false},
      {"half out of the view, below and left", {-1.4f, -1.2f, 3}, 1.2f, rotation(2.0, 0.4), true},
      {"just past the top edge", {0, 3.3f, 5}, 1, {}, false},
  };
}

// Counts the skip must leave as they are, and the causes it may move into its own: a
// cluster facing away holds only triangles the cull drops as back faces or flat, one
// outside the view only triangles it drops (by any cause, facing first).
void check_same_triangles(const FrameStats& on, const FrameStats& off) {
  CHECK(on.triangles_in == off.triangles_in);
  CHECK(on.triangles_culled == off.triangles_culled);
  CHECK(on.triangles_binned == off.triangles_binned);
  CHECK(on.triangles_clipped == off.triangles_clipped);
  CHECK(off.culled_back_cluster + off.culled_outside_cluster == 0);
  if (on.culled_outside_cluster == 0) {
    CHECK(on.culled_off_screen == off.culled_off_screen);
    CHECK(on.culled_between_centers == off.culled_between_centers);
    CHECK(on.culled_back_face + on.culled_zero_area + on.culled_back_cluster ==
          off.culled_back_face + off.culled_zero_area);
  } else {
    CHECK(on.culled_off_screen + on.culled_between_centers <= off.culled_off_screen + off.culled_between_centers);
    CHECK(on.culled_back_face + on.culled_zero_area + on.culled_back_cluster <=
          off.culled_back_face + off.culled_zero_area);
  }
  CHECK(on.fragments_shaded == off.fragments_shaded);
}

}  // namespace

TEST_CASE("a cluster's bounds hold for its triangles") {
  for (SphereRings rings : {SphereRings::even_in_y, SphereRings::even_in_angle}) {
    const Model m = make_sphere(40, Color8{200, 0, 0}, rings);
    PreparedScene p;
    Scene s;
    s.models.push_back(m);
    s.instances.push_back(Instance{});
    REQUIRE(PreparedScene::prepare(s, p).ok());
    const std::size_t n = (m.triangles.size() + kClusterTriangles - 1) / kClusterTriangles;
    int usable = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const TriangleCluster& k = p.clusters(0)[c];
      const std::size_t end = std::min(m.triangles.size(), (c + 1) * kClusterTriangles);
      std::uint32_t lo = UINT32_MAX, hi = 0;
      bool paired = true;
      for (std::size_t t = c * kClusterTriangles; t < end; ++t) {
        const Triangle& tri = m.triangles[t];
        for (int i = 0; i < 3; ++i) {
          CHECK(dist(m.positions[tri.position[i]], k.center) <= k.radius);
          lo = std::min(lo, tri.position[i]);
          hi = std::max(hi, tri.position[i]);
          paired = paired && tri.normal[i] == tri.position[i];
        }
        if (!(k.spread < INFINITY)) continue;
        const Vec3 &a = m.positions[tri.position[0]], &b = m.positions[tri.position[1]], &d = m.positions[tri.position[2]];
        const double e1[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
        const double e2[3] = {double(d.x) - a.x, double(d.y) - a.y, double(d.z) - a.z};
        const double e3[3] = {double(d.x) - b.x, double(d.y) - b.y, double(d.z) - b.z};
        const double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2],
                     nz = e1[0] * e2[1] - e1[1] * e2[0];
        const double twice = std::sqrt(nx * nx + ny * ny + nz * nz);
        if (twice == 0) continue;  // two equal corners (a pole): no area, no bound
        const double dn[3] = {nx / twice - k.axis[0], ny / twice - k.axis[1], nz / twice - k.axis[2]};
        CHECK(std::sqrt(dn[0] * dn[0] + dn[1] * dn[1] + dn[2] * dn[2]) <= k.spread);
        auto len = [](const double* e) { return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]); };
        const double longest = std::max({len(e1), len(e2), len(e3)});
        CHECK(0.5 * twice / longest >= k.min_half_height);
        CHECK(longest >= k.min_longest_edge);
      }
      CHECK(k.position_lo == lo);
      CHECK(k.position_hi == hi);
      CHECK(k.paired == std::uint32_t(paired));
      usable += k.spread < INFINITY;
    }
    CHECK(usable > int(n) * 3 / 4);
  }

  // Three distinct collinear corners: the snapped area may take either sign.
  Scene s;
  Model m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, -1}};
  m.triangles = {Triangle{{0, 1, 3}, {0, 0, 0}, {}}, Triangle{{0, 1, 2}, {0, 0, 0}, {}}};
  compute_bounds(m);
  s.models.push_back(m);
  PreparedScene p;
  REQUIRE(PreparedScene::prepare(s, p).ok());
  CHECK_FALSE(p.clusters(0)[0].spread < INFINITY);
  // Two equal corners: no area, left out of the bounds; the other triangle sets them.
  s.models[0].triangles[1] = Triangle{{0, 0, 2}, {0, 0, 0}, {}};
  REQUIRE(PreparedScene::prepare(s, p).ok());
  const TriangleCluster& k = p.clusters(0)[0];
  CHECK(k.spread < 1e-6f);
  CHECK(k.min_half_height == doctest::Approx(0.5 / std::sqrt(2.0)).epsilon(1e-5));
}

TEST_CASE("skipping back-facing clusters changes no pixel and no decision") {
  auto on = make_renderer(2, true);
  auto off = make_renderer(2, false);
  const int w = 640, h = 480;
  std::vector<std::pair<std::string, Model>> models = {
      {"sphere divs 300", make_sphere(300, Color8{30, 200, 60})},
      {"sphere divs 60, rings even in angle", make_sphere(60, Color8{200, 90, 30}, SphereRings::even_in_angle)},
      {"icosphere", make_icosphere(icosphere_frequency(120), Color8{40, 60, 220})},
  };
  std::uint64_t skipped = 0, back = 0, outside = 0;
  for (const auto& entry : models) {
    // Not a structured binding: clang before 16 cannot capture one in INFO's lambda.
    const std::string& model_name = entry.first;
    const Model& model = entry.second;
    for (const ViewCase& v : view_cases()) {
      PreparedScene prepared;
      REQUIRE(PreparedScene::prepare(one_instance(model, v, w, h), prepared).ok());
      for (Shading mode : kModes) {
        INFO(model_name, ", ", std::string(v.what), ", ", name(mode));
        FrameStats a, b;
        const FrameBuffers want = render(*off, prepared, w, h, mode, b);
        const FrameBuffers got = render(*on, prepared, w, h, mode, a);
        CHECK(got.identical(want));
        check_same_triangles(a, b);
        skipped += a.culled_back_cluster;
        back += b.culled_back_face;
        outside += a.culled_outside_cluster;
      }
    }
  }
  // Most back faces go by cluster (measured: 66% over these views, 2.58M of 3.93M).
  CHECK(double(skipped) > 0.6 * double(back));
  CHECK(outside > 100000);
}

TEST_CASE("the built-in scenes, dense, at 600x600: the same pixels, most back faces skipped") {
  auto on = make_renderer(2, true);
  auto off = make_renderer(2, false);
  for (std::string_view scene_name : builtin_scene_names()) {
    BuiltinSceneOptions o;
    o.divs = 200;
    o.floor_divs = 40;
    Scene s;
    REQUIRE(make_builtin_scene(scene_name, o, s).ok());
    PreparedScene prepared;
    REQUIRE(PreparedScene::prepare(s, prepared).ok());
    for (Shading mode : kModes) {
      INFO(scene_name, ", ", name(mode));
      FrameStats a, b;
      const FrameBuffers want = render(*off, prepared, s.width, s.height, mode, b);
      const FrameBuffers got = render(*on, prepared, s.width, s.height, mode, a);
      CHECK(got.identical(want));
      check_same_triangles(a, b);
      CHECK(double(a.culled_back_cluster) > 0.5 * double(b.culled_back_face));
    }
  }
}

TEST_CASE("cluster counts are the same for 1 and 2 threads; none without clusters or in curved frames") {
  Scene s;
  BuiltinSceneOptions o;
  o.divs = 150;
  REQUIRE(make_builtin_scene("spheres", o, s).ok());
  PreparedScene prepared;
  REQUIRE(PreparedScene::prepare(s, prepared).ok());
  auto one = make_renderer(1, true);
  auto two = make_renderer(2, true);
  FrameStats a, b, plain, curved;
  const FrameBuffers fa = render(*one, prepared, s.width, s.height, Shading::phong, a);
  const FrameBuffers fb = render(*two, prepared, s.width, s.height, Shading::phong, b);
  CHECK(fa.identical(fb));
  CHECK(a.culled_back_cluster > 0);
  CHECK(a.culled_back_cluster == b.culled_back_cluster);
  CHECK(a.culled_back_face == b.culled_back_face);
  CHECK(a.culled_outside_cluster == b.culled_outside_cluster);
  CHECK(a.culled_back_face + a.culled_zero_area + a.culled_off_screen + a.culled_between_centers +
            a.culled_back_cluster + a.culled_outside_cluster ==
        a.triangles_culled);
  // A plain Scene has no prepared clusters: every triangle goes through the cull, to the
  // same pixels.
  const FrameBuffers fp = render(*two, s, s.width, s.height, Shading::phong, plain);
  CHECK(plain.culled_back_cluster + plain.culled_outside_cluster == 0);
  CHECK(fp.identical(fb));
  // A curved frame draws the patch of a triangle facing away at a silhouette.
  (void)render(*two, prepared, s.width, s.height, Shading::curved, curved);
  CHECK(curved.culled_back_cluster + curved.culled_outside_cluster == 0);
}
