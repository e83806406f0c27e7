#include "geometry/curved_fit.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/curved_lanes.hpp"
#include "geometry/curved_setup.hpp"

namespace facet::pipeline {

CurvedFit fit_curved(const float* const p[3], const float n[3][3], float out[ShadeStore::kCurvedFields]) {
  using Lanes = CurvedLanes<ScalarLanes>;
  double pd[3][3], nd[3][3];
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) pd[k][a] = double(p[k][a]), nd[k][a] = double(n[k][a]);
  const SphereLanes<ScalarLanes> s = Lanes::fit(pd, nd);
  double fields[ShadeStore::kCurvedFields];
  Lanes::curved_fields(s, fields);
  for (int f = 0; f < ShadeStore::kCurvedFields; ++f) out[f] = float(fields[f]);
  return CurvedFit(int(s.fit));
}

void curved_setup_scalar(CurvedGroup& group, int count, int width, int height) {
  for (int i = 0; i < count; ++i) CurvedLanes<ScalarLanes>::compute(group, i, width, height);
}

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
