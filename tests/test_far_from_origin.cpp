// Far from the origin (docs/design.md section 12, "Far from the origin"): the same meshes
// moved so that they project to the same pixels, at distances D = 1, 10, ..., 1e6, in two
// ways:
//   - instance: the mesh scaled by D and placed D times as far (instance scale D, position
//     D c); the lights scaled with it, so every direction is unchanged;
//   - camera: the camera at (D, -D/2, D) and the mesh and lights moved by the same offset
//     (exact in float at these D), so camera space is unchanged.
// Each frame is compared with D = 1 instance (the same model): pixels whose owning
// triangle differs (flat, index colors: coverage and which triangle), pixels differing in
// coverage, and the largest channel difference under Gouraud and Phong lighting over the
// pixels covered in both. The test prints the table that docs/design.md section 12 quotes
// (`build/test_far_from_origin`) and asserts the bounds stated there, at every ISA.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "support/coverage_count.hpp"
#include "support/screen_meshes.hpp"

using namespace facet;
using namespace facet::test;

namespace {

constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};
constexpr int kSide = 256;
constexpr float kCenterZ = 4.0f;  // the meshes' model origin in camera space, (0, 0, 4)

// Bounds asserted (docs/design.md section 12). The camera offset leaves camera space
// exact, so nothing may change; the instance scale rounds each camera-space coordinate
// once more (2^-24 relative), which moves a snapped corner by at most one sub-pixel.
constexpr long kMaxOwnerShare = 1000;  // at most 1 owner change per this many covered pixels
constexpr int kMaxColorDifference = 1;

struct Mesh {
  std::string name;
  Model model;  // relative to (0, 0, kCenterZ)
  Shading lit_mode;
};

Model centered(Model m) {
  for (Vec3& p : m.positions) p.z = float(double(p.z) - kCenterZ);
  return m;
}

std::vector<Mesh> meshes() {
  std::vector<Mesh> out;
  const double s = kSide;
  ScreenMesh grid = jittered_grid(3.3, 2.7, 40, 40, (s - 6) / 40, 0.24, 2.0, 6.0, 7);
  out.push_back({"jittered grid", centered(grid.model(kSide, kSide)), Shading::phong});
  out.push_back({"fan", centered(fan(0.5 * s + 0.137, 0.5 * s - 0.291, 0.47 * s, 1000, 3).model(kSide, kSide)), Shading::gouraud});
  out.push_back({"sub-pixel cells", centered(jittered_grid(50.2, 60.9, 200, 200, 0.35, 0.24, 3.0, 5.0, 9).model(kSide, kSide)),
                 Shading::phong});
  Model sphere = make_sphere(48, {255, 255, 255});
  for (Vec3& p : sphere.positions) p = {p.x * 1.5f, p.y * 1.5f, p.z * 1.5f};
  out.push_back({"sphere", sphere, Shading::phong});
  return out;
}

// The scene of `mesh` at distance `d`, moved the given way; `indexed`: ambient 1 and index
// colors (flat), else lit in one color.
Scene placed(const Mesh& mesh, double d, bool on_camera, bool indexed) {
  const float f = float(d);
  const Vec3 offset = on_camera ? Vec3{f, -0.5f * f, f} : Vec3{};
  const float k = on_camera ? 1.0f : f;  // the scale of the whole configuration
  Scene s = index_scene(mesh.model, kSide, kSide, {offset.x, offset.y, offset.z + k * kCenterZ}, k);
  s.camera.position = offset;
  if (!indexed) {
    for (Triangle& t : s.models[0].triangles) t.color = {200, 180, 160};
    s.instances[0].specular = 50;
    s.lights.clear();
    Light ambient, point, directional;
    ambient.intensity = 0.2f;
    point.type = LightType::point, point.intensity = 0.6f;
    point.vector = {offset.x + k * 2.0f, offset.y + k * 1.0f, offset.z - k * 1.0f};
    directional.type = LightType::directional, directional.intensity = 0.2f, directional.vector = {1, 4, 4};
    s.lights = {ambient, point, directional};
  }
  return s;
}

