#include "reference/raster_triangle.hpp"

#include <algorithm>
#include <cmath>

namespace facet::reference {
namespace {

// Edge function of the directed edge a -> b at p:
//   E(p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x),
// positive inside a triangle of positive area. To make an edge shared by two triangles
// exactly antisymmetric in floating point, it is always evaluated from its endpoints in
// lexicographic (x, y) order and negated when the triangle walks it the other way: the
// two triangles then compute the same rounded number and see opposite signs, so no pixel
// center on the edge can be claimed by both or by neither.
struct Edge {
  double ax, ay, dx, dy;  // canonical first endpoint and (second - first)
  double sign;            // +1 if the triangle walks the edge in canonical order
  bool top_left;          // whether a pixel center exactly on the edge (E == 0) is covered

  double at(double px, double py) const { return sign * (dx * (py - ay) - dy * (px - ax)); }
};

// Top-left rule (Direct3D's), stated for our y-down screen and positive-area (clockwise
// as seen) triangles walked a -> b: a top edge is exactly horizontal with the triangle
// below it, which in this winding means it runs to the right (dy == 0, dx > 0); a left
// edge has the triangle to its right, which in this winding means it runs upward
// (dy < 0). Pixel centers exactly on a top or left edge are covered, on the others not.
Edge make_edge(double ax, double ay, double bx, double by) {
  Edge e;
  const double wdx = bx - ax, wdy = by - ay;  // in the triangle's winding order
  e.top_left = (wdy == 0 && wdx > 0) || wdy < 0;
  const bool canonical = ax < bx || (ax == bx && ay <= by);
  if (canonical) {
    e.ax = ax, e.ay = ay, e.dx = bx - ax, e.dy = by - ay, e.sign = 1;
  } else {
    e.ax = bx, e.ay = by, e.dx = ax - bx, e.dy = ay - by, e.sign = -1;
  }
  return e;
}

bool covers(const Edge& e, double value) { return value > 0 || (value == 0 && e.top_left); }

// First and last pixel index whose center c + 0.5 lies in [lo, hi], clamped to [0, n).
// Works in double until clamped, so huge or infinite bounds cannot overflow an int.
bool pixel_range(double lo, double hi, int n, int& first, int& last) {
  const double f = std::max(std::ceil(lo - 0.5), 0.0);
  const double l = std::min(std::floor(hi - 0.5), double(n - 1));
  if (!(f <= l)) return false;  // also rejects NaN
  first = int(f), last = int(l);
  return true;
}

}  // namespace

long rasterize_triangle(const ScreenTriangle& t, int width, int height, FragmentFn fragment,
                        void* context) {
  const double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
  if (!(area > 0)) return 0;

  int x0, x1, y0, y1;
  if (!pixel_range(std::min({t.x[0], t.x[1], t.x[2]}), std::max({t.x[0], t.x[1], t.x[2]}), width, x0, x1) ||
      !pixel_range(std::min({t.y[0], t.y[1], t.y[2]}), std::max({t.y[0], t.y[1], t.y[2]}), height, y0, y1))
    return 0;

  // edge[i] is opposite corner i, so its value over the area is corner i's barycentric.
  const Edge edge[3] = {make_edge(t.x[1], t.y[1], t.x[2], t.y[2]),
                        make_edge(t.x[2], t.y[2], t.x[0], t.y[0]),
                        make_edge(t.x[0], t.y[0], t.x[1], t.y[1])};
  const double inv_area = 1.0 / area;
  long covered = 0;
  for (int py = y0; py <= y1; ++py) {
    const double cy = py + 0.5;
    for (int px = x0; px <= x1; ++px) {
      const double cx = px + 0.5;
      const double e0 = edge[0].at(cx, cy), e1 = edge[1].at(cx, cy), e2 = edge[2].at(cx, cy);
      if (!covers(edge[0], e0) || !covers(edge[1], e1) || !covers(edge[2], e2)) continue;
      fragment(context, px, py, Barycentric{{e0 * inv_area, e1 * inv_area, e2 * inv_area}});
      ++covered;
    }
  }
  return covered;
}

}  // namespace facet::reference
