// The reference rasterizer's three shading modes: tiny scenes with pixel values worked
// out by hand, and the chapter's claims measured on the built-in scenes.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "facet/builtin_scenes.hpp"
#include "facet/reference.hpp"
#include "reference_test_helpers.hpp"

using namespace facet;
using facet::test::at_screen;
using facet::test::Canvas;
using facet::test::scene_of;
using facet::test::TriangleSoup;

namespace {

// pixel = min(255, floor(c * I + 0.5)), written out independently of the library.
int level(double channel, double illumination) {
  return int(std::min(255.0, std::floor(channel * illumination + 0.5)));
}

void check_pixel(const Canvas& c, int x, int y, int r, int g, int b) {
  const auto p = c.pixel(x, y);
  INFO("pixel (" << x << ", " << y << ") = (" << p[0] << ", " << p[1] << ", " << p[2] << ", " << p[3] << ")");
  CHECK(p[0] == r);
  CHECK(p[1] == g);
  CHECK(p[2] == b);
  CHECK(p[3] == 255);
}

const Vec3 kTowardCamera{0, 0, -1};
// Unit corner normals with <N, (0, 0, -1)> = 1, 0.8 and 0.6 (3-4-5 triangles).
const std::array<Vec3, 3> kFannedNormals = {Vec3{0, 0, -1}, Vec3{0.6f, 0, -0.8f}, Vec3{0.8f, 0, -0.6f}};

// 8x8 canvas, the triangle with screen corners s0 = (0.5, 0.5), s1 = (6.5, 0.5),
// s2 = (0.5, 6.5) (pixel centers), at camera depths z0, z1, z2. At pixel center (cx, cy)
// its screen barycentrics are l1 = (cx - 0.5)/6, l2 = (cy - 0.5)/6, l0 = 1 - l1 - l2.
Scene corner_triangle(double z0, double z1, double z2, const std::array<Vec3, 3>& normals, Color8 color) {
  TriangleSoup soup;
  soup.add({at_screen(0.5, 0.5, z0, 8, 8), at_screen(6.5, 0.5, z1, 8, 8), at_screen(0.5, 6.5, z2, 8, 8)}, normals,
           color);
  return scene_of({soup.model});
}

// Ambient 0.2 plus a directional light of 0.5 shining from the camera's side: a unit
// corner normal N gives I = 0.2 + 0.5 <N, (0, 0, -1)>, so the fanned normals give 0.7,
// 0.6 and 0.5.
void add_front_light(Scene& s) {
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::directional, 0.5f, {0, 0, -1}}};
}

}  // namespace

TEST_CASE("flat: one value per triangle, at the centroid, with a point light and specular") {
  // Camera-space triangle (-1,-1,2) (-1,2,2) (2,-1,2), N = (0,0,-1): centroid C = (0,0,2).
  // On an 8x8 canvas x_s = 4 + 4x, y_s = 4 - 4y; it covers the pixel centers with
  // x + y < 1, i.e. px - py < 4 (px - py = 4 lies on its right edge, which the fill rule
  // leaves out): 64 - (4 + 3 + 2 + 1) = 54 pixels.
  // Point light 0.6 at (2,0,0): L = (2,0,-2), <N,L>/|L| = 2/(2 sqrt 2) = 0.7071068.
  // R = 2N<N,L> - L = (0,0,-4) - (2,0,-2) = (-2,0,-2), V = -C = (0,0,-2):
  // <R,V>/(|R||V|) = 4/(2 sqrt 2 * 2) = 0.7071068, squared (s = 2) = 0.5.
  // I = 0.2 + 0.6 (0.7071068 + 0.5) = 0.9242641: 255 -> 235.69 -> 236, 128 -> 118.31 -> 118.
  TriangleSoup soup;
  soup.add({Vec3{-1, -1, 2}, Vec3{-1, 2, 2}, Vec3{2, -1, 2}}, kTowardCamera, {255, 128, 0});
  Scene s = scene_of({soup.model}, 2.0f);
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {2, 0, 0}}};
  const double illumination = 0.2 + 0.6 * (1 / std::sqrt(2.0) + 0.5);
  REQUIRE(level(255, illumination) == 236);
  Canvas c(8, 8);
  REQUIRE(c.render(s, Shading::flat).ok());
  int covered = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      CHECK(c.covered(x, y) == (x - y < 4));
      if (!c.covered(x, y)) continue;
      ++covered;
      check_pixel(c, x, y, 236, 118, 0);
    }
  CHECK(covered == 54);
}

