// Seeded random scenes for differential testing (tests/test_differential.cpp): one seed
// gives the same scene on every platform (the generator draws from std::mt19937_64, whose
// sequence the standard fixes, and maps the bits to numbers itself: the standard's
// distributions are not reproducible across libraries). Every scene passes validate():
// coordinates, scales and intensities stay far inside the envelope of docs/design.md
// section 12.
//
// Kinds of scene:
//   grid     a jittered grid mesh in camera space (shared edges), depths 0.3 to 15
//   aligned  a grid whose corners sit on half-pixel positions at depth 2 or 4, on a canvas
//            whose height is a power of two, so that projection and snapping are exact and
//            pixel centers lie exactly on edges: both rasterizers must agree on every pixel
//   subpixel a grid of cells 0.2 to 0.9 px wide
//   near     a grid whose depths dip behind the near plane z = 1, some corners exactly on it
//   slivers  a fan of thin spokes and long thin triangles over it
//   objects  spheres, cubes and random triangles as instances under a random camera,
//            some partly behind the near plane, some far, some sub-pixel
// Grid kinds are also moved, with the camera, by one random rigid transform (world
// coordinates change, camera-space ones only by rounding), except `aligned`, which must
// stay exact, and `near`: its triangles lying exactly on z = 1 come back from the move a
// rounding error behind or in front of the plane, so one renderer keeps what the other
// clips (seen: 1228 px of seed 1170 before this rule). Any kind may add a second instance of the same geometry in other
// colors (an exact depth tie everywhere: the first instance must keep every pixel).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/scene.hpp"
#include "facet/shading.hpp"

namespace facet::test {

enum class SceneKind { grid, aligned, subpixel, near, slivers, objects };

inline const char* to_string(SceneKind k) {
  switch (k) {
    case SceneKind::grid: return "grid";
    case SceneKind::aligned: return "aligned";
    case SceneKind::subpixel: return "subpixel";
    case SceneKind::near: return "near";
    case SceneKind::slivers: return "slivers";
    case SceneKind::objects: return "objects";
  }
  return "?";
}

struct RandomScene {
  std::uint64_t seed = 0;
  SceneKind kind = SceneKind::grid;
  Shading shading = Shading::phong;
  bool depth_tie = false;  // instance 1 repeats instance 0's geometry exactly
  Scene scene;

  // One paragraph naming everything that was drawn, for a failure message.
  std::string summary() const {
    std::string s;
    char buf[256];
    std::snprintf(buf, sizeof buf, "kind %s, %dx%d, %s%s, %zu instances, %zu lights\n", to_string(kind), scene.width,
                  scene.height, facet::to_string(shading), depth_tie ? ", depth tie" : "", scene.instances.size(),
                  scene.lights.size());
    s += buf;
    const Camera& c = scene.camera;
    std::snprintf(buf, sizeof buf,
                  "  camera at (%.9g, %.9g, %.9g), orientation rows (%.6g %.6g %.6g) (%.6g %.6g %.6g)\n", c.position.x,
                  c.position.y, c.position.z, c.orientation.row[0].x, c.orientation.row[0].y, c.orientation.row[0].z,
                  c.orientation.row[1].x, c.orientation.row[1].y, c.orientation.row[1].z);
    s += buf;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      const Instance& in = scene.instances[i];
      const Model& m = scene.models[in.model];
      std::snprintf(buf, sizeof buf,
                    "  instance %zu: model '%s' (%zu triangles), at (%.9g, %.9g, %.9g), scale %.6g, specular %g\n", i,
                    m.name.c_str(), m.triangles.size(), in.position.x, in.position.y, in.position.z, in.scale,
                    in.specular);
      s += buf;
    }
    for (const Light& l : scene.lights) {
      std::snprintf(buf, sizeof buf, "  light %s %.4g (%.6g, %.6g, %.6g)\n",
                    l.type == LightType::ambient ? "ambient"
                    : l.type == LightType::point ? "point"
                                                 : "directional",
                    l.intensity, l.vector.x, l.vector.y, l.vector.z);
      s += buf;
    }
    return s;
  }
};

