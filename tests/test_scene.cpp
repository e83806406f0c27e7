#include <doctest/doctest.h>

#include <cmath>

#include "facet/builtin_scenes.hpp"

using namespace facet;

TEST_CASE("sphere(divs) has (divs+1)*divs vertices and 2*divs^2 triangles") {
  const Model m = make_sphere(15, {255, 0, 0});
  CHECK(m.positions.size() == 16 * 15);
  CHECK(m.triangles.size() == 450);
  for (const Vec3& p : m.positions) CHECK(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) <= m.bounds_radius);
}

TEST_CASE("cube faces point outward: cross(v1-v0, v2-v0) agrees with the face normal") {
  const Model m = make_cube();
  REQUIRE(m.triangles.size() == 12);
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.positions[t.position[0]], b = m.positions[t.position[1]], c = m.positions[t.position[2]];
    const float ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const Vec3 n = m.normals[t.normal[0]];
    const float cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    CHECK(cx * n.x + cy * n.y + cz * n.z > 0);
  }
  CHECK(m.bounds_radius == doctest::Approx(std::sqrt(3.0f)));
}

TEST_CASE("built-in scenes build and validate") {
  for (std::string_view name : builtin_scene_names()) {
    Scene s;
    REQUIRE(make_builtin_scene(name, 15, s).ok());
    CHECK(validate(s).ok());
    CHECK(s.name == name);
  }
  Scene s;
  CHECK(make_builtin_scene("nope", 15, s).code == StatusCode::invalid_argument);
  CHECK(make_builtin_scene("spheres", 2, s).code == StatusCode::invalid_argument);
}

TEST_CASE("validation names the offending model, triangle, instance or light") {
  Scene s;
  REQUIRE(make_builtin_scene("shading", 15, s).ok());
  SUBCASE("normal index out of range") {
    s.models[0].triangles[3].normal[1] = 9;
    const Status st = validate(s);
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message == "model 0 'cube': triangle 3: normal index 9 out of range (model has 6 normals)");
  }
  SUBCASE("NaN position") {
    s.models[1].positions[5].y = NAN;
    CHECK(validate(s).message == "model 1 'sphere': position 5 is not finite");
  }
  SUBCASE("zero normal") {
    s.models[0].normals[2] = {0, 0, 0};
    CHECK(validate(s).message == "model 0 'cube': normal 2 is zero");
  }
  SUBCASE("non-positive scale") {
    s.instances[1].scale = 0;
    CHECK(validate(s).message == "instance 1: scale must be positive, got 0.000000");
  }
  SUBCASE("directional light without direction") {
    s.lights[1].vector = {0, 0, 0};
    CHECK(validate(s).message == "light 1: directional light has a zero direction");
  }
  SUBCASE("a 50 MB model name is cut at 64 bytes and says so") {
    s.models[0].name = std::string(50'000'000, 'x');
    s.models[0].normals[2] = {0, 0, 0};
    const Status st = validate(s);
    CHECK(st.message == "model 0 '" + std::string(64, 'x') + "... (50000000 bytes)': normal 2 is zero");
  }
  SUBCASE("a long model name in an instance's message is cut the same way") {
    s.models[0].name = std::string(100'000, 'y');
    s.instances[0].scale = 1e30f;  // its reach leaves the envelope
    const Status st = validate(s);
    CHECK(st.message.starts_with("instance 0: model 0 '" + std::string(64, 'y') + "... (100000 bytes)' at scale 1e+30"));
    CHECK(st.message.ends_with("outside the supported range (at most 1e+09)"));
    CHECK_FALSE(st.message.cut());
  }
  SUBCASE("corners at 3e38: the position that lies too far out, not 'call compute_bounds'") {
    Model& cube = s.models[0];
    cube.positions[0] = {3e38f, 3e38f, 3e38f};
    cube.positions[6] = {-3e38f, -3e38f, -3e38f};
    compute_bounds(cube);
    const Status st = validate(s);
    CHECK(st.code == StatusCode::invalid_scene);
    CHECK(st.message == "model 0 'cube': position 0 (3e+38, 3e+38, 3e+38) lies too far out: the bounding sphere of "
                        "the positions (radius 5.196e+38, center from the box's corner sum) overflows float, which "
                        "holds up to 3.403e+38");
  }
  SUBCASE("stale bounds: call compute_bounds") {
    s.models[1].bounds_radius = -1;
    CHECK(validate(s).message == "model 1 'sphere': bounding sphere (center (0, 0, 0), radius -1) is invalid: call "
                                 "compute_bounds after changing positions");
  }
}

