// Depth order and continuity on the fast path (docs/design.md section 12, "Depth" and
// "Continuity"), at every ISA this CPU has:
//   - exact ties: a mesh drawn twice, the first submitted instance keeps every pixel, for
//     threads 1 and 2 and the smallest and default bin budgets;
//   - coplanar but differently triangulated: which surface shows is decided by float
//     rounding of 1/z (a near-tie, not a tie), but identically for any thread count and
//     budget;
//   - nearly coplanar: a second copy nearer by a relative eps (scaled by 1 - eps about the
//     camera, the same pixels) wins every pixel once eps reaches kSeparation, at depths
//     from the near plane to 1e8; the test prints, per depth, the smallest eps of 2^-k that
//     wins every pixel (1/z precision, quoted in docs/design.md section 12);
//   - continuity: moving the camera sideways in steps from 1e-4 to 1 pixel changes the
//     owning triangle only at pixels next to a triangle edge (never a hole or a jump inside
//     a face) and Phong colors inside faces by at most kSteps' levels a step (1 level for
//     steps up to 1e-2 px).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "binning/tile_bins.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "geometry/triangle_setup.hpp"
#include "support/build_flavor.hpp"
#include "support/coverage_count.hpp"
#include "support/screen_meshes.hpp"

using namespace facet;
using namespace facet::test;

namespace {

constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};
constexpr int kSide = 256;
// A nearer copy at relative distance 2^-16 wins every pixel, at every depth and ISA
// (measured: 2^-17 suffices, 2^-18 does not; the printed table). Not the float 1/z
// buffer's 2^-24: the 1/z plane comes from float camera-space corners and is stepped in
// float across a tile row (docs/design.md section 4).
constexpr double kSeparation = 1.0 / (1 << 16);
// Phong colors inside faces, per camera step (steps of at most 1e-2 px may move a color by
// one rounding; larger steps follow the shading's gradient: measured 3 levels at 0.1 px
// and 20 at 1 px, on a specular highlight of exponent 50).
struct StepBound {
  double step;
  int levels;
};
constexpr StepBound kSteps[] = {{1e-4, 1}, {1e-3, 1}, {1e-2, 1}, {0.1, 4}, {1.0, 24}};

std::unique_ptr<Renderer> make_renderer(Isa isa, int threads, bool min_budget) {
  RendererSettings rs;
  rs.max_width = rs.max_height = kSide;
  rs.threads = threads;
  rs.isa = isa;
  if (min_budget) {
    const std::size_t tiles = std::size_t(pipeline::tiles_for(kSide)) * std::size_t(pipeline::tiles_for(kSide));
    rs.bin_budget_bytes = (tiles + 1) * sizeof(pipeline::BinBlock) +
                          (16 + 2 * pipeline::kMaxPiecesPerTriangle) * pipeline::kTriangleRecordBytes;
  }
  std::unique_ptr<Renderer> r;
  REQUIRE(Renderer::create(rs, r).ok());
  return r;
}

// Two instances of models a and b (b after a), each at `scale` about the camera.
Scene pair(const Model& a, const Model& b, float scale_a, float scale_b) {
  Scene s = index_scene(a, kSide, kSide, {}, scale_a);
  Model mb = b;
  compute_bounds(mb);
  s.models.push_back(mb);
  Instance second = s.instances[0];
  second.model = 1;
  second.scale = scale_b;
  s.instances.push_back(second);
  return s;
}

struct Ids {
  std::vector<std::uint32_t> id;
  long first = 0, second = 0;
};
Ids render_ids(Renderer& r, const Scene& s) {
  std::vector<std::uint8_t> rgba(std::size_t(kSide) * kSide * 4);
  Ids out;
  out.id.resize(std::size_t(kSide) * kSide);
  REQUIRE(r.render(s, Shading::flat, {rgba.data(), kSide, kSide, kSide * 4}, {}, {out.id.data(), kSide, kSide, kSide})
              .ok());
  for (std::uint32_t v : out.id) out.first += v == 1, out.second += v == 2;
  return out;
}

Model grid_model(unsigned seed, bool planar) {
  return jittered_grid(2.5, 3.5, 25, 25, 10.0, 0.24, planar ? 3.0 : 2.0, planar ? 3.0 : 6.0, seed).model(kSide, kSide);
}

// The same tilted plane as `grid_model(seed, true)`'s outline, cut along other diagonals:
// corners on the plane z = 3 + x / 2 (camera space), rounded to float.
Model tilted(const Model& m) {
  Model out = m;
  for (Vec3& p : out.positions) {
    // Keep the screen position and move the point along its ray onto the plane.
    const double t = (3.0) / (double(p.z) - 0.5 * double(p.x));  // z' = 3 + x'/2 with (x', z') = t (x, z)
    p = {float(t * p.x), float(t * p.y), float(t * p.z)};
  }
  return out;
}

}  // namespace

TEST_CASE("depth: exact ties keep the first instance; near-ties are stable across threads and budgets") {
  const Model a = grid_model(5, false);
  const Model flat_a = tilted(grid_model(11, true)), flat_b = tilted(grid_model(12, true));
  for (Isa isa : kAllIsas) {
    if (!isa_supported(isa)) continue;
    CAPTURE(std::string(to_string(isa)));
    std::vector<std::uint32_t> near_tie;
    for (int threads : {1, 2})
      for (bool min : {true, false}) {
        CAPTURE(threads);
        CAPTURE(min);
        auto r = make_renderer(isa, threads, min);
        const Ids tie = render_ids(*r, pair(a, a, 1.0f, 1.0f));
        CHECK(tie.first > 50000);
        CHECK_MESSAGE(tie.second == 0, "the second of two identical instances won ", tie.second, " pixels");
        const Ids coplanar = render_ids(*r, pair(flat_a, flat_b, 1.0f, 1.0f));
        CHECK(coplanar.first + coplanar.second > 50000);
        if (near_tie.empty()) {
          near_tie = coplanar.id;
          MESSAGE(std::string(to_string(isa)), ": coplanar, different triangulations: the second surface shows at ",
                  coplanar.second, " of ", coplanar.first + coplanar.second, " pixels");
        } else {
          CHECK_MESSAGE(coplanar.id == near_tie, "a near-tie resolved differently with other threads or budget");
        }
      }
  }
}