namespace random_scene_detail {

struct Rng {
  std::mt19937_64 bits;
  explicit Rng(std::uint64_t seed) : bits(seed) {}
  double u01() { return double(bits() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * u01(); }
  int range(int lo, int hi) { return lo + int(bits() % std::uint64_t(hi - lo + 1)); }  // [lo, hi]
  bool chance(double p) { return u01() < p; }
  double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, u01()); }
  template <class T, std::size_t N>
  T pick(const T (&items)[N]) {
    return items[bits() % N];
  }
};

inline Vec3 make_vec(double x, double y, double z) { return {float(x), float(y), float(z)}; }

// A rotation from a random unit quaternion (w, x, y, z).
inline Mat3 random_rotation(Rng& r) {
  double q[4], n = 0;
  do {
    n = 0;
    for (double& v : q) v = r.uniform(-1, 1), n += v * v;
  } while (n < 1e-3 || n > 1);
  n = std::sqrt(n);
  for (double& v : q) v /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 m;
  m.row[0] = make_vec(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y));
  m.row[1] = make_vec(2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x));
  m.row[2] = make_vec(2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y));
  return m;
}

inline Vec3 apply(const Mat3& m, Vec3 v) {
  auto dot = [&](const Vec3& a) { return double(a.x) * v.x + double(a.y) * v.y + double(a.z) * v.z; };
  return make_vec(dot(m.row[0]), dot(m.row[1]), dot(m.row[2]));
}

// Faces the camera at the origin (docs/design.md section 1), in double.
inline bool faces_camera(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return nx * a.x + ny * a.y + nz * a.z < 0;
}

// The camera-space point at depth z that projects to screen (xs, ys) (docs/design.md
// section 1, inverted); exact in float for dyadic inputs and a power-of-two height.
inline Vec3 at_screen(double xs, double ys, double z, int width, int height) {
  return make_vec((xs - 0.5 * width) * z / height, (0.5 * height - ys) * z / height, z);
}

inline Color8 clamp_color(double r, double g, double b) {
  auto c = [](double v) { return std::uint8_t(std::clamp(v, 0.0, 255.0)); };
  return {c(r), c(g), c(b)};
}

// Adds triangle (a, b, c) of positions/normals already in `m`, turned to face the camera.
inline void add_facing(Model& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, Color8 color) {
  if (!faces_camera(m.positions[a], m.positions[b], m.positions[c])) std::swap(b, c);
  Triangle t;
  t.position[0] = t.normal[0] = a;
  t.position[1] = t.normal[1] = b;
  t.position[2] = t.normal[2] = c;
  t.color = color;
  m.triangles.push_back(t);
}

