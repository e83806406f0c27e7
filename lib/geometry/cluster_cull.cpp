#include "geometry/cluster_cull.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/triangle_setup.hpp"

namespace facet::pipeline {

namespace {

// Bounds of M's singular values from Gershgorin's discs of M^T M: every eigenvalue lies
// within sum_{j != i} |G_ij| of some G_ii.
void singular_value_bounds(const double m[3][3], double& lo, double& hi) {
  double g[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g[i][j] = m[0][i] * m[0][j] + m[1][i] * m[1][j] + m[2][i] * m[2][j];
  double lo2 = INFINITY, hi2 = 0;
  for (int i = 0; i < 3; ++i) {
    double off = 0;
    for (int j = 0; j < 3; ++j) off += j == i ? 0.0 : std::fabs(g[i][j]);
    lo2 = std::min(lo2, g[i][i] - off);
    hi2 = std::max(hi2, g[i][i] + off);
  }
  // The products and sums above round: 1e-12 relative is far above their error.
  lo = lo2 > 0 ? std::sqrt(lo2 * (1 - 1e-12)) : 0.0;
  hi = std::sqrt(hi2 * (1 + 1e-12));
}

}  // namespace

ClusterCull cluster_cull_for(const InstanceTransform& xf, const TriangleCluster* clusters, const InstanceBall& ball,
                             bool skip, int width, int height) {
  ClusterCull cc;
  cc.clusters = clusters;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cc.m[i][j] = double(xf.m[i][j]);
    cc.t[i] = double(xf.t[i]);
  }
  // cof(M): (M u) x (M v) = cof(M) (u x v), so normals of M's image are cof(M) times the
  // model's; for det M < 0 (a mirror) it also flips them, as the winding flips.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      cc.cof[i][j] = cc.m[i1][j1] * cc.m[i2][j2] - cc.m[i1][j2] * cc.m[i2][j1];
    }
  singular_value_bounds(cc.m, cc.sigma_min, cc.sigma_max);
  cc.kappa = cc.sigma_min > 0 ? cc.sigma_max / cc.sigma_min * (1 + 1e-12) : INFINITY;
  // A camera-space corner is ((m0 x + m1 y) + m2 z) + t in float: four roundings of at
  // most 2^-24 of |m0 x| + |m1 y| + |m2 z| + |t| <= sqrt(3) sigma_max |p| + |t| per
  // coordinate, so with sqrt(3) for the three coordinates 2^-20 (3 sigma_max |p| + 2 |t|)
  // bounds the corner's distance from its exact image, with room; |p| is at most the
  // model's extent.
  const double t_max = std::max({std::fabs(cc.t[0]), std::fabs(cc.t[1]), std::fabs(cc.t[2])});
  cc.eta = 0x1p-20 * (3 * cc.sigma_max * ball.model_extent * (1 + 1e-6) + 2 * t_max);
  cc.h = double(height);
  cc.half_w = 0.5 * width;
  cc.half_h = 0.5 * height;
  cc.band_limit = kGuardLimitPixels;
  // The largest delta of any cluster that passes the projection checks (reach within the
  // guard band, so tau <= band_limit / h).
  const double slope_max = std::sqrt(1 + (cc.band_limit / cc.h) * (cc.band_limit / cc.h));
  const double delta_max = 0x1p-9 + 0x1p-21 * (cc.band_limit + 1) + 2 * cc.h * cc.eta * slope_max;
  cc.line_k[0] = (0.5 - delta_max - cc.half_w) / cc.h;
  cc.line_k[1] = (width - 0.5 + delta_max - cc.half_w) / cc.h;
  cc.line_k[2] = (cc.half_h - (0.5 - delta_max)) / cc.h;  // sy = H / 2 - h y / z
  cc.line_k[3] = (cc.half_h - (height - 0.5 + delta_max)) / cc.h;
  for (int i = 0; i < 4; ++i) cc.line_norm[i] = std::sqrt(1 + cc.line_k[i] * cc.line_k[i]);
  cc.skip = skip && clusters && cc.sigma_min > 0 && std::isfinite(cc.sigma_max);
  if (!cc.skip) return cc;
  // What the instance's ball allows (only to save the tests: either flag may be true for
  // nothing). Facing: every cluster's margin m is at most |C| + R, and its bound at least
  // z_lo^3 / (2 h^2 rho_best) 4 sqrt(2) 2^-9 h / z_hi over the instance's depth range.
  const double* c = ball.center;
  const double cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  const double z_lo = std::max(1.0, c[2] - ball.radius), z_hi = c[2] + ball.radius;
  const double rho = cc.sigma_min * cc.sigma_min / cc.sigma_max * ball.best_half_height;
  cc.back_possible = z_hi > 1 && rho > 0 &&
                     cn + ball.radius > z_lo * z_lo * z_lo / (2 * cc.h * cc.h * rho) *
                                            (4 * std::sqrt(2.0) * 0x1p-9 * cc.h / z_hi) * (1 - 1e-6);
  // The view: some of the ball beyond a line through the outermost pixel centers.
  const double k0[4] = {(0.5 - cc.half_w) / cc.h, (width - 0.5 - cc.half_w) / cc.h, (cc.half_h - 0.5) / cc.h,
                        (cc.half_h - (height - 0.5)) / cc.h};
  const double sign[4] = {1, -1, -1, 1}, u[4] = {c[0], c[0], c[1], c[1]};
  for (int i = 0; i < 4; ++i)
    cc.outside_possible = cc.outside_possible ||
                          sign[i] * (u[i] - k0[i] * c[2]) - ball.radius * 1.001 * std::sqrt(1 + k0[i] * k0[i]) < 0;
  return cc;
}

