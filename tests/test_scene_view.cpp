// Borrowed scene views (facet/scene_view.hpp, docs/design.md section 4): a SceneView over
// the caller's arrays renders the equivalent Scene's pixels, depth and ids bit for bit, in
// every mode and at every ISA this CPU has, over a Model's own vectors (read in place),
// an interleaved 32-byte vertex buffer (position, normal, uv) with 32- and 16-bit index
// arrays and strided colors (read a chunk at a time), also with a tiny bin budget
// (flushes) and from pages made read-only with mprotect; validate(SceneView) and render
// refuse a broken view (index out of range, NaN, null array, short stride) naming where.
#include <doctest/doctest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "facet/scene_view.hpp"
#include "support/build_flavor.hpp"
#include "support/describe.hpp"
#include "support/frame_buffers.hpp"

using namespace facet;
using facet::test::describe;
using facet::test::FrameBuffers;
using facet::test::kSanitized;

namespace {

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};
constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};
constexpr int kSize = 160;

// The caller's vertex layout: 32 bytes, position, normal, texture coordinates.
struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
};
static_assert(sizeof(Vertex) == 32);

// A model's data in a caller's layout: one interleaved vertex buffer of max(positions,
// normals) entries (entry i: position i and normal i), per triangle six indices
// (positions, then normals) of type I, and RGBA colors (stride 4).
template <class I>
struct Interleaved {
  std::vector<Vertex> vertices;
  std::vector<I> indices;
  std::vector<std::uint8_t> rgba;

  explicit Interleaved(const Model& m) {
    const std::size_t n = std::max(m.positions.size(), m.normals.size());
    vertices.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = i < m.positions.size() ? m.positions[i] : m.positions[0];
      const Vec3 q = i < m.normals.size() ? m.normals[i] : m.normals[0];
      vertices[i] = {{p.x, p.y, p.z}, {q.x, q.y, q.z}, {float(i), -1.0f}};
    }
    for (const Triangle& t : m.triangles) {
      for (int k = 0; k < 3; ++k) indices.push_back(I(t.position[k]));
      for (int k = 0; k < 3; ++k) indices.push_back(I(t.normal[k]));
      rgba.insert(rgba.end(), {t.color.r, t.color.g, t.color.b, 0x5a});
    }
  }
  MeshView view(const Model& m, const void* vertex_base, const void* index_base, const void* color_base) const {
    MeshView v;
    v.name = m.name;
    const auto* vb = static_cast<const unsigned char*>(vertex_base);
    v.positions = vb + offsetof(Vertex, position);
    v.position_count = m.positions.size();
    v.position_stride = sizeof(Vertex);
    v.normals = vb + offsetof(Vertex, normal);
    v.normal_count = m.normals.size();
    v.normal_stride = sizeof(Vertex);
    v.index_type = sizeof(I) == 2 ? IndexType::uint16 : IndexType::uint32;
    v.indices = index_base;
    v.triangle_count = m.triangles.size();
    v.index_stride = 6 * sizeof(I);
    v.normal_indices = static_cast<const unsigned char*>(index_base) + 3 * sizeof(I);
    v.normal_index_stride = 6 * sizeof(I);
    v.colors = static_cast<const Color8*>(color_base);
    v.color_stride = 4;
    v.bounds_center = m.bounds_center;
    v.bounds_radius = m.bounds_radius;
    return v;
  }
  MeshView view(const Model& m) const { return view(m, vertices.data(), indices.data(), rgba.data()); }
};

SceneView view_of_scene(const Scene& s, const std::vector<MeshView>& meshes) {
  SceneView v;
  v.name = s.name;
  v.meshes = meshes;
  v.instances = s.instances;
  v.lights = s.lights;
  v.camera = s.camera;
  v.width = s.width;
  v.height = s.height;
  v.background = s.background;
  return v;
}

std::unique_ptr<Renderer> make_renderer(Isa isa, bool tiny_budget = false) {
  RendererSettings rs;
  rs.max_width = rs.max_height = kSize;
  rs.threads = 2;
  rs.isa = isa;
  if (tiny_budget) rs.bin_budget_bytes = 64 * 1024;
  std::unique_ptr<Renderer> r;
  const Status st = Renderer::create(rs, r);
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return r;
}

template <class S>
FrameBuffers draw(Renderer& r, const S& scene, Shading mode) {
  FrameBuffers fb(kSize, kSize);
  const Status st = r.render(scene, mode, fb.color_view(), fb.depth_view(), fb.id_view());
  REQUIRE_MESSAGE(st.ok(), describe(st));
  return fb;
}

Scene builtin(std::string_view name) {
  Scene s;
  REQUIRE(make_builtin_scene(name, kSanitized ? 8 : 15, s).ok());
  return s;
}

SceneView cube_scene(const std::vector<MeshView>& meshes, std::span<const Instance> instances, const Scene& lights) {
  SceneView v;
  v.meshes = meshes;
  v.instances = instances;
  v.lights = lights.lights;
  v.camera = lights.camera;
  v.width = v.height = kSize;
  return v;
}

}  // namespace

