#include "geometry/triangle_emit.hpp"

#include <algorithm>
#include <cmath>

namespace facet::pipeline {

namespace {

constexpr double kGuard = kGuardLimitPixels;

}  // namespace

void store_triangle(const SnappedTriangle& tri, const PlaneSet& p, const TriangleMaterial& mat, TriangleSink& sink) {
  const std::int64_t* X = tri.X;
  const std::int64_t* Y = tri.Y;
  const std::uint32_t t = sink.first + sink.count++;
  RasterRecord& r = sink.raster[t];
  static constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};
  for (int k = 0; k < 3; ++k) {
    // Edge k runs from vertex i to j, opposite vertex k:
    //   E(x, y) = (Yi - Yj) x + (Xj - Xi) y + (Xi Yj - Yi Xj), E(vertex k) = area > 0.
    // Top-left rule on a y-down screen with this (clockwise-on-screen) winding: the
    // gradient (a, b) points inside, so a top edge is horizontal with the inside below
    // (a == 0, b > 0) and a left edge has the inside to its right (a > 0). Pixels exactly
    // on any other edge belong to the neighbour: c -= 1 turns E >= 0 into E > 0 there.
    const int i = kFrom[k], j = kTo[k];
    const std::int64_t a = Y[i] - Y[j], b = X[j] - X[i];
    std::int64_t c = X[i] * Y[j] - Y[i] * X[j];
    if (!(a > 0 || (a == 0 && b > 0))) c -= 1;
    r.edge[k] = {c, std::int32_t(a), std::int32_t(b)};
  }
  r.x0 = std::int16_t(tri.x0);
  r.y0 = std::int16_t(tri.y0);
  r.x1 = std::int16_t(tri.x1);
  r.y1 = std::int16_t(tri.y1);
  // Planes re-based at the record's reference point (x0, y0).
  const double ox = double(tri.x0) - p.x0, oy = double(tri.y0) - p.y0;
  r.inv_z_c = p.v[0] + p.dx[0] * ox + p.dy[0] * oy;
  r.inv_z_dx = p.dx[0];
  r.inv_z_dy = p.dy[0];
  ShadeStore& s = sink.store;
  s.ref_x[t] = float(tri.x0);
  s.ref_y[t] = float(tri.y0);
  for (int k = 0; k < p.attrs; ++k) {
    s.plane_c[k][t] = float(p.v[1 + k] + p.dx[1 + k] * ox + p.dy[1 + k] * oy);
    s.plane_dx[k][t] = float(p.dx[1 + k]);
    s.plane_dy[k][t] = float(p.dy[1 + k]);
  }
  s.specular[t] = mat.specular;
  s.specular_cut[t] = mat.specular_cut;
  s.rgba[t] = mat.rgba;
  s.id[t] = mat.id;
}

namespace {

int store_snapped(const std::int64_t X[3], const std::int64_t Y[3], const PlaneSet& p, const TriangleMaterial& mat,
                  int width, int height, TriangleSink& sink) {
  SnappedTriangle t{{X[0], X[1], X[2]}, {Y[0], Y[1], Y[2]}, 0, 0, 0, 0};
  if (!snapped_visible(t, width, height)) return 0;
  store_triangle(t, p, mat, sink);
  return 1;
}

std::int64_t snap(double v) { return std::llround(v * kSubpixelScale); }

// Sutherland-Hodgman against one axis-aligned limit: keeps coord[axis] * sign <= limit.
int clip_polygon(const double (*in)[2], int n, double (*out)[2], int axis, double sign, double limit) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double* a = in[i];
    const double* b = in[(i + 1) % n];
    const double da = limit - sign * a[axis], db = limit - sign * b[axis];
    if (da >= 0) { out[m][0] = a[0]; out[m][1] = a[1]; ++m; }
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out[m][0] = a[0] + t * (b[0] - a[0]);
      out[m][1] = a[1] + t * (b[1] - a[1]);
      ++m;
    }
  }
  return m;
}

}  // namespace

bool make_planes(const ScreenVertex v[3], int attrs, PlaneSet& out) {
  const double x10 = v[1].sx - v[0].sx, y10 = v[1].sy - v[0].sy;
  const double x20 = v[2].sx - v[0].sx, y20 = v[2].sy - v[0].sy;
  const double det = x10 * y20 - x20 * y10;
  if (det == 0 || !std::isfinite(det)) return false;
  const double inv = 1.0 / det;
  out.x0 = v[0].sx - 0.0;
  out.y0 = v[0].sy;
  out.attrs = attrs;
  auto plane = [&](int slot, double f0, double f1, double f2) {
    const double d1 = f1 - f0, d2 = f2 - f0;
    out.v[slot] = f0;
    out.dx[slot] = (d1 * y20 - d2 * y10) * inv;
    out.dy[slot] = (x10 * d2 - x20 * d1) * inv;
  };
  plane(0, v[0].iz, v[1].iz, v[2].iz);
  for (int k = 0; k < attrs; ++k)
    plane(1 + k, v[0].attr[k] * v[0].iz, v[1].attr[k] * v[1].iz, v[2].attr[k] * v[2].iz);
  return true;
}

int emit_triangle(const double sx[3], const double sy[3], const PlaneSet& planes, const TriangleMaterial& mat,
                  int width, int height, TriangleSink& sink) {
  const double lo_x = std::min({sx[0], sx[1], sx[2]}), hi_x = std::max({sx[0], sx[1], sx[2]});
  const double lo_y = std::min({sy[0], sy[1], sy[2]}), hi_y = std::max({sy[0], sy[1], sy[2]});
  if (hi_x < 0 || hi_y < 0 || lo_x > width || lo_y > height) return 0;  // off screen
  if (lo_x >= -kGuard && hi_x <= kGuard && lo_y >= -kGuard && hi_y <= kGuard) {
    const std::int64_t X[3] = {snap(sx[0]), snap(sx[1]), snap(sx[2])};
    const std::int64_t Y[3] = {snap(sy[0]), snap(sy[1]), snap(sy[2])};
    return store_snapped(X, Y, planes, mat, width, height, sink);
  }
  // Rare: beyond the guard band. Clip the screen polygon to it (the planes stay those of
  // the whole triangle) and fan it out; the cut edges lie far outside the view.
  double a[8][2], b[8][2];
  int n = 3;
  for (int i = 0; i < 3; ++i) { a[i][0] = sx[i]; a[i][1] = sy[i]; }
  n = clip_polygon(a, n, b, 0, 1.0, kGuard);
  n = clip_polygon(b, n, a, 0, -1.0, kGuard);
  n = clip_polygon(a, n, b, 1, 1.0, kGuard);
  n = clip_polygon(b, n, a, 1, -1.0, kGuard);
  int written = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const std::int64_t X[3] = {snap(a[0][0]), snap(a[i][0]), snap(a[i + 1][0])};
    const std::int64_t Y[3] = {snap(a[0][1]), snap(a[i][1]), snap(a[i + 1][1])};
    written += store_snapped(X, Y, planes, mat, width, height, sink);
  }
  return written;
}

}  // namespace facet::pipeline