TEST_CASE("flat: the normal is the normalized mean of the corner normals") {
  // Mean of (0,0,-1), (0.6,0,-0.8), (0.8,0,-0.6) is (1.4, 0, -2.4)/3; normalized, its
  // <N, (0,0,-1)> = 2.4 / sqrt(1.4^2 + 2.4^2) = 2.4 / sqrt(7.72) = 0.8637789.
  // I = 0.2 + 0.5 * 0.8637789 = 0.6318894: 200 -> 126.38 -> 126, 100 -> 63.19 -> 63.
  Scene s = corner_triangle(2, 2, 2, kFannedNormals, {200, 100, 0});
  add_front_light(s);
  Canvas c(8, 8);
  REQUIRE(c.render(s, Shading::flat).ok());
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      if (c.covered(x, y)) check_pixel(c, x, y, 126, 63, 0);
  CHECK(c.covered(2, 2));
}

TEST_CASE("gouraud: corner illuminations interpolated, perspective-correct") {
  // Corner illuminations 0.7, 0.6, 0.5 (fanned normals, front light), color (200, 40, 0).
  SUBCASE("constant depth: plain screen-space interpolation") {
    Scene s = corner_triangle(2, 2, 2, kFannedNormals, {200, 40, 0});
    add_front_light(s);
    Canvas c(8, 8);
    REQUIRE(c.render(s, Shading::gouraud).ok());
    check_pixel(c, 0, 0, 140, 28, 0);  // s0 itself (on a top and a left edge): 0.7
    check_pixel(c, 3, 0, 130, 26, 0);  // l = (1/2, 1/2, 0): 0.65
    check_pixel(c, 2, 2, 120, 24, 0);  // l = (1/3, 1/3, 1/3): 0.6
    // l = (1/6, 2/6, 3/6): (0.7 + 1.2 + 1.5)/6 = 0.5666667: 113.33 -> 113, 22.67 -> 23.
    check_pixel(c, 2, 3, 113, 23, 0);
    CHECK_FALSE(c.covered(6, 0));  // s1: on the right edge s1 -> s2, not a top or left edge
    CHECK_FALSE(c.covered(0, 6));  // s2: likewise
    CHECK_FALSE(c.covered(3, 3));  // on s1 -> s2
  }
  SUBCASE("corner depths 2, 4, 4: a = sum(l_i a_i / z_i) / sum(l_i / z_i)") {
    Scene s = corner_triangle(2, 4, 4, kFannedNormals, {200, 40, 0});
    add_front_light(s);
    Canvas c(8, 8);
    REQUIRE(c.render(s, Shading::gouraud).ok());
    // Pixel (2, 2), l = 1/3 each: 1/z = (1/2 + 1/4 + 1/4)/3 = 1/3;
    // I = (0.7/2 + 0.6/4 + 0.5/4)/3 / (1/3) = 0.625 (screen-linear would be 0.6).
    check_pixel(c, 2, 2, 125, 25, 0);
    CHECK(c.depth_at(2, 2) == doctest::Approx(1.0 / 3.0));
    // Pixel (3, 0), l = (1/2, 1/2, 0): 1/z = 1/4 + 1/8 = 0.375;
    // I = (0.7/4 + 0.6/8) / 0.375 = 0.6666667: 133.33 -> 133, 26.67 -> 27 (linear: 130).
    check_pixel(c, 3, 0, 133, 27, 0);
    CHECK(c.depth_at(3, 0) == doctest::Approx(0.375));
  }
}

