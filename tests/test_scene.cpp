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