// A grid mesh over the screen rectangle [x0, x1] x [y0, y1] (pixels) with nx x ny cells,
// corners jittered by up to `jitter` of a cell, depth from `depth(u, v)` with u, v in
// [0, 1]; `half_pixel` rounds each corner to a multiple of 0.5 px; `cells_at_least_a_pixel`
// lowers nx and ny so that cells are not thinner than a pixel (sub-pixel meshes are their
// own kind: on a 1 px high canvas, 24 rows of cells would be one). Colors and normals are
// smooth over the grid, so neighbouring triangles differ little (a pixel that snapping
// moves across a shared edge stays close to the reference's).
template <class Depth>
Model grid_mesh(Rng& r, const char* name, int width, int height, double x0, double y0, double x1, double y1, int nx,
                int ny, double jitter, bool half_pixel, bool cells_at_least_a_pixel, Depth depth) {
  Model m;
  if (cells_at_least_a_pixel) nx = std::clamp(int(x1 - x0), 1, nx), ny = std::clamp(int(y1 - y0), 1, ny);
  m.name = name;
  const double cw = (x1 - x0) / nx, ch = (y1 - y0) / ny;
  const double tilt_x = r.uniform(-0.8, 0.8), tilt_y = r.uniform(-0.8, 0.8), wave = r.uniform(0, 6);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      // The border is jittered too: a straight border within 1/512 px of a row or column
      // of pixel centers would flip that whole row or column by snapping alone.
      double xs = x0 + cw * i + r.uniform(-jitter, jitter) * cw;
      double ys = y0 + ch * j + r.uniform(-jitter, jitter) * ch;
      if (half_pixel) xs = std::round(2 * xs) / 2, ys = std::round(2 * ys) / 2;
      const double u = double(i) / nx, v = double(j) / ny;
      m.positions.push_back(at_screen(xs, ys, depth(u, v), width, height));
      m.normals.push_back(make_vec(tilt_x + 0.3 * std::sin(wave * u), tilt_y + 0.3 * std::cos(wave * v), -1));
    }
  const double base[3] = {r.uniform(40, 220), r.uniform(40, 220), r.uniform(40, 220)};
  const double grad[3] = {r.uniform(-30, 30), r.uniform(-30, 30), r.uniform(-30, 30)};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t v00 = std::uint32_t(j * (nx + 1) + i), v10 = v00 + 1, v01 = v00 + std::uint32_t(nx + 1),
                          v11 = v01 + 1;
      const double u = (i + 0.5) / nx, v = (j + 0.5) / ny;
      const Color8 c = clamp_color(base[0] + grad[0] * u, base[1] + grad[1] * v, base[2] + grad[2] * (u - v));
      if (r.chance(0.5)) {
        add_facing(m, v00, v10, v11, c);
        add_facing(m, v00, v11, v01, c);
      } else {
        add_facing(m, v00, v10, v01, c);
        add_facing(m, v10, v11, v01, c);
      }
    }
  return m;
}

// Long thin triangles across the screen (down to 0.02 px wide: ten times the snapping
// error, so that a sliver keeps most of its pixels in both renderers), one model
// each: where snapping moves a sliver over a pixel center the reference misses, the ids
// tell that visibility differs, not shading.
inline std::vector<Model> sliver_models(Rng& r, int width, int height) {
  std::vector<Model> out;
  const int slivers = r.range(1, 12);
  for (int s = 0; s < slivers; ++s) {
    const double ax = r.uniform(-0.2, 1.2) * width, ay = r.uniform(-0.2, 1.2) * height;
    const double bx = r.uniform(-0.2, 1.2) * width, by = r.uniform(-0.2, 1.2) * height;
    const double t = r.u01(), off = r.log_uniform(0.02, 2.0) * (r.chance(0.5) ? 1 : -1);
    const double len = std::max(1e-9, std::hypot(bx - ax, by - ay));
    const double cx = ax + t * (bx - ax) - off * (by - ay) / len, cy = ay + t * (by - ay) + off * (bx - ax) / len;
    Model m;
    m.name = "sliver";
    for (const Vec3& p :
         {at_screen(ax, ay, r.uniform(1.5, 8), width, height), at_screen(bx, by, r.uniform(1.5, 8), width, height),
          at_screen(cx, cy, r.uniform(1.5, 8), width, height)})
      m.positions.push_back(p), m.normals.push_back(make_vec(p.x, p.y, -1));
    add_facing(m, 0, 1, 2, clamp_color(r.uniform(30, 255), r.uniform(30, 255), r.uniform(30, 255)));
    out.push_back(std::move(m));
  }
  return out;
}