TEST_CASE("phong: interpolated normal, normalized per pixel") {
  Scene s = corner_triangle(2, 2, 2, kFannedNormals, {200, 100, 0});
  add_front_light(s);
  Canvas c(8, 8);
  REQUIRE(c.render(s, Shading::phong).ok());
  check_pixel(c, 0, 0, 140, 70, 0);  // N = (0,0,-1): 0.7
  // Pixel (2, 2): N ~ (1.4, 0, -2.4), <N,L>/|N| = 0.8637789, I = 0.6318894 -> 126, 63.
  check_pixel(c, 2, 2, 126, 63, 0);
  // Pixel (3, 0): N ~ (0.3, 0, -0.9), 0.9/sqrt(0.9) = 0.9486833, I = 0.6743416:
  // 134.87 -> 135, 67.43 -> 67 (Gouraud gives 0.65 here: 130, 65).
  check_pixel(c, 3, 0, 135, 67, 0);
}

TEST_CASE("phong: P recovered from (x', y', 1/z), point light and specular per pixel") {
  // Corner depths 2, 4, 4, all normals (0,0,-1); point light 0.6 at (1,0,0); s = 10.
  Scene s = corner_triangle(2, 4, 4, {kTowardCamera, kTowardCamera, kTowardCamera}, {200, 100, 0});
  s.instances[0].specular = 10;
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {1, 0, 0}}};
  Canvas c(8, 8);
  REQUIRE(c.render(s, Shading::phong).ok());
  // Expected I at camera-space P with N = (0,0,-1), written out:
  //   L = (1,0,0) - P, <N,L> = P.z, diffuse = P.z/|L|;
  //   R = 2N<N,L> - L = (P.x - 1, P.y, -P.z), V = -P, <R,V> = -P.x(P.x - 1) - P.y^2 + P.z^2.
  const auto expected = [](double x, double y, double z) {
    const double lx = 1 - x, ly = -y, lz = -z;
    const double l_len = std::sqrt(lx * lx + ly * ly + lz * lz);
    const double diffuse = z / l_len;
    const double r_dot_v = -x * (x - 1) - y * y + z * z;
    const double v_len = std::sqrt(x * x + y * y + z * z);
    const double cosine = r_dot_v / (l_len * v_len);  // |R| = |L|: a reflection
    return 0.2 + 0.6 * (diffuse + std::pow(cosine, 10));
  };
  // Pixel (2, 2): 1/z = 1/3, z = 3; x' = (2.5/8 - 0.5) = -0.1875, y' = 0.5 - 2.5/8 = 0.1875;
  // P = (-0.5625, 0.5625, 3): |L| = sqrt(11.7578125) = 3.4289667, diffuse = 3/|L| = 0.8748991;
  // <R,V> = 7.8046875, |V| = sqrt(9.6328125) = 3.1036772, cosine = 0.7333574, ^10 = 0.0449942;
  // I = 0.2 + 0.6 (0.8748991 + 0.0449942) = 0.7519360: 200 -> 150.39 -> 150, 100 -> 75.19 -> 75.
  const double i22 = expected(-0.5625, 0.5625, 3);
  CHECK(i22 == doctest::Approx(0.7519360).epsilon(1e-6));
  check_pixel(c, 2, 2, 150, 75, 0);
  // Pixel (3, 0): 1/z = 0.375, z = 8/3; x' = 3.5/8 - 0.5 = -0.0625, y' = 0.5 - 0.5/8 = 0.4375;
  // P = (-1/6, 7/6, 8/3): diffuse 0.8503904, cosine 0.6076698, ^10 = 0.0068655;
  // I = 0.7143536: 200 -> 142.87 -> 143, 100 -> 71.44 -> 71.
  const double i30 = expected(-1.0 / 6, 7.0 / 6, 8.0 / 3);
  CHECK(i30 == doctest::Approx(0.7143536).epsilon(1e-6));
  check_pixel(c, 3, 0, 143, 71, 0);
  MESSAGE("phong P recovery: I(2,2) = " << i22 << ", I(3,0) = " << i30);
}

// ---- the chapter's claims on the built-in scenes ------------------------------------