TEST_CASE("a view renders the equivalent Scene's pixels, depth and ids bit for bit, every mode and ISA") {
  for (std::string_view name : builtin_scene_names()) {
    CAPTURE(std::string(name));
    Scene s = builtin(name);
    s.width = s.height = kSize;
    std::vector<MeshView> own, wide, narrow;
    std::vector<Interleaved<std::uint32_t>> wide_data;
    std::vector<Interleaved<std::uint16_t>> narrow_data;
    wide_data.reserve(s.models.size());
    narrow_data.reserve(s.models.size());
    for (const Model& m : s.models) {
      own.push_back(view_of(m));
      wide.push_back(wide_data.emplace_back(m).view(m));
      REQUIRE(m.positions.size() <= 65536);
      narrow.push_back(narrow_data.emplace_back(m).view(m));
    }
    const SceneView views[] = {view_of_scene(s, own), view_of_scene(s, wide), view_of_scene(s, narrow)};
    const char* labels[] = {"the models' own vectors", "interleaved, uint32 indices", "interleaved, uint16 indices"};
    for (Isa isa : kIsas) {
      if (!isa_supported(isa)) continue;
      CAPTURE(std::string(to_string(isa)));
      for (bool tiny : {false, true}) {
        if (tiny && isa != Isa::scalar) continue;  // flushes: once is enough
        CAPTURE(tiny);
        auto r = make_renderer(isa, tiny);
        for (Shading mode : kModes) {
          CAPTURE(std::string(to_string(mode)));
          const FrameBuffers want = draw(*r, s, mode);
          for (int v = 0; v < 3; ++v) {
            const std::string label = labels[v];
            CAPTURE(label);
            const FrameBuffers got = draw(*r, views[v], mode);
            CHECK_MESSAGE(got.identical(want), got.differing_pixels(want), " pixels differ from the Scene's");
          }
        }
      }
    }
  }
}

TEST_CASE("a view of arrays on read-only pages (mprotect) draws the Scene's pixels") {
  const Scene s = [] {
    Scene out = builtin("spheres");
    out.width = out.height = kSize;
    return out;
  }();
  const long page = sysconf(_SC_PAGESIZE);
  std::vector<Interleaved<std::uint16_t>> data;
  data.reserve(s.models.size());
  for (const Model& m : s.models) data.emplace_back(m);
  // One mapping holding every model's three arrays, each at a page boundary.
  auto round_up = [&](std::size_t n) { return (n + std::size_t(page) - 1) / std::size_t(page) * std::size_t(page); };
  std::size_t bytes = 0;
  for (const auto& d : data)
    bytes += round_up(d.vertices.size() * sizeof(Vertex)) + round_up(d.indices.size() * 2) + round_up(d.rgba.size());
  void* map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  REQUIRE(map != MAP_FAILED);
  auto* at = static_cast<unsigned char*>(map);
  std::vector<MeshView> meshes;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto& d = data[i];
    unsigned char* v = at;
    std::memcpy(v, d.vertices.data(), d.vertices.size() * sizeof(Vertex));
    at += round_up(d.vertices.size() * sizeof(Vertex));
    unsigned char* x = at;
    std::memcpy(x, d.indices.data(), d.indices.size() * 2);
    at += round_up(d.indices.size() * 2);
    unsigned char* c = at;
    std::memcpy(c, d.rgba.data(), d.rgba.size());
    at += round_up(d.rgba.size());
    meshes.push_back(d.view(s.models[i], v, x, c));
  }
  REQUIRE(mprotect(map, bytes, PROT_READ) == 0);
  auto r = make_renderer(Isa::automatic);
  for (Shading mode : kModes) {
    CAPTURE(std::string(to_string(mode)));
    CHECK(draw(*r, view_of_scene(s, meshes), mode).identical(draw(*r, s, mode)));
  }
  munmap(map, bytes);
}