// A fan of 3 to 200 thin spokes around a random center, each sharing its spokes with its
// neighbours.
inline Model fan_mesh(Rng& r, int width, int height) {
  Model m;
  m.name = "fan";
  const int spokes = r.range(3, 200);
  const double cx = r.uniform(0, width), cy = r.uniform(0, height), radius = r.log_uniform(0.5, 2.0 * (width + height));
  const double z = r.uniform(1.5, 6), phase = r.uniform(0, 6.283185307179586);
  m.positions.push_back(at_screen(cx, cy, z, width, height));
  m.normals.push_back(make_vec(0, 0, -1));
  for (int k = 0; k < spokes; ++k) {
    const double a = phase + 6.283185307179586 * k / spokes;
    m.positions.push_back(at_screen(cx + radius * std::cos(a), cy + radius * std::sin(a), z, width, height));
    m.normals.push_back(make_vec(0.3 * std::cos(a), 0.3 * std::sin(a), -1));
  }
  const Color8 fan = clamp_color(r.uniform(60, 250), r.uniform(60, 250), r.uniform(60, 250));
  for (int k = 0; k < spokes; ++k) add_facing(m, 0, 1 + std::uint32_t(k), 1 + std::uint32_t((k + 1) % spokes), fan);
  return m;
}

// A few random triangles (any size, some degenerate) in model space, within the unit cube.
inline Model random_soup(Rng& r) {
  Model m;
  m.name = "soup";
  const int n = r.range(1, 40);
  for (int t = 0; t < n; ++t) {
    const auto k = std::uint32_t(m.positions.size());
    for (int c = 0; c < 3; ++c) {
      m.positions.push_back(make_vec(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)));
      m.normals.push_back(make_vec(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(0.1, 1) * (r.chance(0.5) ? 1 : -1)));
    }
    if (r.chance(0.1)) m.positions[k + 2] = m.positions[k + 1];  // zero area
    Triangle tri;
    for (int c = 0; c < 3; ++c) tri.position[c] = tri.normal[c] = k + std::uint32_t(c);
    tri.color = clamp_color(r.uniform(0, 255), r.uniform(0, 255), r.uniform(0, 255));
    m.triangles.push_back(tri);  // either winding: back faces are culled by both
  }
  return m;
}

inline void add_instance(Scene& s, Model m, Vec3 position, Mat3 orientation, float scale, float specular) {
  compute_bounds(m);
  Instance in;
  in.model = std::uint32_t(s.models.size());
  in.position = position;
  in.orientation = orientation;
  in.scale = scale;
  in.specular = specular;
  s.models.push_back(std::move(m));
  s.instances.push_back(in);
}

inline void add_lights(Rng& r, Scene& s, Vec3 around) {
  s.lights.push_back({LightType::ambient, float(r.uniform(0, 0.35)), {}});
  const int points = r.range(0, 3), dirs = r.range(0, 2);
  for (int i = 0; i < points; ++i)
    s.lights.push_back(
        {LightType::point, float(r.uniform(0.05, 0.8)),
         make_vec(around.x + r.uniform(-6, 6), around.y + r.uniform(-6, 6), around.z + r.uniform(-8, 4))});
  for (int i = 0; i < dirs; ++i)
    s.lights.push_back({LightType::directional, float(r.uniform(0.05, 0.5)),
                        make_vec(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1))});
}

inline float random_specular(Rng& r) {
  const float choices[] = {kMatte, 0.0f, 1.0f, 10.0f, 50.0f, 500.0f, 1000.0f};
  return r.pick(choices);
}

inline void canvas(Rng& r, Scene& s, bool power_of_two_height) {
  if (power_of_two_height) {
    const int heights[] = {1, 2, 8, 16, 32, 64, 128};
    s.height = r.pick(heights);
    s.width = r.chance(0.2) ? 1 : r.range(1, 160);
    return;
  }
  switch (r.range(0, 5)) {
    case 0: s.width = 1, s.height = 1; break;
    case 1: s.width = 1, s.height = r.range(2, 150); break;
    case 2: s.width = r.range(2, 150), s.height = 1; break;
    default: s.width = r.range(2, 159) | 1, s.height = r.range(2, 159) | (r.chance(0.5) ? 1 : 0); break;
  }
}

}  // namespace random_scene_detail