TEST_CASE("depth: a copy nearer by a relative 2^-16 wins every pixel, from the near plane to 1e8") {
  const Model a = grid_model(5, false);
  // Depths: the mesh's nearest corner just beyond z = 1 (scale 1/2: depths 1..3), then 1e2..1e8.
  const double scales[] = {0.5, 1, 1e2, 1e4, 1e6, 1e8 / 6};
  std::string table = "smallest eps = 2^-k at which the nearer copy wins every pixel (worst ISA):\n";
  for (double scale : scales) {
    int worst_k = 40;
    for (Isa isa : kAllIsas) {
      if (!isa_supported(isa)) continue;
      CAPTURE(std::string(to_string(isa)));
      CAPTURE(scale);
      auto r = make_renderer(isa, 2, false);
      // The nearer copy submitted second: it must win on depth, not on submission order.
      const double eps_sep = kSeparation;
      const Ids sep = render_ids(*r, pair(a, a, float(scale), float(scale * (1 - eps_sep))));
      CHECK(sep.second > 50000);
      CHECK_MESSAGE(sep.first == 0, "the farther copy kept ", sep.first, " pixels at eps ", eps_sep);
      int k = 10;
      for (; k <= 30; ++k) {
        const float s2 = float(scale * (1 - std::ldexp(1.0, -k)));
        if (s2 == float(scale)) break;
        if (render_ids(*r, pair(a, a, float(scale), s2)).first != 0) break;
      }
      worst_k = std::min(worst_k, k - 1);
    }
    char line[120];
    std::snprintf(line, sizeof line, "  depths %.3g to %.3g: 2^-%d\n", 2.0 * scale, 6.0 * scale, worst_k);
    table += line;
  }
  MESSAGE(table);
}

TEST_CASE("continuity: tiny camera steps change pixels only next to edges, never inside a face") {
  const Model grid = grid_model(21, false);
  Model sphere = make_sphere(kSanitized ? 16 : 40, {255, 255, 255});
  for (Vec3& p : sphere.positions) p = {p.x, p.y, p.z + 4.0f};
  for (Isa isa : kAllIsas) {
    if (!isa_supported(isa)) continue;
    CAPTURE(std::string(to_string(isa)));
    auto r = make_renderer(isa, 2, false);
    for (const Model* m : {&grid, static_cast<const Model*>(&sphere)}) {
      Scene indexed = index_scene(*m, kSide, kSide);
      Scene lit = indexed;
      for (Triangle& t : lit.models[0].triangles) t.color = {200, 180, 160};
      lit.instances[0].specular = 50;
      Light point, directional;
      point.type = LightType::point, point.intensity = 0.6f, point.vector = {2, 1, 0};
      directional.type = LightType::directional, directional.intensity = 0.2f, directional.vector = {1, 4, 4};
      lit.lights = {lit.lights[0], point, directional};
      lit.lights[0].intensity = 0.2f;
      ColorFrame before(kSide, kSide), after(kSide, kSide), lit_before(kSide, kSide), lit_after(kSide, kSide);
      double x = 0;
      REQUIRE(r->render(indexed, Shading::flat, before.view()).ok());
      REQUIRE(r->render(lit, Shading::phong, lit_before.view()).ok());
      for (const StepBound& bound : kSteps) {
        const double step = bound.step;
        CAPTURE(step);
        // The nearest corner is at z >= 1.4: a camera move of step z / H moves every corner
        // by at most step pixels.
        for (int n = 0; n < 3; ++n) {
          x += step * 1.4 / kSide;
          indexed.camera.position.x = lit.camera.position.x = float(x);
          REQUIRE(r->render(indexed, Shading::flat, after.view()).ok());
          REQUIRE(r->render(lit, Shading::phong, lit_after.view()).ok());
          long inside_changes = 0, changes = 0;
          int interior_step = 0;
          for (int py = 0; py < kSide; ++py)
            for (int px = 0; px < kSide; ++px) {
              const std::size_t i = std::size_t(py) * kSide + px;
              const std::uint32_t o = owner_at(before, i);
              // Inside a face: the pixel and its 3x3 neighbourhood have one owner before.
              bool inside = o != 0 && px > 0 && py > 0 && px + 1 < kSide && py + 1 < kSide;
              for (int dy = -1; dy <= 1 && inside; ++dy)
                for (int dx = -1; dx <= 1 && inside; ++dx) inside = owner_at(before, i + dy * kSide + dx) == o;
              const bool changed = owner_at(after, i) != o;
              changes += changed;
              inside_changes += inside && changed;
              if (inside && !changed)
                for (int c = 0; c < 3; ++c)
                  interior_step = std::max(interior_step, std::abs(int(lit_before.rgba[i * 4 + c]) - int(lit_after.rgba[i * 4 + c])));
            }
          CHECK_MESSAGE(inside_changes == 0, inside_changes, " pixels inside faces changed owner (of ", changes, ")");
          CHECK_MESSAGE(interior_step <= bound.levels, "Phong colors inside faces moved by ", interior_step);
          std::swap(before.rgba, after.rgba);
          std::swap(lit_before.rgba, lit_after.rgba);
        }
      }
    }
  }
}
