#include "scene/triangle_clusters.hpp"

#include <algorithm>
#include <cmath>

namespace facet {

namespace {

struct D3 {
  double x, y, z;
};
D3 of(const Vec3& v) { return {v.x, v.y, v.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double length(D3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// Rounded toward the safe side for the renderer's test: bounds that may only grow up, or
// down, by a relative 1e-6, more than the double arithmetic above and the float rounding.
float up(double v) { return std::nextafter(float(v * (1 + 1e-6)), INFINITY); }
float down(double v) { return std::nextafter(float(v * (1 - 1e-6)), 0.0f); }

TriangleCluster cluster_of(const Model& model, std::size_t begin, std::size_t end) {
  TriangleCluster k{};
  k.position_lo = UINT32_MAX, k.position_hi = 0, k.paired = 1;
  for (std::size_t t = begin; t < end; ++t)
    for (int c = 0; c < 3; ++c) {
      const Triangle& tri = model.triangles[t];
      k.position_lo = std::min(k.position_lo, tri.position[c]);
      k.position_hi = std::max(k.position_hi, tri.position[c]);
      k.paired &= std::uint32_t(tri.normal[c] == tri.position[c]);
    }
  // The ball: around the middle of the corners' box.
  D3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t t = begin; t < end; ++t)
    for (std::uint32_t i : model.triangles[t].position) {
      const D3 p = of(model.positions[i]);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  const float center[3] = {float(0.5 * (lo.x + hi.x)), float(0.5 * (lo.y + hi.y)), float(0.5 * (lo.z + hi.z))};
  const D3 c{center[0], center[1], center[2]};
  double radius = 0;
  for (std::size_t t = begin; t < end; ++t)
    for (std::uint32_t i : model.triangles[t].position) radius = std::max(radius, length(of(model.positions[i]) - c));
  std::copy_n(center, 3, k.center);
  k.radius = up(radius);

  // Normals: of triangles with area; a triangle with two equal corners has none (its
  // snapped corners coincide too), one with three distinct collinear corners rules the
  // cluster out (its snapped area may take either sign).
  D3 sum{0, 0, 0};
  double half_height = INFINITY, longest = INFINITY;
  bool any = false, ruled_out = false;
  for (std::size_t t = begin; t < end; ++t) {
    const Triangle& tri = model.triangles[t];
    const Vec3 &p0 = model.positions[tri.position[0]], &p1 = model.positions[tri.position[1]],
               &p2 = model.positions[tri.position[2]];
    if (same(p0, p1) || same(p1, p2) || same(p0, p2)) continue;
    const D3 e1 = of(p1) - of(p0), e2 = of(p2) - of(p0), e3 = of(p2) - of(p1);
    const D3 n = cross(e1, e2);
    const double twice_area = length(n);
    if (!(twice_area > 0)) {
      ruled_out = true;
      break;
    }
    sum = {sum.x + n.x / twice_area, sum.y + n.y / twice_area, sum.z + n.z / twice_area};
    const double edge = std::max({length(e1), length(e2), length(e3)});
    half_height = std::min(half_height, 0.5 * twice_area / edge);
    longest = std::min(longest, edge);
    any = true;
  }
  const double ns = length(sum);
  k.spread = INFINITY;
  if (ruled_out || !any || !(ns > 0)) return k;
  const float axis[3] = {float(sum.x / ns), float(sum.y / ns), float(sum.z / ns)};
  std::copy_n(axis, 3, k.axis);
  const D3 a{axis[0], axis[1], axis[2]};
  double spread = 0;
  for (std::size_t t = begin; t < end; ++t) {
    const Triangle& tri = model.triangles[t];
    const Vec3 &p0 = model.positions[tri.position[0]], &p1 = model.positions[tri.position[1]],
               &p2 = model.positions[tri.position[2]];
    if (same(p0, p1) || same(p1, p2) || same(p0, p2)) continue;
    const D3 n = cross(of(p1) - of(p0), of(p2) - of(p0));
    const double l = length(n);
    spread = std::max(spread, length(D3{n.x / l, n.y / l, n.z / l} - a));
  }
  k.spread = up(spread + 1e-9);
  k.min_half_height = down(half_height);
  k.min_longest_edge = down(longest);
  return k;
}

}  // namespace

void append_triangle_clusters(const Model& model, std::vector<TriangleCluster>& out) {
  const std::size_t n = model.triangles.size();
  for (std::size_t begin = 0; begin < n; begin += kClusterTriangles)
    out.push_back(cluster_of(model, begin, std::min(n, begin + kClusterTriangles)));
}

}  // namespace facet
