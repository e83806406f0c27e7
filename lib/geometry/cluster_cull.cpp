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

ClusterCull cluster_cull_for(const InstanceTransform& xf, const TriangleCluster* clusters, bool skip, int width,
                             int height) {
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
  // bounds the corner's distance from its exact image, with room.
  const double t_max = std::max({std::fabs(cc.t[0]), std::fabs(cc.t[1]), std::fabs(cc.t[2])});
  cc.eta_scale = 0x1p-20 * 3 * cc.sigma_max;
  cc.eta_offset = 0x1p-20 * 2 * t_max;
  cc.h = double(height);
  cc.half_w = 0.5 * width;
  cc.half_h = 0.5 * height;
  cc.band_limit = kGuardLimitPixels;
  cc.skip = skip && clusters && cc.sigma_min > 0 && std::isfinite(cc.sigma_max);
  return cc;
}

ClusterFate cluster_fate(const ClusterCull& cc, const TriangleCluster& k) {
  const double kc[3] = {k.center[0], k.center[1], k.center[2]};
  const double radius = k.radius;
  double c[3];
  for (int r = 0; r < 3; ++r) c[r] = cc.m[r][0] * kc[0] + cc.m[r][1] * kc[1] + cc.m[r][2] * kc[2] + cc.t[r];
  // The exact images of the corners lie within ri of c; the float ones within eta more.
  const double ri = cc.sigma_max * radius * (1 + 1e-12);
  const double eta = cc.eta_scale * (std::sqrt(kc[0] * kc[0] + kc[1] * kc[1] + kc[2] * kc[2]) + radius) + cc.eta_offset;
  // Every corner projected: in front of z = 1 and inside the guard band.
  const double z_lo = c[2] - ri - eta, z_hi = c[2] + ri + eta;
  if (!(z_lo >= 1.0 + 1e-6)) return ClusterFate::kept;
  const double tau = (std::sqrt(c[0] * c[0] + c[1] * c[1]) + ri + eta) / z_lo;  // |(x, y)| / z over the ball
  const double reach = std::max(cc.half_w, cc.half_h) + cc.h * tau;
  if (!(reach + 1.0 <= cc.band_limit)) return ClusterFate::kept;
  // A snapped coordinate is within delta of the exact projection (header comment).
  const double slope = std::sqrt(1 + tau * tau);
  const double delta = 0x1p-9 + 0x1p-21 * reach + 2 * cc.h * eta * slope / z_lo;
  const double cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  if (k.spread < INFINITY) {
    // The plane of every triangle passes at least m behind the eye.
    double a[3];
    for (int r = 0; r < 3; ++r) a[r] = cc.cof[r][0] * k.axis[0] + cc.cof[r][1] * k.axis[1] + cc.cof[r][2] * k.axis[2];
    const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double spread = cc.kappa * double(k.spread) * (1 + 1e-6);
    const double m = (a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) / na - ri - spread * (cn + ri) - 1e-12 * (cn + ri);
    // The margin that no rounding undoes.
    const double rho = cc.sigma_min * cc.sigma_min / cc.sigma_max * double(k.min_half_height);
    const double edge = cc.sigma_min * double(k.min_longest_edge);
    if (na > 0 && m > 0 && rho > 0 && edge > 0) {
      const double need = z_hi * z_hi * z_hi / (2 * cc.h * cc.h * rho) *
                          (4 * std::sqrt(2.0) * delta * cc.h * slope / z_lo + 8 * delta * delta / edge);
      if (m > need * (1 + 1e-9)) return ClusterFate::back;
    }
  }
  // Outside the view: every corner's snapped x below 128 (pixel centers from 0.5), or every
  // one above 256 W - 128, and the same for y, so that no triangle's box holds a center of
  // the view. Each holds when the exact projection is delta inside that line for the whole
  // ball: the ball lies on the far side of the plane through the eye and the line,
  // x - k z < 0 with k = (line - W / 2) / h, when (c_x - k c_z) + ri sqrt(1 + k^2) < 0.
  const double w = 2 * cc.half_w, hh = 2 * cc.half_h, r_out = ri * (1 + 1e-9) + 1e-12 * cn;
  auto beyond = [&](double kx, double sign, double cu) {  // sign (c_u - k c_z) + r sqrt(1 + k^2) < 0
    return sign * (cu - kx * c[2]) + r_out * std::sqrt(1 + kx * kx) < 0;
  };
  const double k_left = (0.5 - delta - cc.half_w) / cc.h, k_right = (w - 0.5 + delta - cc.half_w) / cc.h;
  // sy = H / 2 - h y / z: above the top line is y / z > (H / 2 - line) / h.
  const double k_top = (cc.half_h - (0.5 - delta)) / cc.h, k_bottom = (cc.half_h - (hh - 0.5 + delta)) / cc.h;
  if (beyond(k_left, 1, c[0]) || beyond(k_right, -1, c[0]) || beyond(k_top, -1, c[1]) || beyond(k_bottom, 1, c[1]))
    return ClusterFate::outside;
  return ClusterFate::kept;
}

}  // namespace facet::pipeline