TEST_CASE("rotation_y matches the book's MakeOYRotationMatrix") {
  const Mat3 m = rotation_y(90);
  CHECK(m.row[0].x == doctest::Approx(0).epsilon(1e-6));
  CHECK(m.row[0].z == doctest::Approx(-1));
  CHECK(m.row[2].x == doctest::Approx(1));
}

namespace {

// cross(v1 - v0, v2 - v0) of a triangle, in double.
void face_normal(const Model& m, const Triangle& t, double n[3]) {
  const Vec3 a = m.positions[t.position[0]], b = m.positions[t.position[1]], c = m.positions[t.position[2]];
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
  n[0] = uy * vz - uz * vy, n[1] = uz * vx - ux * vz, n[2] = ux * vy - uy * vx;
}

}  // namespace

TEST_CASE("sphere rings even in angle: same layout, rings at even latitudes, faces outward") {
  const int divs = 12;
  const Model book = make_sphere(divs, {255, 0, 0});
  const Model even = make_sphere(divs, {255, 0, 0}, SphereRings::even_in_angle);
  REQUIRE(even.positions.size() == book.positions.size());
  REQUIRE(even.triangles.size() == book.triangles.size());
  for (std::size_t t = 0; t < even.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) CHECK(even.triangles[t].position[k] == book.triangles[t].position[k]);
  for (int d = 0; d <= divs; ++d) {
    const Vec3 p = even.positions[std::size_t(d * divs)];
    CHECK(p.y == doctest::Approx(-std::cos(M_PI * d / divs)).epsilon(1e-6));
    CHECK(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) == doctest::Approx(1.0).epsilon(1e-6));
  }
  // The rings differ from the book's between the poles (d = 3: y = -0.5 against -0.707).
  CHECK(book.positions[3 * divs].y == doctest::Approx(-0.5));
  CHECK(even.positions[3 * divs].y == doctest::Approx(-std::sqrt(0.5)));
  // Every non-degenerate triangle faces away from the center (outward, section 1).
  int outward = 0;
  for (const Triangle& t : even.triangles) {
    double n[3];
    face_normal(even, t, n);
    const Vec3 a = even.positions[t.position[0]];
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length < 1e-9) continue;  // the pole triangles
    CHECK(n[0] * a.x + n[1] * a.y + n[2] * a.z > 0);
    ++outward;
  }
  CHECK(outward == 2 * divs * divs - 2 * divs);
}

TEST_CASE("the spheres floor as an N x N grid: the same plane and outline, facing up") {
  Scene book, grid;
  REQUIRE(make_builtin_scene("spheres", 15, book).ok());
  BuiltinSceneOptions options;
  options.divs = 15;
  CHECK(make_builtin_scene("spheres", options, grid).ok());  // the defaults: the same scene
  const Model& book_floor = book.models[book.instances[3].model];
  CHECK(grid.models[grid.instances[3].model].positions.size() == book_floor.positions.size());
  options.floor_divs = 8;
  REQUIRE(make_builtin_scene("spheres", options, grid).ok());
  CHECK(validate(grid).ok());
  const Model& floor = grid.models[grid.instances[3].model];
  CHECK(floor.triangles.size() == 2 * 8 * 8);
  CHECK(floor.positions.size() == 9 * 9);
  double area = 0;
  for (const Triangle& t : floor.triangles) {
    double n[3];
    face_normal(floor, t, n);
    CHECK(n[1] > 0);  // faces up, as the book's floor
    area += 0.5 * n[1];
  }
  // The trapezoid's area: mean of the far (98) and near (1.998) edges times the depth 48.99.
  CHECK(area == doctest::Approx(0.5 * (98 + 1.998) * (50 - 1.01)).epsilon(1e-5));
  for (const Vec3& p : floor.positions) {
    CHECK(p.y == 0);
    CHECK(p.z >= 1.01f);
    CHECK(p.z <= 50);
    // Inside the trapezoid: |x| grows linearly from 0.999 at z = 1.01 to 49 at z = 50.
    CHECK(std::fabs(p.x) <= 0.999 + (49 - 0.999) * (p.z - 1.01) / (50 - 1.01) + 1e-4);
  }
  CHECK(floor.bounds_radius >= book_floor.bounds_radius * 0.999f);
  options.floor_divs = 0;
  CHECK(make_builtin_scene("spheres", options, grid).code == StatusCode::invalid_argument);
  options.floor_divs = 1025;
  CHECK(make_builtin_scene("spheres", options, grid).code == StatusCode::invalid_argument);
}