struct Row {
  long owners = 0, coverage = 0, covered = 0;
  int color = 0;
};

}  // namespace

TEST_CASE("far from the origin: the same pixels at distances 1 to 1e6, offset on the instance or the camera") {
  const std::vector<Mesh> list = meshes();
  const double distances[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6};
  Row table[7][2];  // per distance, instance and camera: the worst over meshes and ISAs
  for (Isa isa : kAllIsas) {
    if (!isa_supported(isa)) continue;
    RendererSettings rs;
    rs.max_width = rs.max_height = kSide;
    rs.threads = 2;
    rs.isa = isa;
    std::unique_ptr<Renderer> renderer;
    REQUIRE(Renderer::create(rs, renderer).ok());
    for (const Mesh& mesh : list) {
      CAPTURE(mesh.name);
      CAPTURE(to_string(isa));
      ColorFrame base_index(kSide, kSide), base_lit(kSide, kSide);
      REQUIRE(renderer->render(placed(mesh, 1, false, true), Shading::flat, base_index.view()).ok());
      REQUIRE(renderer->render(placed(mesh, 1, false, false), mesh.lit_mode, base_lit.view()).ok());
      for (int di = 0; di < 7; ++di)
        for (int way = 0; way < 2; ++way) {
          CAPTURE(distances[di]);
          CAPTURE(way == 0 ? "instance" : "camera");
          const Scene si = placed(mesh, distances[di], way == 1, true), sl = placed(mesh, distances[di], way == 1, false);
          REQUIRE(validate(si).ok());
          ColorFrame index(kSide, kSide), lit(kSide, kSide);
          REQUIRE(renderer->render(si, Shading::flat, index.view()).ok());
          REQUIRE(renderer->render(sl, mesh.lit_mode, lit.view()).ok());
          Row r;
          for (std::size_t i = 0; i < index.pixels(); ++i) {
            const std::uint32_t a = owner_at(base_index, i), b = owner_at(index, i);
            r.covered += a != 0;
            r.owners += a != b;
            r.coverage += (a != 0) != (b != 0);
            if (base_lit.rgba[i * 4 + 3] == 255 && lit.rgba[i * 4 + 3] == 255)
              for (int ch = 0; ch < 3; ++ch)
                r.color = std::max(r.color, std::abs(int(base_lit.rgba[i * 4 + ch]) - int(lit.rgba[i * 4 + ch])));
          }
          if (way == 1) {
            CHECK_MESSAGE(r.owners == 0, r.owners, " pixels changed owner with the camera offset");
            CHECK_MESSAGE(r.color == 0, "colors changed by ", r.color, " with the camera offset");
          } else {
            CHECK_MESSAGE(r.owners * kMaxOwnerShare <= r.covered, r.owners, " of ", r.covered, " pixels changed owner");
            CHECK_MESSAGE(r.color <= kMaxColorDifference, "colors changed by ", r.color);
          }
          Row& t = table[di][way];
          t.owners = std::max(t.owners, r.owners);
          t.coverage = std::max(t.coverage, r.coverage);
          t.covered = std::max(t.covered, r.covered);
          t.color = std::max(t.color, r.color);
        }
    }
  }
  std::string out =
      "far from the origin, 256x256, worst mesh and ISA (owner changes / coverage changes / largest color "
      "difference):\n| distance | instance scaled | camera offset |\n| ---: | ---: | ---: |\n";
  for (int di = 0; di < 7; ++di) {
    char line[160];
    std::snprintf(line, sizeof line, "| %g | %ld / %ld / %d | %ld / %ld / %d |\n", distances[di], table[di][0].owners,
                  table[di][0].coverage, table[di][0].color, table[di][1].owners, table[di][1].coverage, table[di][1].color);
    out += line;
  }
  MESSAGE(out);
}