TEST_CASE("validate(SceneView) and render refuse a broken view, naming the mesh, triangle or array") {
  const Scene lights = builtin("shading");
  const Model cube = make_cube();
  const Interleaved<std::uint32_t> data(cube);
  Instance in;
  in.position = {0, 0, 5};
  in.orientation = rotation_y(30);
  const std::vector<Instance> instances{in};
  const std::string where = "model 0 '" + cube.name + "': ";
  auto r = make_renderer(Isa::automatic);

  struct Case {
    const char* what;
    std::function<void(MeshView&, Interleaved<std::uint32_t>&)> breakage;
    std::string message;  // "" when the view stays valid
  };
  const std::uint32_t np = std::uint32_t(cube.positions.size()), nn = std::uint32_t(cube.normals.size());
  const std::vector<Case> cases = {
      {"unchanged", [](MeshView&, Interleaved<std::uint32_t>&) {}, ""},
      {"the last position index", [&](MeshView&, Interleaved<std::uint32_t>& d) { d.indices[3 * 6 + 1] = np - 1; }, ""},
      {"a position index one past the end",
       [&](MeshView&, Interleaved<std::uint32_t>& d) { d.indices[3 * 6 + 1] = np; },
       where + "triangle 3: position index " + std::to_string(np) + " out of range (model has " + std::to_string(np) +
           " positions)"},
      {"the last normal index", [&](MeshView&, Interleaved<std::uint32_t>& d) { d.indices[5 * 6 + 5] = nn - 1; }, ""},
      {"a normal index one past the end",
       [&](MeshView&, Interleaved<std::uint32_t>& d) { d.indices[5 * 6 + 5] = nn; },
       where + "triangle 5: normal index " + std::to_string(nn) + " out of range (model has " + std::to_string(nn) +
           " normals)"},
      {"a NaN position",
       [](MeshView&, Interleaved<std::uint32_t>& d) { d.vertices[2].position[1] = std::numeric_limits<float>::quiet_NaN(); },
       where + "position 2 is not finite"},
      {"a zero normal",
       [](MeshView&, Interleaved<std::uint32_t>& d) {
         for (float& c : d.vertices[4].normal) c = 0;
       },
       where + "normal 4 is zero"},
      {"null positions", [](MeshView& v, Interleaved<std::uint32_t>&) { v.positions = nullptr; },
       where + "positions: null with count " + std::to_string(np)},
      {"null indices", [](MeshView& v, Interleaved<std::uint32_t>&) { v.indices = nullptr; },
       where + "indices: null with count " + std::to_string(cube.triangles.size())},
      {"a normal stride below a normal", [](MeshView& v, Interleaved<std::uint32_t>&) { v.normal_stride = 8; },
       where + "normals: stride 8 is smaller than a normal (12 bytes)"},
      {"an index stride below three indices", [](MeshView& v, Interleaved<std::uint32_t>&) { v.index_stride = 8; },
       where + "indices: stride 8 is smaller than a triangle's three indices (12 bytes)"},
      {"a color stride below a color", [](MeshView& v, Interleaved<std::uint32_t>&) { v.color_stride = 2; },
       where + "colors: stride 2 is smaller than a color (3 bytes)"},
      {"an extent past the address space",
       [](MeshView& v, Interleaved<std::uint32_t>&) { v.position_stride = std::numeric_limits<std::size_t>::max() / 4; },
       where + "positions: " + std::to_string(np) + " elements at stride " +
           std::to_string(std::numeric_limits<std::size_t>::max() / 4) + " overflow the address space"},
      {"2^32 triangles", [](MeshView& v, Interleaved<std::uint32_t>&) { v.triangle_count = std::size_t(1) << 32; },
       where + "4294967296 triangles, more than the 2^32 - 1 a model may have"},
  };
  for (const Case& c : cases) {
    const std::string what = c.what;
    CAPTURE(what);
    Interleaved<std::uint32_t> d = data;
    std::vector<MeshView> meshes{d.view(cube)};
    c.breakage(meshes[0], d);
    const SceneView v = cube_scene(meshes, instances, lights);
    const Status st = validate(v);
    FrameBuffers fb(kSize, kSize);
    fb.fill(7, 0.5f, 9);
    const Status drawn = r->render(v, Shading::phong, fb.color_view(), fb.depth_view(), fb.id_view());
    if (c.message.empty()) {
      CHECK_MESSAGE(st.ok(), describe(st));
      CHECK_MESSAGE(drawn.ok(), describe(drawn));
      continue;
    }
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message == c.message);
    CHECK(drawn.code == StatusCode::invalid_scene);
    CHECK(drawn.message == c.message);
    FrameBuffers untouched(kSize, kSize);
    untouched.fill(7, 0.5f, 9);
    CHECK_MESSAGE(fb.identical(untouched), "render wrote pixels for an invalid view");
  }
  // The same messages as for the owning Scene with the same defect.
  Scene s;
  s.width = s.height = kSize;
  s.models.push_back(cube);
  s.models[0].triangles[3].position[1] = np;
  s.instances = instances;
  Interleaved<std::uint32_t> d = data;
  d.indices[3 * 6 + 1] = np;
  const std::vector<MeshView> meshes{d.view(cube)};
  CHECK(validate(s).message == validate(cube_scene(meshes, instances, s)).message);
}

TEST_CASE("compute_bounds(MeshView) gives compute_bounds(Model)'s bits through any stride") {
  Model m = make_sphere(9, {255, 255, 255});
  for (Vec3& p : m.positions) p = {p.x * 3.1f + 0.7f, p.y - 2.3f, p.z * 0.37f};
  compute_bounds(m);
  const Interleaved<std::uint32_t> d(m);
  MeshView v = d.view(m);
  v.bounds_center = {};
  v.bounds_radius = -1;
  compute_bounds(v);
  CHECK(std::memcmp(&v.bounds_center, &m.bounds_center, sizeof(Vec3)) == 0);
  CHECK(std::memcmp(&v.bounds_radius, &m.bounds_radius, sizeof(float)) == 0);
}
