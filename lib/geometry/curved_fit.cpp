#include "geometry/curved_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace facet::pipeline {

CurvedFit fit_curved(const float* const p[3], const float n[3][3], float out[ShadeStore::kCurvedFields],
                     double sphere[4]) {
  using L = CurvedLimits;
  out[ShadeStore::kCx] = out[ShadeStore::kCy] = out[ShadeStore::kCz] = 0.0f;
  out[ShadeStore::kR2] = 0.0f;
  out[ShadeStore::kInvR] = 0.0f;
  out[ShadeStore::kReach2] = -1.0f;
  double pm[3], nm[3];
  for (int r = 0; r < 3; ++r) {
    pm[r] = (double(p[0][r]) + double(p[1][r]) + double(p[2][r])) / 3.0;
    nm[r] = (double(n[0][r]) + double(n[1][r]) + double(n[2][r])) / 3.0;
  }
  double dp[3][3], dn[3][3], num = 0, den = 0, edge2 = 0;
  for (int k = 0; k < 3; ++k) {
    double e2 = 0;
    for (int r = 0; r < 3; ++r) {
      dp[k][r] = double(p[k][r]) - pm[r];
      dn[k][r] = double(n[k][r]) - nm[r];
      num += dp[k][r] * dn[k][r];
      den += dn[k][r] * dn[k][r];
      const double e = double(p[(k + 1) % 3][r]) - double(p[k][r]);
      e2 += e * e;
    }
    edge2 = std::max(edge2, e2);
  }
  if (!(edge2 > 0) || !std::isfinite(num + edge2)) return CurvedFit::misfit;  // no triangle
  if (!(den > L::kFlatSpread)) return CurvedFit::planar;
  const double radius = num / den, edge = std::sqrt(edge2), size = std::fabs(radius);
  if (!(size <= L::kMaxRadius * edge)) return CurvedFit::planar;
  if (size < L::kMinRadius * edge) return CurvedFit::misfit;
  const double limit = std::min(L::kResidualOfEdge * edge, L::kResidualOfRadius * size);
  for (int k = 0; k < 3; ++k) {
    double miss2 = 0;
    for (int r = 0; r < 3; ++r) {
      const double d = dp[k][r] - radius * dn[k][r];  // p_k - (c + r n_k)
      miss2 += d * d;
    }
    if (!(miss2 <= limit * limit)) return CurvedFit::misfit;  // a crease or inconsistent normals
  }
  out[ShadeStore::kCx] = float(pm[0] - radius * nm[0]);
  out[ShadeStore::kCy] = float(pm[1] - radius * nm[1]);
  out[ShadeStore::kCz] = float(pm[2] - radius * nm[2]);
  out[ShadeStore::kR2] = float(radius * radius);
  out[ShadeStore::kInvR] = float(1.0 / radius);
  out[ShadeStore::kReach2] = float(L::kReachOfEdge * L::kReachOfEdge * edge2);
  if (sphere) {
    for (int r = 0; r < 3; ++r) sphere[r] = pm[r] - radius * nm[r];
    sphere[3] = radius;
  }
  return CurvedFit::sphere;
}

