// The icosphere generator (docs/design.md section 3): a frequency-n geodesic sphere.
#include <algorithm>
#include <array>
#include <cmath>

#include "facet/builtin_scenes.hpp"

namespace facet {

namespace {

struct DVec3 {
  double x, y, z;
};

DVec3 operator+(DVec3 a, DVec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
DVec3 operator*(double s, DVec3 a) { return {s * a.x, s * a.y, s * a.z}; }

Vec3 on_unit_sphere(DVec3 p) {
  const double inv = 1.0 / std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  return {float(p.x * inv), float(p.y * inv), float(p.z * inv)};
}

// The icosahedron: the 12 points (0, +-1, +-phi) and their cyclic permutations, and its 20
// faces, each wound so that cross(b - a, c - a) points outward (design.md section 1).
constexpr double kPhi = 1.6180339887498948482;
constexpr std::array<DVec3, 12> kCorners = {{{-1, kPhi, 0},
                                             {1, kPhi, 0},
                                             {-1, -kPhi, 0},
                                             {1, -kPhi, 0},
                                             {0, -1, kPhi},
                                             {0, 1, kPhi},
                                             {0, -1, -kPhi},
                                             {0, 1, -kPhi},
                                             {kPhi, 0, -1},
                                             {kPhi, 0, 1},
                                             {-kPhi, 0, -1},
                                             {-kPhi, 0, 1}}};
constexpr std::uint32_t kFaces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

}  // namespace

int icosphere_frequency(int divs) {
  // 20 n^2 = 2 divs^2 at n = divs / sqrt(10); of the integers either side, the one whose
  // count is nearer (counts grow as n^2, so that is not always the rounded n; ties: fewer).
  const long below = std::max(1L, long(std::floor(std::max(divs, 0) / std::sqrt(10.0))));
  const long want = 2L * divs * divs;
  const long n =
      std::labs(20 * (below + 1) * (below + 1) - want) < std::labs(20 * below * below - want) ? below + 1 : below;
  return int(std::min<long>(n, kMaxIcosphereFrequency));
}

Model make_icosphere(int frequency, Color8 color) {
  const int n = std::clamp(frequency, 1, kMaxIcosphereFrequency);
  const std::uint32_t un = std::uint32_t(n);
  Model m;
  m.name = "icosphere";
  m.positions.reserve(std::size_t(10) * un * un + 2);
  m.triangles.reserve(std::size_t(20) * un * un);

  // Vertices: the 12 corners, then n - 1 inside each of the 30 edges, then each face's
  // (n - 1)(n - 2) / 2 inner points. A point on an edge is computed once, from the edge's
  // lower-numbered corner, so the two faces that share the edge share its vertices (the
  // mesh is closed and watertight).
  for (const DVec3& c : kCorners) m.positions.push_back(on_unit_sphere(c));
  std::array<std::array<int, 12>, 12> edge_of{};  // edge number + 1 for corners (a, b), a < b
  int edges = 0;
  for (const auto& f : kFaces)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = std::min(f[k], f[(k + 1) % 3]), b = std::max(f[k], f[(k + 1) % 3]);
      if (edge_of[a][b] != 0) continue;
      edge_of[a][b] = ++edges;
      for (int s = 1; s < n; ++s)
        m.positions.push_back(on_unit_sphere(double(n - s) * kCorners[a] + double(s) * kCorners[b]));
    }
  // The vertex s steps of n from corner a toward corner b along their edge.
  auto edge_vertex = [&](std::uint32_t a, std::uint32_t b, int s) -> std::uint32_t {
    if (s == 0) return a;
    if (s == n) return b;
    if (a > b) std::swap(a, b), s = n - s;
    return 12 + std::uint32_t(edge_of[a][b] - 1) * (un - 1) + std::uint32_t(s - 1);
  };

  std::vector<std::uint32_t> grid;  // this face's vertex at (i, j), i + j <= n, row by row in j
  grid.reserve(std::size_t(un + 1) * (un + 2) / 2);
  for (const auto& f : kFaces) {
    const std::uint32_t a = f[0], b = f[1], c = f[2];
    grid.clear();
    // Grid point (i, j) is a + (b - a) i/n + (c - a) j/n before it is pushed out.
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        if (j == 0) {
          grid.push_back(edge_vertex(a, b, i));
        } else if (i == 0) {
          grid.push_back(edge_vertex(a, c, j));
        } else if (i + j == n) {
          grid.push_back(edge_vertex(b, c, j));
        } else {
          grid.push_back(std::uint32_t(m.positions.size()));
          m.positions.push_back(
              on_unit_sphere(double(n - i - j) * kCorners[a] + double(i) * kCorners[b] + double(j) * kCorners[c]));
        }
      }
    // Row j starts at j (n + 1) - j (j - 1) / 2 (rows hold n + 1, n, ... points).
    auto at = [&](int i, int j) { return grid[std::size_t(j * (n + 1) - j * (j - 1) / 2 + i)]; };
    // Both kinds of cell keep the face's orientation: in (i, j) the corners (0,0) (1,0)
    // (0,1) and (1,0) (1,1) (0,1) turn the same way as a, b, c.
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        const std::uint32_t p0 = at(i, j), p1 = at(i + 1, j), p2 = at(i, j + 1);
        m.triangles.push_back({{p0, p1, p2}, {p0, p1, p2}, color});
        if (i + j + 1 < n) {
          const std::uint32_t p3 = at(i + 1, j + 1);
          m.triangles.push_back({{p1, p3, p2}, {p1, p3, p2}, color});
        }
      }
  }
  m.normals = m.positions;  // a unit sphere's normal is its position
  // Every vertex lies on the unit sphere, whatever the box center's round-off says.
  m.bounds_center = {};
  m.bounds_radius = std::nextafter(1.0f, 2.0f);
  return m;
}

}  // namespace facet