ClusterFate cluster_fate(const ClusterCull& cc, const TriangleCluster& k) {
  const double kc[3] = {k.center[0], k.center[1], k.center[2]};
  double c[3];
  for (int r = 0; r < 3; ++r) c[r] = cc.m[r][0] * kc[0] + cc.m[r][1] * kc[1] + cc.m[r][2] * kc[2] + cc.t[r];
  // The exact images of the corners lie within ri of c; the float ones within eta more.
  const double ri = cc.sigma_max * double(k.radius) * (1 + 1e-12), eta = cc.eta;
  // Every corner projected: in front of z = 1 and inside the guard band.
  const double z_lo = c[2] - ri - eta, z_hi = c[2] + ri + eta;
  if (!(z_lo >= 1.0 + 1e-6)) return ClusterFate::kept;
  const double tau = (std::sqrt(c[0] * c[0] + c[1] * c[1]) + ri + eta) / z_lo;  // |(x, y)| / z over the ball
  const double reach = std::max(cc.half_w, cc.half_h) + cc.h * tau;
  if (!(reach + 1.0 <= cc.band_limit)) return ClusterFate::kept;
  const double cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  if (cc.back_possible && k.spread < INFINITY) {
    // The plane of every triangle passes at least m behind the eye.
    double a[3];
    for (int r = 0; r < 3; ++r) a[r] = cc.cof[r][0] * k.axis[0] + cc.cof[r][1] * k.axis[1] + cc.cof[r][2] * k.axis[2];
    const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double spread = cc.kappa * double(k.spread) * (1 + 1e-6);
    const double m = (a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) / na - ri - spread * (cn + ri) - 1e-12 * (cn + ri);
    const double rho = cc.sigma_min * cc.sigma_min / cc.sigma_max * double(k.min_half_height);
    const double edge = cc.sigma_min * double(k.min_longest_edge);
    if (na > 0 && m > 0 && rho > 0 && edge > 0) {
      // A snapped coordinate is within delta of the exact projection; the margin that no
      // rounding undoes (header comment).
      const double slope = std::sqrt(1 + tau * tau);
      const double delta = 0x1p-9 + 0x1p-21 * reach + 2 * cc.h * eta * slope / z_lo;
      const double need = z_hi * z_hi * z_hi / (2 * cc.h * cc.h * rho) *
                          (4 * std::sqrt(2.0) * delta * cc.h * slope / z_lo + 8 * delta * delta / edge);
      if (m > need * (1 + 1e-9)) return ClusterFate::back;
    }
  }
  if (cc.outside_possible) {
    // Outside the view: every corner's snapped x below 128 (pixel centers from 0.5), or
    // every one above 256 W - 128, and the same for y, so that no triangle's box holds a
    // center of the view. Each holds when the exact projection is delta_max inside that
    // line over the whole ball: the ball lies on the far side of the plane through the eye
    // and the line, x - k z < 0, when (c_x - k c_z) + ri sqrt(1 + k^2) < 0.
    const double r_out = ri * (1 + 1e-9) + 1e-12 * cn;
    const double sign[4] = {1, -1, -1, 1}, u[4] = {c[0], c[0], c[1], c[1]};
    for (int i = 0; i < 4; ++i)
      if (sign[i] * (u[i] - cc.line_k[i] * c[2]) + r_out * cc.line_norm[i] < 0) return ClusterFate::outside;
  }
  return ClusterFate::kept;
}

}  // namespace facet::pipeline