namespace {
// In float: the patch is stored in float, and its box and bounds carry slack for it.
using V3 = std::array<float, 3>;
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
float dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 scaled(const V3& a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
// Whether no point of the patch with corner directions `unit` faces the camera (see
// make_patch).
bool hidden(const V3& c, float r, const V3 unit[3]) {
  using L = PatchLimits;
  V3 mean{unit[0][0] + unit[1][0] + unit[2][0], unit[0][1] + unit[1][1] + unit[2][1],
          unit[0][2] + unit[1][2] + unit[2][2]};
  const float mlen = std::sqrt(dot(mean, mean));
  if (!(mlen > 0)) return false;
  mean = scaled(mean, 1.0f / mlen);
  float cos_s = 1;
  for (int k = 0; k < 3; ++k) cos_s = std::min(cos_s, dot(mean, unit[k]));
  cos_s = std::max(cos_s, -1.0f);
  const float sin_s = std::sqrt(std::max(0.0f, 1 - cos_s * cos_s));
  const float clen = std::sqrt(dot(c, c));
  const float cos_h = r / clen, sin_h = std::sqrt(std::max(0.0f, 1 - cos_h * cos_h));
  const float cos_sh = cos_s * cos_h - sin_s * sin_h, sin_sh = sin_s * cos_h + cos_s * sin_h;
  const float cos_e = float(1 - 0.5 * L::kHorizonSlack * L::kHorizonSlack), sin_e = float(L::kHorizonSlack);
  const float cos_t = cos_sh * cos_e - sin_sh * sin_e, sin_t = sin_sh * cos_e + cos_sh * sin_e;
  return sin_t > 0 && !(-dot(mean, c) / clen > cos_t);
}
}  // namespace

// The patch is {c + r u : u in the cone from c through the corners}. Each of its points is
// c + l (Y - c) for a point Y of the triangle and l = r / |Y - c| in [r / max |p_i - c|,
// r / d], d the distance from c to the triangle's plane: so it lies in the convex hull of
// the corners scaled from c by those two factors, and its projection in the box of theirs.
// A point c + r u faces the camera (at the origin) where u.(c + r u) < 0, u.c < -r: the
// patch has one when the cap around its mean direction that holds its corners comes
// within the horizon's angle, acos(r / |c|), of -c.
PatchSetup make_patch(const double sphere[4], const float* const p[3], bool front, int width, int height,
                      Patch& out) {
  using L = PatchLimits;
  // q in double: |c|^2 - r^2 cancels when the camera is near the sphere.
  const double q = sphere[0] * sphere[0] + sphere[1] * sphere[1] + sphere[2] * sphere[2] - sphere[3] * sphere[3];
  const V3 c{float(sphere[0]), float(sphere[1]), float(sphere[2])};
  const float r = float(sphere[3]);
  if (!(r > 0) || !(q > 0)) return PatchSetup::none;
  V3 u[3];
  float far_corner = 0, len[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = sub(V3{p[k][0], p[k][1], p[k][2]}, c);
    len[k] = std::sqrt(dot(u[k], u[k]));
    if (!(len[k] > 0)) return PatchSetup::none;
    far_corner = std::max(far_corner, len[k]);
  }
  // Visibility (back faces: a front face's patch has points that face the camera, and one
  // that had none would draw nothing), without an arccosine: with S the cap's radius, H
  // the horizon's angle and E the slack, visible when angle(mean, -c) < S + H + E, i.e.
  // when S + H + E >= pi or mean.(-c/|c|) > cos(S + H + E), by the angle-sum formulas.
  if (!front) {
    const V3 unit[3] = {scaled(u[0], 1.0f / len[0]), scaled(u[1], 1.0f / len[1]), scaled(u[2], 1.0f / len[2])};
    if (hidden(c, r, unit)) return PatchSetup::hidden;
  }
  V3 normal = cross(sub(u[1], u[0]), sub(u[2], u[0]));
  const float nlen = std::sqrt(dot(normal, normal));
  if (!(nlen > 0)) return PatchSetup::none;
  const float d = std::fabs(dot(normal, u[0])) / nlen;
  if (!(d >= float(L::kMinPlaneDistance) * r)) return PatchSetup::none;
  // The box of the hull, and the nearest z on it.
  const float scale[2] = {std::min(1.0f, r / far_corner), r / d};
  float lo_x = 3e38f, hi_x = -3e38f, lo_y = 3e38f, hi_y = -3e38f, near_z = 3e38f;
  for (int k = 0; k < 3; ++k)
    for (float l : scale) {
      const V3 h{c[0] + l * u[k][0], c[1] + l * u[k][1], c[2] + l * u[k][2]};
      if (!(h[2] >= 1.0f)) return PatchSetup::none;  // behind the near plane
      const float to_screen = float(height) / h[2];
      const float sx = 0.5f * float(width) + h[0] * to_screen, sy = 0.5f * float(height) - h[1] * to_screen;
      lo_x = std::min(lo_x, sx), hi_x = std::max(hi_x, sx);
      lo_y = std::min(lo_y, sy), hi_y = std::max(hi_y, sy);
      near_z = std::min(near_z, h[2]);
    }
  constexpr float kGuard = 16000;
  if (!(lo_x >= -kGuard && hi_x <= kGuard && lo_y >= -kGuard && hi_y <= kGuard)) return PatchSetup::none;
  // Pixel centers px + 0.5 in [lo, hi], widened by a hundredth of a pixel for rounding
  // (float's at the guard band's 16000 pixels is 0.001).
  out.x0 = std::max(0, int(std::ceil(lo_x - 0.51f)));
  out.x1 = std::min(width - 1, int(std::floor(hi_x - 0.49f)));
  out.y0 = std::max(0, int(std::ceil(lo_y - 0.51f)));
  out.y1 = std::min(height - 1, int(std::floor(hi_y - 0.49f)));
  if (out.x0 > out.x1 || out.y0 > out.y1) return PatchSetup::off_screen;
  float* b = out.block;
  b[ShadeStore::kPatchMaxInvZ] = (1.0f / near_z) * (1.0f + 0x1p-16f);
  for (int k = 0; k < 3; ++k) b[ShadeStore::kPatchC + k] = c[k];
  b[ShadeStore::kPatchQ] = float(q);
  b[ShadeStore::kPatchInvQ] = float(1.0 / q);
  for (int k = 0; k < 3; ++k) {
    // Side k: the plane through c and corners k and k + 1, its normal toward corner k + 2.
    V3 m = cross(u[k], u[(k + 1) % 3]);
    const float len = std::sqrt(dot(m, m));
    if (!(len > 0)) return PatchSetup::none;
    m = scaled(m, (dot(m, u[(k + 2) % 3]) < 0 ? -1.0f : 1.0f) / len);
    float* side = b + ShadeStore::patch_side(k);
    side[0] = m[0], side[1] = m[1], side[2] = m[2];
    side[3] = dot(m, c) - float(L::kSideTolerance) * r;
  }
  return PatchSetup::patch;
}

}  // namespace facet::pipeline

