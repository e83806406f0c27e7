// Shading inputs at the edge of what validation accepts (docs/design.md sections 2 and 11),
// in both rasterizers and, for the fast path, every ISA the CPU has: corner normals of any
// non-zero length (huge and denormal included) give the picture of their unit normals;
// orientations that are not rotations are refused; specular exponent 0 is lit, not matte;
// an OBJ file's normals of mixed lengths give the picture of unit ones.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "facet/io.hpp"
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

namespace {

constexpr int kSize = 48;
constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

// Unit corner normals in three different directions, all facing the camera.
const std::array<Vec3, 3> kUnitNormals = {Vec3{0, 0, -1}, Vec3{0.6f, 0, -0.8f}, Vec3{0, 0.6f, -0.8f}};

// One front-facing triangle filling most of the canvas at z 2.5 to 3.5, corner normals
// `normals`; with `unpaired` the normal array is stored in reverse so that normal index !=
// position index (the fast path then transforms each corner's normal on its own, not in
// project_block's vectorized blocks). Ambient, a point light near the camera and a
// directional light; specular 20, so that Phong shows a highlight.
Scene one_triangle(const std::array<Vec3, 3>& normals, bool unpaired, float specular = 20) {
  Model m;
  m.name = "tri";
  m.positions = {at_screen(4, 44, 2.5, kSize, kSize), at_screen(24, 3, 3.0, kSize, kSize),
                 at_screen(45, 40, 3.5, kSize, kSize)};
  Triangle t;
  for (int k = 0; k < 3; ++k) {
    t.position[k] = std::uint32_t(k);
    t.normal[k] = std::uint32_t(unpaired ? 2 - k : k);
  }
  m.normals = unpaired ? std::vector<Vec3>{normals[2], normals[1], normals[0]}
                       : std::vector<Vec3>{normals[0], normals[1], normals[2]};
  t.color = {220, 180, 140};
  m.triangles = {t};
  Scene s = scene_of({m}, specular);
  s.lights = {{LightType::ambient, 0.1f, {}},
              {LightType::point, 0.6f, {0.5f, 0.8f, -0.5f}},
              {LightType::directional, 0.3f, {-1, 1, -2}}};
  return s;
}

// The largest channel difference over pixels covered in both. Coverage must be identical,
// or, with `snapped` (the fast path against the reference: snapping moves edges by up to
// 1/512 px), differ on at most 2 pixels.
int max_difference(const FrameBuffers& a, const FrameBuffers& b, bool snapped = false) {
  int worst = 0, covered = 0, mismatch = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      INFO("pixel (" << x << ", " << y << ")");
      if (a.covered(x, y) != b.covered(x, y)) {
        ++mismatch;
        REQUIRE(snapped);
        REQUIRE(mismatch <= 2);
        continue;
      }
      if (!a.covered(x, y)) continue;
      ++covered;
      const auto p = a.pixel(x, y), q = b.pixel(x, y);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p[k] - q[k]));
    }
  REQUIRE(covered > 500);
  return worst;
}

// Renders `scene` with the reference and with the fast path at every supported ISA, and
// calls check(label, frame) on each frame.
void each_renderer(const Scene& scene, Shading mode,
                   const std::function<void(const std::string&, const FrameBuffers&)>& check) {
  FrameBuffers ref(kSize, kSize);
  const Status st = render_reference(scene, mode, ref.color_view(), ref.depth_view(), ref.id_view());
  REQUIRE_MESSAGE(st.ok(), describe(st));
  check("reference", ref);
  for (const Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    FrameBuffers fast(kSize, kSize);
    const Status fs = render_fast(scene, mode, isa, fast);
    REQUIRE_MESSAGE(fs.ok(), describe(fs));
    check("fast " + name(isa), fast);
  }
}

// The frames of `scene` against those of `unit` (same renderer, same ISA): identical
// coverage and every channel within `bar` levels.
void check_same_picture(const Scene& scene, const Scene& unit, int bar) {
  for (const Shading mode : kModes) {
    std::vector<FrameBuffers> expected;
    each_renderer(unit, mode, [&](const std::string&, const FrameBuffers& f) { expected.push_back(f); });
    std::size_t i = 0;
    each_renderer(scene, mode, [&](const std::string& label, const FrameBuffers& f) {
      const int worst = max_difference(f, expected[i++]);
      INFO(label << ", " << name(mode) << ": at most " << worst << " levels from the unit-normal frame");
      CHECK(worst <= bar);
    });
  }
}

}  // namespace

