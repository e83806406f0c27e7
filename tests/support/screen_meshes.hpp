// Meshes that share edges, laid out on the screen (dEQP-style): jittered grids, fans,
// long slivers, rotated quads, sub-pixel cells, grids on pixel centers and tile borders,
// and quads far beyond the screen. Each corner has a screen position and its own depth
// (a random w, as dEQP's projected triangles), and becomes the camera-space point that
// projects there (camera at the origin, identity orientation); shared corners are shared
// indices, so shared edges are the same bits in both triangles. Every triangle faces the
// camera (positive signed area on the y-down screen, docs/design.md section 1).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/scene.hpp"

namespace facet::test {

struct ScreenMesh {
  std::vector<std::array<double, 3>> corner;  // screen x, y (pixels, y down) and depth z
  std::vector<std::array<std::uint32_t, 3>> triangle;
  // Each generator lists its triangles in one winding; one listed the other way round is a
  // fold (jitter pushed a corner across a diagonal: triangles overlap), not a mesh.
  int winding = 0;
  bool folded = false;

  std::uint32_t add(double x, double y, double z) {
    corner.push_back({x, y, z});
    return std::uint32_t(corner.size() - 1);
  }
  // Adds (a, b, c) wound to face the camera on screen (zero area: dropped).
  void face(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const auto& p = corner[a];
    const auto& q = corner[b];
    const auto& r = corner[c];
    const double area = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    if (area == 0) return;
    const int sign = area > 0 ? 1 : -1;
    if (winding == 0) winding = sign;
    folded = folded || sign != winding;
    if (sign > 0) triangle.push_back({a, b, c});
    else triangle.push_back({a, c, b});
  }

  // The camera-space model (x = (x_s - W/2) z / H, y = (H/2 - y_s) z / H: the inverse of
  // the projection, docs/design.md section 1), one normal toward the camera.
  Model model(int width, int height) const {
    Model m;
    m.name = "screen mesh";
    for (const auto& c : corner)
      m.positions.push_back({float((c[0] - 0.5 * width) * c[2] / height), float((0.5 * height - c[1]) * c[2] / height),
                             float(c[2])});
    m.normals.push_back({0, 0, -1});
    for (const auto& t : triangle) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) tri.position[k] = t[std::size_t(k)], tri.normal[k] = 0;
      m.triangles.push_back(tri);
    }
    return m;
  }
};

// A (cols x rows)-cell grid over [x0, x0 + cols cell] x [y0, y0 + rows cell], every corner
// moved by up to `jitter` cells, depths uniform in [z_lo, z_hi], each cell split along a
// random diagonal.
inline ScreenMesh jittered_grid(double x0, double y0, int cols, int rows, double cell, double jitter, double z_lo,
                                double z_hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> j(-jitter * cell, jitter * cell), z(z_lo, z_hi);
  ScreenMesh m;
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c) {
      // One draw per statement: the order in which a call's arguments are evaluated is
      // unspecified, and GCC takes them right to left on x86-64 but left to right on
      // AArch64, which gave the two a different mesh from one seed. This is x86-64's order,
      // so its meshes keep their bits.
      const double depth = z(rng), dy = j(rng), dx = j(rng);
      m.add(x0 + c * cell + dx, y0 + r * cell + dy, depth);
    }
  const auto at = [&](int c, int r) { return std::uint32_t(r * (cols + 1) + c); };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (rng() & 1) {
        m.face(at(c, r), at(c + 1, r), at(c + 1, r + 1));
        m.face(at(c, r), at(c + 1, r + 1), at(c, r + 1));
      } else {
        m.face(at(c, r), at(c + 1, r), at(c, r + 1));
        m.face(at(c + 1, r), at(c + 1, r + 1), at(c, r + 1));
      }
    }
  return m;
}

// `spokes` triangles around a hub off the pixel grid, out to a rim of `radius` pixels.
inline ScreenMesh fan(double cx, double cy, double radius, int spokes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> z(1.5, 6.0);
  ScreenMesh m;
  const std::uint32_t hub = m.add(cx, cy, z(rng));
  for (int k = 0; k < spokes; ++k) {
    const double a = 2 * M_PI * k / spokes;
    m.add(cx + radius * std::cos(a), cy + radius * std::sin(a), z(rng));
  }
  for (int k = 0; k < spokes; ++k) m.face(hub, 1 + std::uint32_t(k), 1 + std::uint32_t((k + 1) % spokes));
  return m;
}

// A sheared strip of `count` quads from row y0 to row y1, each quad `width` pixels wide
// and split into two long slivers.
inline ScreenMesh slivers(double x0, double y0, double y1, double shear, double width, int count) {
  ScreenMesh m;
  for (int k = 0; k <= count; ++k) {
    m.add(x0 + k * width, y0, 2.0 + 0.001 * k);
    m.add(x0 + k * width + shear, y1, 3.0 - 0.001 * k);
  }
  for (int k = 0; k < count; ++k) {
    const std::uint32_t a = 2 * k, b = 2 * k + 1, c = 2 * k + 2, d = 2 * k + 3;
    m.face(a, c, d);
    m.face(a, d, b);
  }
  return m;
}

// A square of half-side h around (cx, cy), rotated by `degrees`, as two triangles.
inline void add_rotated_quad(ScreenMesh& m, double cx, double cy, double h, double degrees, double z) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  std::uint32_t v[4];
  const double dx[4] = {-h, h, h, -h}, dy[4] = {-h, -h, h, h};
  for (int k = 0; k < 4; ++k) v[k] = m.add(cx + c * dx[k] - s * dy[k], cy + s * dx[k] + c * dy[k], z + 0.25 * k);
  m.face(v[0], v[1], v[2]);
  m.face(v[0], v[2], v[3]);
}

// A grid whose corners lie exactly on `origin` + k `step` (pixel centers for origin 0.5,
// tile borders for step 64), one depth, diagonals alternating.
inline ScreenMesh aligned_grid(double origin, double step, int cols, int rows, double z) {
  ScreenMesh m;
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c) m.add(origin + c * step, origin + r * step, z);
  const auto at = [&](int c, int r) { return std::uint32_t(r * (cols + 1) + c); };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if ((r + c) & 1) {
        m.face(at(c, r), at(c + 1, r), at(c + 1, r + 1));
        m.face(at(c, r), at(c + 1, r + 1), at(c, r + 1));
      } else {
        m.face(at(c, r), at(c + 1, r), at(c, r + 1));
        m.face(at(c + 1, r), at(c + 1, r + 1), at(c, r + 1));
      }
    }
  return m;
}

// A sphere whose triangles face inward (the generator's winding reversed), to be seen
// from inside.
inline Model inward_sphere(int divs) {
  Model m = make_sphere(divs, {255, 255, 255});
  for (Triangle& t : m.triangles) {
    std::swap(t.position[1], t.position[2]);
    std::swap(t.normal[1], t.normal[2]);
  }
  return m;
}

}  // namespace facet::test