namespace facet::pipeline {

// A patch point X = c + r u faces the camera where u.X < 0. Over the patch u is the radial
// projection y / |y| of a point y of the triangle conv(u_k) (|y| <= 1), so for any w with
// u_k.w >= 0 at every corner, u.w = y.w / |y| >= min_k u_k.w: a linear function's least
// value on the patch is at a corner. With w = m, the direction to the triangle's centroid,
// and X's direction within V of m: u.X / |X| >= min_k u_k.m - V. The fit's residual rule
// keeps u_k within 1/256 radian of n_k (0.008 in u_k.m, with normalization's slack); V is
// at most 2.5 L / the nearest corner's distance (L the longest edge; the patch's hull lies
// within 2 L of the centroid) while L < near / 10.
bool surely_hidden(const float* const p[3], const float n[3][3]) {
  float m[3], near = 3.4e38f, edge = 0.0f;
  for (int r = 0; r < 3; ++r) m[r] = p[0][r] + p[1][r] + p[2][r];
  const float inv_m = 1.0f / std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
  float g = 2.0f;
  for (int k = 0; k < 3; ++k) {
    near = std::min(near, std::sqrt(p[k][0] * p[k][0] + p[k][1] * p[k][1] + p[k][2] * p[k][2]));
    g = std::min(g, (n[k][0] * m[0] + n[k][1] * m[1] + n[k][2] * m[2]) * inv_m);
    float e2 = 0.0f;
    for (int r = 0; r < 3; ++r) {
      const float e = p[(k + 1) % 3][r] - p[k][r];
      e2 += e * e;
    }
    edge = std::max(edge, e2);
  }
  edge = std::sqrt(edge);
  if (!(edge < 0.1f * near)) return false;
  return g > 0.008f + 2.5f * edge / near + 0.01f;  // 0.01: float rounding, with room
}

}  // namespace facet::pipeline
