#include "geometry/triangle_setup.hpp"

#include <algorithm>
#include <cmath>

namespace facet::pipeline {

namespace {

constexpr double kGuard = kGuardLimitPixels;

}  // namespace

namespace {

int store_snapped(const std::int64_t X[3], const std::int64_t Y[3], const PlaneSet& p, const TriangleMaterial& mat,
                  int width, int height, const BandWindow& band, TriangleSink& sink) {
  SnappedTriangle t{{X[0], X[1], X[2]}, {Y[0], Y[1], Y[2]}, 0, 0, 0, 0};
  if (!snapped_visible(t, width, height) || !to_band(t, band)) return 0;
  store_triangle(t, p, mat, sink, band);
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

int emit_triangle(const double sx[3], const double sy[3], const PlaneSet& planes, const TriangleMaterial& mat,
                  int width, int height, const BandWindow& band, TriangleSink& sink) {
  // A corner whose float camera-space transform overflowed (inf - inf) is NaN here, and
  // snapping NaN gives INT64_MIN, which overflows the edge functions: such a triangle has
  // no place on screen. Finite corners cannot sum to infinity (|x/z * H| < 3e42).
  if (!std::isfinite(sx[0] + sx[1] + sx[2] + sy[0] + sy[1] + sy[2])) return 0;
  const double lo_x = std::min({sx[0], sx[1], sx[2]}), hi_x = std::max({sx[0], sx[1], sx[2]});
  const double lo_y = std::min({sy[0], sy[1], sy[2]}), hi_y = std::max({sy[0], sy[1], sy[2]});
  if (hi_x < 0 || hi_y < 0 || lo_x > width || lo_y > height) return 0;  // off screen
  if (lo_x >= -kGuard && hi_x <= kGuard && lo_y >= -kGuard && hi_y <= kGuard) {
    const std::int64_t X[3] = {snap(sx[0]), snap(sx[1]), snap(sx[2])};
    const std::int64_t Y[3] = {snap(sy[0]), snap(sy[1]), snap(sy[2])};
    return store_snapped(X, Y, planes, mat, width, height, band, sink);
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
    written += store_snapped(X, Y, planes, mat, width, height, band, sink);
  }
  return written;
}

}  // namespace facet::pipeline