TEST_CASE("corner normals of length 10, 1 and 1 give the unit normals' picture") {
  // Before the fast path made its corner normals unit, flat and Phong weighted the long
  // corner ten times: up to 158 levels off here. One level allows for the last bits of the
  // normalized normal moving a rounding.
  std::array<Vec3, 3> long_first = kUnitNormals;
  long_first[0] = {10 * kUnitNormals[0].x, 10 * kUnitNormals[0].y, 10 * kUnitNormals[0].z};
  for (const bool unpaired : {false, true}) {
    const std::string layout = unpaired ? "normal index != position index" : "normal index == position index";
    INFO(layout);
    check_same_picture(one_triangle(long_first, unpaired), one_triangle(kUnitNormals, unpaired), 1);
  }
}

TEST_CASE("huge and denormal corner normals that pass validation give the unit normals' picture") {
  // Squared lengths that overflow (components near FLT_MAX) or underflow to 0 (denormal
  // components) in float: the output must still be that of the unit normals.
  const auto scaled = [](float s) {
    std::array<Vec3, 3> n = kUnitNormals;
    for (Vec3& v : n) v = {v.x * s, v.y * s, v.z * s};
    return n;
  };
  for (const float s : {3e38f, 1e-39f, 1e-41f, 0.5f}) {
    INFO("normals scaled by " << s);
    const Scene scene = one_triangle(scaled(s), false);
    REQUIRE(validate(scene).ok());
    check_same_picture(scene, one_triangle(kUnitNormals, false), 1);
    check_same_picture(one_triangle(scaled(s), true), one_triangle(kUnitNormals, true), 1);
  }
}

TEST_CASE("orientations that are not rotations are refused, rotations and reflections accepted") {
  Scene s = one_triangle(kUnitNormals, false);
  REQUIRE(validate(s).ok());
  SUBCASE("a skewed instance orientation") {
    s.instances[0].orientation.row[0] = {1, 0.5f, 0};
    const Status st = validate(s);
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message ==
          "instance 0: orientation is not a rotation: row 0 . row 0 = 1.250000, expected 1 (rows must be "
          "orthogonal unit vectors within 1e-3; use 'scale' to scale)");
  }
  SUBCASE("a scaled instance orientation") {
    s.instances[0].orientation = {{{2, 0, 0}, {0, 2, 0}, {0, 0, 2}}};
    CHECK(validate(s).code == StatusCode::invalid_scene);
  }
  SUBCASE("rows of unit length that are not orthogonal") {
    s.instances[0].orientation.row[1] = {0.6f, 0.8f, 0};
    const Status st = validate(s);
    CHECK(st.message ==
          "instance 0: orientation is not a rotation: row 0 . row 1 = 0.600000, expected 0 (rows must be "
          "orthogonal unit vectors within 1e-3; use 'scale' to scale)");
  }
  SUBCASE("a skewed camera orientation") {
    s.camera.orientation.row[2] = {0, 0.1f, 1};
    const Status st = validate(s);
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message.starts_with("camera: orientation is not a rotation: row 1 . row 2 = 0.100000"));
  }
  SUBCASE("rotations, a 4-decimal rotation and a reflection are accepted") {
    s.instances[0].orientation = rotation_y(37);
    s.camera.orientation = rotation_y(-123);
    CHECK(validate(s).ok());
    s.instances[0].orientation = {{{0.7071f, 0, -0.7071f}, {0, 1, 0}, {0.7071f, 0, 0.7071f}}};
    CHECK(validate(s).ok());
    s.instances[0].orientation = {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    CHECK(validate(s).ok());
  }
}