namespace {

struct Rendered {
  Canvas canvas;
  Rendered(const Scene& s, Shading mode, int size) : canvas(size, size) {
    REQUIRE(canvas.render(s, mode).ok());
  }
};

// Triples of neighbouring pixels examined, how many jump, and the largest jump.
struct SecondDifferences {
  int triples = 0, jumps = 0, largest = 0;
};

bool deep_inside(const Canvas& c, int x, int y, std::uint32_t id, int margin) {
  for (int dy = -margin; dy <= margin; ++dy)
    for (int dx = -margin; dx <= margin; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= c.width || v >= c.height || c.id_at(u, v) != id) return false;
    }
  return true;
}

int channel_difference(const Canvas& c, int x0, int y0, int x1, int y1) {
  const auto a = c.pixel(x0, y0), b = c.pixel(x1, y1);
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// A facet edge is a jump in value; a smooth shading has at most a kink. The second
// difference |a(x-1) - 2 a(x) + a(x+1)| of the largest channel separates the two: it is
// the jump's height at a facet edge and a level or two of rounding on a smooth gradient,
// however steep. Counted along rows and columns over triples deep inside instance `id`.
SecondDifferences count_second_differences(const Canvas& c, std::uint32_t id, int threshold, int margin = 2) {
  SecondDifferences n;
  const auto value = [&](int x, int y) {
    const auto p = c.pixel(x, y);
    return std::max({p[0], p[1], p[2]});
  };
  for (int y = 1; y + 1 < c.height; ++y)
    for (int x = 1; x + 1 < c.width; ++x) {
      if (!deep_inside(c, x, y, id, margin + 1)) continue;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int d = std::abs(value(x - dx, y - dy) - 2 * value(x, y) + value(x + dx, y + dy));
        ++n.triples;
        n.largest = std::max(n.largest, d);
        if (d > threshold) ++n.jumps;
      }
    }
  return n;
}

}  // namespace

TEST_CASE("chapter claim: flat shading of a sphere shows facets that Phong removes") {
  // Figures 13-2 and 13-9, on `spheres` at its own 600x600 and divs 15.
  Scene s;
  REQUIRE(make_builtin_scene("spheres", 15, s).ok());
  const Rendered flat(s, Shading::flat, 600), phong(s, Shading::phong, 600);
  const std::string names[] = {"red", "green", "blue"};
  for (std::uint32_t id : {1u, 2u, 3u}) {
    const SecondDifferences f = count_second_differences(flat.canvas, id, 6);
    const SecondDifferences p = count_second_differences(phong.canvas, id, 6);
    REQUIRE(f.triples > 10000);
    REQUIRE(p.triples == f.triples);  // same coverage, same triples
    const double flat_share = double(f.jumps) / f.triples, phong_share = double(p.jumps) / p.triples;
    MESSAGE("spheres 600x600 divs 15, " << names[id - 1] << " sphere, " << f.triples
            << " triples: second difference > 6 levels in flat " << 100 * flat_share << "% (largest "
            << f.largest << "), phong " << 100 * phong_share << "% (largest " << p.largest << ")");
    // Facet edges are everywhere in flat; Phong keeps only the steep but smooth
    // highlights of s = 500 (red, blue), where the curvature itself is that large.
    CHECK(flat_share > 0.03);
    CHECK(phong_share < 0.0025);
    CHECK(p.jumps * 20 < f.jumps);
  }
}

namespace {

// Mean green level over the (2r+1)^2 pixels around (x, y).
double mean_green(const Canvas& c, int x, int y, int r) {
  double sum = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) sum += c.pixel(x + dx, y + dy)[1];
  return sum / ((2 * r + 1) * (2 * r + 1));
}

}  // namespace