// The scene of one seed.
inline RandomScene make_random_scene(std::uint64_t seed) {
  using namespace random_scene_detail;
  Rng r(seed * 0x9E3779B97F4A7C15ull + 1);
  RandomScene out;
  out.seed = seed;
  const SceneKind kinds[] = {SceneKind::grid,    SceneKind::aligned, SceneKind::subpixel, SceneKind::near,
                             SceneKind::slivers, SceneKind::objects, SceneKind::objects};
  out.kind = r.pick(kinds);
  const Shading modes[] = {Shading::flat, Shading::gouraud, Shading::phong};
  out.shading = r.pick(modes);
  // Curved shading on odd seeds' Phong scenes, decided from the seed so that every draw
  // after this one (and so every scene) stays what it was.
  if (out.shading == Shading::phong && (seed & 1)) out.shading = Shading::curved;
  Scene& s = out.scene;
  s.name = "random";
  canvas(r, s, out.kind == SceneKind::aligned);
  const int w = s.width, h = s.height;
  const float specular = random_specular(r);

  Model mesh;
  switch (out.kind) {
    case SceneKind::grid: {
      const double za = r.uniform(1.5, 8), zb = r.uniform(-0.4, 0.4), zc = r.uniform(-0.4, 0.4);
      mesh = grid_mesh(r, "grid", w, h, r.uniform(-0.3, 0.3) * w, r.uniform(-0.3, 0.3) * h, r.uniform(0.7, 1.3) * w,
                       r.uniform(0.7, 1.3) * h, r.range(1, 24), r.range(1, 24), 0.35, false, true,
                       [=](double u, double v) { return za * (1 + zb * u + zc * v); });
      break;
    }
    case SceneKind::aligned: {
      // Cells at least 2 px wide, so that rounding corners to half pixels cannot fold the
      // grid over itself.
      const double z = r.chance(0.5) ? 2.0 : 4.0;
      const double x0 = std::round(r.uniform(-0.3, 0.3) * w), y0 = std::round(r.uniform(-0.3, 0.3) * h);
      const double x1 = std::round(r.uniform(0.7, 1.3) * w) + 2.5, y1 = std::round(r.uniform(0.7, 1.3) * h) + 2.5;
      const int nx = r.range(1, std::clamp(int((x1 - x0) / 2), 1, 16)),
                ny = r.range(1, std::clamp(int((y1 - y0) / 2), 1, 16));
      mesh = grid_mesh(r, "aligned", w, h, x0, y0, x1, y1, nx, ny, 0.2, true, true, [=](double, double) { return z; });
      break;
    }
    case SceneKind::subpixel: {
      const double cell = r.uniform(0.2, 0.9), za = r.uniform(1.5, 6);
      const int nx = r.range(1, 40), ny = r.range(1, 40);
      const double x0 = r.uniform(-2, w), y0 = r.uniform(-2, h);
      mesh = grid_mesh(r, "subpixel", w, h, x0, y0, x0 + cell * nx, y0 + cell * ny, nx, ny, 0.3, false, false,
                       [=](double u, double v) { return za * (1 + 0.1 * u - 0.1 * v); });
      break;
    }
    case SceneKind::near: {
      // Depth falls across the grid from far to behind the camera's near plane; corners that
      // land within 0.05 of it are put exactly on z = 1.
      const double zfar = r.uniform(1.5, 6), znear = r.uniform(0.05, 0.95), angle = r.uniform(0, 6.283185307179586);
      const double dx = std::cos(angle), dy = std::sin(angle);
      mesh =
          grid_mesh(r, "near", w, h, r.uniform(-0.5, 0.2) * w, r.uniform(-0.5, 0.2) * h, r.uniform(0.8, 1.5) * w,
                    r.uniform(0.8, 1.5) * h, r.range(1, 16), r.range(1, 16), 0.3, false, true, [=](double u, double v) {
                      const double t = std::clamp(0.5 + 0.7 * ((u - 0.5) * dx + (v - 0.5) * dy), 0.0, 1.0);
                      const double z = zfar + (znear - zfar) * t;
                      return std::fabs(z - 1) < 0.05 ? 1.0 : z;
                    });
      break;
    }
    case SceneKind::slivers: mesh = fan_mesh(r, w, h); break;
    case SceneKind::objects: break;
  }

  if (out.kind != SceneKind::objects) {
    // Camera-space mesh; optionally the same picture from a moved and turned camera.
    Vec3 offset;
    Mat3 turn;
    if (out.kind != SceneKind::aligned && out.kind != SceneKind::near && r.chance(0.5)) {
      turn = random_rotation(r);
      offset = make_vec(r.uniform(-1e3, 1e3), r.uniform(-1e3, 1e3), r.uniform(-1e3, 1e3));
    }
    s.camera.position = offset;
    s.camera.orientation = turn;
    out.depth_tie = r.chance(0.25);
    Model twin = mesh;
    add_instance(s, std::move(mesh), offset, turn, 1.0f, specular);
    if (out.depth_tie) {
      twin.name += " twin";
      for (Triangle& t : twin.triangles) t.color = {std::uint8_t(255 - t.color.r), t.color.b, t.color.g};
      add_instance(s, std::move(twin), offset, turn, 1.0f, random_specular(r));
    }
    if (out.kind == SceneKind::slivers)
      for (Model& m : sliver_models(r, w, h)) add_instance(s, std::move(m), offset, turn, 1.0f, random_specular(r));
    add_lights(r, s, offset);
    // Lights are given in the world: move the ones drawn around the mesh with the camera.
    for (Light& l : s.lights)
      if (l.type != LightType::ambient) {
        const Vec3 local = l.type == LightType::point
                               ? make_vec(l.vector.x - offset.x, l.vector.y - offset.y, l.vector.z - offset.z + 4)
                               : l.vector;
        const Vec3 world = apply(turn, local);
        l.vector = l.type == LightType::point
                       ? make_vec(double(world.x) + offset.x, double(world.y) + offset.y, double(world.z) + offset.z)
                       : world;
      }
    return out;
  }

  // Objects: a random camera, instances placed in its view at depths 0.3 to 40.
  const Vec3 cam = make_vec(r.uniform(-20, 20), r.uniform(-20, 20), r.uniform(-20, 20));
  const Mat3 o = random_rotation(r);
  s.camera.position = cam;
  s.camera.orientation = o;
  const int count = r.range(1, 6);
  for (int i = 0; i < count; ++i) {
    Model m;
    switch (r.range(0, 3)) {
      case 0:
      case 1: {
        m = make_sphere(r.range(3, 30), clamp_color(r.uniform(0, 255), r.uniform(0, 255), r.uniform(0, 255)),
                        r.chance(0.5) ? SphereRings::even_in_y : SphereRings::even_in_angle);
        break;
      }
      case 2: m = make_cube(); break;
      default: m = random_soup(r); break;
    }
    const double z = r.log_uniform(0.3, 40), aspect = double(w) / h;
    const Vec3 local = make_vec(r.uniform(-0.7, 0.7) * z * aspect, r.uniform(-0.7, 0.7) * z, z);
    const Vec3 d = apply(o, local);
    const Vec3 pos = make_vec(double(cam.x) + d.x, double(cam.y) + d.y, double(cam.z) + d.z);
    add_instance(s, std::move(m), pos, random_rotation(r), float(r.log_uniform(0.01, 3)),
                 i == 0 ? specular : random_specular(r));
  }
  if (r.chance(0.2)) {  // an exact twin of instance 0, in other colors
    out.depth_tie = true;
    Model twin = s.models[s.instances[0].model];
    twin.name += " twin";
    for (Triangle& t : twin.triangles) t.color = {std::uint8_t(255 - t.color.r), t.color.b, t.color.g};
    Instance copy = s.instances[0];
    copy.model = std::uint32_t(s.models.size());
    s.models.push_back(std::move(twin));
    s.instances.insert(s.instances.begin() + 1, copy);
  }
  add_lights(r, s, cam);
  return out;
}

}  // namespace facet::test