TEST_CASE("specular exponent 0 adds the light wherever R.V > 0; only -1 is matte") {
  // Corner normals toward the camera, one directional light from the camera: <N, L> = 1,
  // R = 2 N <N, L> - L = (0, 0, -1) and <R, V> = z > 0 at every visible point, so
  // I = 0.1 + 0.4 (diffuse) + 0.4 (specular, (R.V)^0 = 1) = 0.9: 200 * 0.9 = 180 on every
  // pixel; matte: 200 * 0.5 = 100. Before, the fast path treated 0 as matte.
  const std::array<Vec3, 3> toward = {Vec3{0, 0, -1}, Vec3{0, 0, -1}, Vec3{0, 0, -1}};
  for (const float specular : {0.0f, kMatte}) {
    Scene s = one_triangle(toward, false, specular);
    s.lights = {{LightType::ambient, 0.1f, {}}, {LightType::directional, 0.4f, {0, 0, -1}}};
    s.models[0].triangles[0].color = {200, 200, 200};
    const int expected = specular == 0 ? 180 : 100;
    for (const Shading mode : kModes)
      each_renderer(s, mode, [&](const std::string& label, const FrameBuffers& f) {
        int covered = 0, right = 0;
        for (int y = 0; y < kSize; ++y)
          for (int x = 0; x < kSize; ++x) {
            if (!f.covered(x, y)) continue;
            ++covered;
            right += f.pixel(x, y)[0] == expected;
          }
        INFO(label << ", " << name(mode) << ", specular " << specular << ": " << right << " of " << covered
                   << " pixels at " << expected);
        CHECK(covered > 500);
        CHECK(right == covered);
      });
  }
  // With a point light and off-axis normals, exponent 0 agrees with the reference in every
  // mode and ISA within the accuracy bar's 1 level.
  const Scene zero = one_triangle(kUnitNormals, false, 0.0f);
  for (const Shading mode : kModes) {
    FrameBuffers ref(kSize, kSize);
    bool first = true;
    each_renderer(zero, mode, [&](const std::string& label, const FrameBuffers& f) {
      if (first) {
        ref = f, first = false;
        return;
      }
      const int worst = max_difference(f, ref, true);
      INFO(label << ", " << name(mode) << ": at most " << worst << " levels from the reference");
      CHECK(worst <= 1);
    });
  }
}

TEST_CASE("an OBJ whose vn have mixed lengths renders as with unit vn") {
  // A 4x4-quad patch bulging toward the OBJ viewer (+z), smooth normals from the file:
  // the same directions written unit and with lengths 0.25 to 8. Loaded through facet_io
  // (z negated, winding reversed) and placed in front of the camera.
  const auto write_obj = [](const std::string& path, bool mixed) {
    std::string text;
    const int n = 4;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
        text +=
            "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(0.3 * (2 - x * x - y * y)) + "\n";
        const double nx = 0.6 * x, ny = 0.6 * y, nz = 1, len = std::sqrt(nx * nx + ny * ny + nz * nz);
        const double scale = mixed ? std::array<double, 4>{0.25, 1, 3, 8}[(i + 2 * j) % 4] : 1.0;
        text += "vn " + std::to_string(scale * nx / len) + " " + std::to_string(scale * ny / len) + " " +
                std::to_string(scale * nz / len) + "\n";
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
        text += "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b) + "//" +
                std::to_string(b) + " " + std::to_string(c) + "//" + std::to_string(c) + " " + std::to_string(d) +
                "//" + std::to_string(d) + "\n";
      }
    std::FILE* f = std::fopen(path.c_str(), "wb");
    REQUIRE(f);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  };
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string tag = std::to_string(std::rand()) + "-" + std::to_string(reinterpret_cast<std::uintptr_t>(&dir));
  const std::string unit_path = dir + "/facet-unit-vn-" + tag + ".obj",
                    mixed_path = dir + "/facet-mixed-vn-" + tag + ".obj";
  write_obj(unit_path, false);
  write_obj(mixed_path, true);
  const auto scene_from = [](const std::string& path) {
    Model m;
    const Status st = io::load_obj(path, io::ObjNormals::from_file, {230, 190, 150}, m);
    REQUIRE_MESSAGE(st.ok(), describe(st));
    Scene s = scene_of({m}, 20);
    s.instances[0].position = {0, 0, 3.2f};
    s.lights = {{LightType::ambient, 0.1f, {}},
                {LightType::point, 0.6f, {0.5f, 0.8f, -0.5f}},
                {LightType::directional, 0.3f, {-1, 1, -2}}};
    return s;
  };
  const Scene unit = scene_from(unit_path), mixed = scene_from(mixed_path);
  std::remove(unit_path.c_str());
  std::remove(mixed_path.c_str());
  check_same_picture(mixed, unit, 1);
}