TEST_CASE("chapter claim: a point light close to a face, dark center in Gouraud, bright in Phong") {
  // Figures 13-7, 13-8 and 13-10, on `close-light` at 600x600.
  Scene s;
  REQUIRE(make_builtin_scene("close-light", 15, s).ok());
  const Rendered gouraud(s, Shading::gouraud, 600), phong(s, Shading::phong, 600);
  // The face's center is the model point (1, 0, 0): world = position + O (1, 0, 0), and
  // the camera sits at the origin with identity orientation in this scene.
  const Instance& face = s.instances[0];
  const double x = face.position.x + face.orientation.row[0].x;
  const double y = face.position.y + face.orientation.row[1].x;
  const double z = face.position.z + face.orientation.row[2].x;
  const int px = int(300 + x / z * 600), py = int(300 - y / z * 600);
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) REQUIRE(gouraud.canvas.id_at(px + dx, py + dy) == 1);
  const double g = mean_green(gouraud.canvas, px, py, 2), p = mean_green(phong.canvas, px, py, 2);
  int gouraud_brightest = 0;
  for (int v = 0; v < 600; ++v)
    for (int u = 0; u < 600; ++u)
      if (gouraud.canvas.id_at(u, v) == 1) gouraud_brightest = std::max(gouraud_brightest, gouraud.canvas.pixel(u, v)[1]);
  MESSAGE("close-light 600x600, face center pixel (" << px << ", " << py << "), mean green over 5x5: gouraud " << g
          << ", phong " << p << "; brightest gouraud pixel on the face " << gouraud_brightest);
  // Phong evaluates the center itself, 3.4 units from the light; Gouraud interpolates the
  // corners, which see the light farther away and at a much larger angle to the normal:
  // its center is far darker, and no Gouraud pixel on the face gets near Phong's center.
  CHECK(p - g > 60);
  CHECK(p > 1.4 * g);
  CHECK(gouraud_brightest < p - 40);
}

TEST_CASE("chapter claim: Gouraud removes the jump across the diagonal of each cube face") {
  // Figures 13-1 and 13-3, on `shading` at 600x600: flat gives the two triangles of a face
  // slightly different values (different centroids); Gouraud interpolates the same corner
  // values along their shared diagonal, so the face is continuous.
  Scene s;
  REQUIRE(make_builtin_scene("shading", 15, s).ok());
  const Rendered flat(s, Shading::flat, 600), gouraud(s, Shading::gouraud, 600);
  // A face is a cube instance (ids 1, 2) and a color: the six colors differ in which
  // channels are non-zero, and shading keeps that.
  const auto face_of = [](const Canvas& c, int x, int y) {
    const auto p = c.pixel(x, y);
    return int(c.id_at(x, y)) * 8 + (p[0] > 0) + 2 * (p[1] > 0) + 4 * (p[2] > 0);
  };
  struct FaceSteps {
    int pixels = 0, flat_step = 0, gouraud_step = 0;
  };
  std::map<int, FaceSteps> faces;
  for (int y = 2; y < 598; ++y)
    for (int x = 2; x < 598; ++x) {
      const std::uint32_t id = gouraud.canvas.id_at(x, y);
      if (id != 1 && id != 2) continue;
      const int face = face_of(gouraud.canvas, x, y);
      bool inner = true;  // the 5x5 neighbourhood lies on the same face in both images
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          inner = inner && face_of(gouraud.canvas, x + dx, y + dy) == face && face_of(flat.canvas, x + dx, y + dy) == face;
      if (!inner) continue;
      FaceSteps& f = faces[face];
      ++f.pixels;
      f.flat_step = std::max({f.flat_step, channel_difference(flat.canvas, x, y, x + 1, y),
                              channel_difference(flat.canvas, x, y, x, y + 1)});
      f.gouraud_step = std::max({f.gouraud_step, channel_difference(gouraud.canvas, x, y, x + 1, y),
                                 channel_difference(gouraud.canvas, x, y, x, y + 1)});
    }
  int flat_largest = 0, large_faces = 0;
  for (const auto& [face, f] : faces) {
    MESSAGE("shading 600x600, cube " << face / 8 - 1 << " face (channel mask " << face % 8 << "), " << f.pixels
            << " interior pixels: largest neighbour step flat " << f.flat_step << ", gouraud " << f.gouraud_step);
    if (f.pixels < 500) continue;
    ++large_faces;
    CHECK(f.gouraud_step <= 1);  // rounding of a smooth gradient, no jump
    flat_largest = std::max(flat_largest, f.flat_step);
  }
  CHECK(large_faces >= 4);
  CHECK(flat_largest >= 2);  // flat does show the diagonal, if faintly at this light distance
}
