// Curved shading's per-triangle set-up, written once over a lane policy: the sphere fit
// (fit_curved's rule) and the sphere patch (design.md section 2, "Sphere patches") of one
// triangle per lane, in double, with no branch on a lane's data: each rule becomes a mask
// and each outcome a select. ScalarLanes (one triangle, plain double) serves the scalar
// row and the clipping path; geometry/curved_setup_impl.hpp gives xsimd's double batches.
// Both run the same operations in the same order (IEEE division and square root are
// correctly rounded in lanes as in scalar code, and the build does not contract), so a
// triangle's record holds the same bits on every ISA.
#pragma once

#include <cmath>

#include "geometry/curved_fit.hpp"
#include "geometry/curved_setup.hpp"
#include "records/triangle_records.hpp"

namespace facet::pipeline {

// One lane: D a double, M a bool.
struct ScalarLanes {
  using D = double;
  using M = bool;
  static D sqrt(D x) { return std::sqrt(x); }
  static D abs(D x) { return std::fabs(x); }
  static D floor(D x) { return std::floor(x); }
  static D ceil(D x) { return std::ceil(x); }
  static D select(M m, D a, D b) { return m ? a : b; }
  static D load(const double* x) { return *x; }
  static void store(D v, double* x) { *x = v; }
};

// The fit of curved_fit.hpp per lane: the outcome as a number (CurvedFit's value), the
// sphere (where the outcome is CurvedFit::sphere) and the longest edge squared.
template <class L>
struct SphereLanes {
  typename L::D fit, c[3], r, edge2;
};

// The patch per lane: the outcome as a number (PatchSetup's value); where it is
// PatchSetup::patch, the pixel box (integer-valued) and the first kPatchMeshBox floats of
// ShadeStore::patch's block (the mesh box is the caller's).
template <class L>
struct PatchLanes {
  typename L::D setup, box[4], block[ShadeStore::kPatchMeshBox];
};

// The fit and the patch over lane policy L (ScalarLanes, or curved_setup_impl.hpp's
// XsimdDoubleLanes). min and max are selects, not the policy's own, so that every policy
// breaks ties (-0 against +0) and treats NaN alike.
template <class L>
struct CurvedLanes {
  using D = typename L::D;
  using M = typename L::M;

  static D min(D a, D b) { return L::select(b < a, b, a); }
  static D max(D a, D b) { return L::select(a < b, b, a); }
  static D dot(const D a[3], const D b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  static void cross(const D a[3], const D b[3], D out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
  }
  static D code(int value) { return D(double(value)); }

  // r = sum (p_i - p_mean).(n_i - n_mean) / sum |n_i - n_mean|^2, c = p_mean - r n_mean
  // (least squares for c + r n_i ~ p_i), with CurvedLimits' fallback rules in their order.
  // p[k][r], n[k][r]: corner k's coordinate r, camera space, n unit.
  static SphereLanes<L> fit(const D p[3][3], const D n[3][3]) {
    using Lim = CurvedLimits;
    D pm[3], nm[3];
    for (int r = 0; r < 3; ++r) {
      pm[r] = (p[0][r] + p[1][r] + p[2][r]) / D(3.0);
      nm[r] = (n[0][r] + n[1][r] + n[2][r]) / D(3.0);
    }
    D dp[3][3], dn[3][3], num(0.0), den(0.0), edge2(0.0);
    for (int k = 0; k < 3; ++k) {
      D e2(0.0);
      for (int r = 0; r < 3; ++r) {
        dp[k][r] = p[k][r] - pm[r];
        dn[k][r] = n[k][r] - nm[r];
        num = num + dp[k][r] * dn[k][r];
        den = den + dn[k][r] * dn[k][r];
        const D e = p[(k + 1) % 3][r] - p[k][r];
        e2 = e2 + e * e;
      }
      edge2 = max(edge2, e2);
    }
    const D sum = num + edge2;
    const M no_triangle = !(edge2 > D(0.0)) || !(sum - sum == D(0.0));  // zero size, or not finite
    const M agree = !(den > D(Lim::kFlatSpread));
    const D radius = num / den, edge = L::sqrt(edge2), size = L::abs(radius);
    const M huge = !(size <= D(Lim::kMaxRadius) * edge);
    const M tiny = size < D(Lim::kMinRadius) * edge;
    const D limit = min(D(Lim::kResidualOfEdge) * edge, D(Lim::kResidualOfRadius) * size);
    M off = tiny;
    for (int k = 0; k < 3; ++k) {
      D miss2(0.0);
      for (int r = 0; r < 3; ++r) {
        const D d = dp[k][r] - radius * dn[k][r];  // p_k - (c + r n_k)
        miss2 = miss2 + d * d;
      }
      off = off || !(miss2 <= limit * limit);  // a crease or inconsistent normals
    }
    const D misfit = code(int(CurvedFit::misfit)), planar = code(int(CurvedFit::planar));
    SphereLanes<L> s;
    s.fit = L::select(no_triangle, misfit,
                      L::select(agree || huge, planar, L::select(off, misfit, code(int(CurvedFit::sphere)))));
    for (int r = 0; r < 3; ++r) s.c[r] = pm[r] - radius * nm[r];
    s.r = radius;
    s.edge2 = edge2;
    return s;
  }

  // ShadeStore::curved's fields of the fit: c, r^2, 1/r, the squared reach; where the
  // triangle falls back to plain Phong, 0 and a reach^2 of -1 (no pixel takes the sphere).
  static void curved_fields(const SphereLanes<L>& s, D out[ShadeStore::kCurvedFields]) {
    using Lim = CurvedLimits;
    const M fitted = s.fit == code(int(CurvedFit::sphere));
    const D zero(0.0);
    out[ShadeStore::kCx] = L::select(fitted, s.c[0], zero);
    out[ShadeStore::kCy] = L::select(fitted, s.c[1], zero);
    out[ShadeStore::kCz] = L::select(fitted, s.c[2], zero);
    out[ShadeStore::kR2] = L::select(fitted, s.r * s.r, zero);
    out[ShadeStore::kInvR] = L::select(fitted, D(1.0) / s.r, zero);
    out[ShadeStore::kReach2] = L::select(fitted, D(Lim::kReachOfEdge * Lim::kReachOfEdge) * s.edge2, D(-1.0));
  }

  // The patch is {c + r u : u in the cone from c through the corners}. Each of its points
  // is c + l (Y - c) for a point Y of the triangle and l = r / |Y - c| in
  // [r / max |p_i - c|, r / d], d the distance from c to the triangle's plane: so it lies
  // in the convex hull of the corners scaled from c by those two factors, and its
  // projection in the box of theirs. A point c + r u faces the camera (at the origin)
  // where u.(c + r u) < 0, u.c < -r: the patch has one when the cap around its mean
  // direction that holds its corners comes within the horizon's angle, acos(r / |c|), of
  // -c. `front`: the snapped triangle faces the camera (only a back face's patch is tested
  // for visibility); width x height: the frame.
  static PatchLanes<L> patch(const SphereLanes<L>& s, const D p[3][3], M front, D width, D height) {
    using Lim = PatchLimits;
    const D zero(0.0), one(1.0);
    const D* c = s.c;
    const D r = s.r;
    // q = |c|^2 - r^2 > 0: the camera is outside the sphere.
    const D q = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - r * r;
    M fits = s.fit == code(int(CurvedFit::sphere)) && r > zero && q > zero;
    D u[3][3], len[3], far_corner = zero;
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) u[k][a] = p[k][a] - c[a];
      len[k] = L::sqrt(dot(u[k], u[k]));
      fits = fits && len[k] > zero;
      far_corner = max(far_corner, len[k]);
    }
    const M hidden = !front && faces_away(c, r, u, len);

    D normal[3], e1[3], e2[3];
    for (int a = 0; a < 3; ++a) e1[a] = u[1][a] - u[0][a], e2[a] = u[2][a] - u[0][a];
    cross(e1, e2, normal);
    const D nlen = L::sqrt(dot(normal, normal));
    const D d = L::abs(dot(normal, u[0])) / nlen;
    M bounded = nlen > zero && d >= D(Lim::kMinPlaneDistance) * r;
    // The box of the hull, and the nearest z on it.
    const D scale[2] = {min(one, r / far_corner), r / d};
    D lo_x(3e38), hi_x(-3e38), lo_y(3e38), hi_y(-3e38), near_z(3e38);
    const D half_width = D(0.5) * width, half_height = D(0.5) * height;
    for (int k = 0; k < 3; ++k)
      for (const D& l : scale) {
        const D hx = c[0] + l * u[k][0], hy = c[1] + l * u[k][1], hz = c[2] + l * u[k][2];
        bounded = bounded && hz >= one;  // in front of the near plane
        const D to_screen = height / hz;
        const D sx = half_width + hx * to_screen, sy = half_height - hy * to_screen;
        lo_x = min(lo_x, sx), hi_x = max(hi_x, sx);
        lo_y = min(lo_y, sy), hi_y = max(hi_y, sy);
        near_z = min(near_z, hz);
      }
    const D guard(16000.0);
    bounded = bounded && lo_x >= -guard && hi_x <= guard && lo_y >= -guard && hi_y <= guard;
    // Pixel centers px + 0.5 in [lo, hi], widened by a hundredth of a pixel for rounding.
    PatchLanes<L> out;
    out.box[0] = max(zero, L::ceil(lo_x - D(0.51)));
    out.box[1] = max(zero, L::ceil(lo_y - D(0.51)));
    out.box[2] = min(width - one, L::floor(hi_x - D(0.49)));
    out.box[3] = min(height - one, L::floor(hi_y - D(0.49)));
    const M empty = out.box[0] > out.box[2] || out.box[1] > out.box[3];
    D* b = out.block;
    b[ShadeStore::kPatchQ] = q;
    for (int a = 0; a < 3; ++a) b[ShadeStore::kPatchC + a] = c[a];
    b[ShadeStore::kPatchInvQ] = one / q;
    b[ShadeStore::kPatchMaxInvZ] = (one / near_z) * D(1.0 + 0x1p-16);  // slack for the float it is stored in
    M sided(true);
    for (int k = 0; k < 3; ++k) {
      // Side k: the plane through c and corners k and k + 1, its normal toward corner k + 2.
      D m[3];
      cross(u[k], u[(k + 1) % 3], m);
      const D mlen = L::sqrt(dot(m, m));
      sided = sided && mlen > zero;
      const D toward = L::select(dot(m, u[(k + 2) % 3]) < zero, D(-1.0), one) / mlen;
      D* side = b + ShadeStore::patch_side(k);
      for (int a = 0; a < 3; ++a) side[a] = m[a] * toward;
      side[3] = dot(side, c) - D(Lim::kSideTolerance) * r;
    }
    out.setup = L::select(
        !fits, code(int(PatchSetup::none)),
        L::select(hidden, code(int(PatchSetup::hidden)),
                  L::select(!bounded, code(int(PatchSetup::none)),
                            L::select(empty, code(int(PatchSetup::off_screen)),
                                      L::select(sided, code(int(PatchSetup::patch)), code(int(PatchSetup::none)))))));
    return out;
  }

  // Whether no point of the patch with corner offsets u (lengths len) faces the camera,
  // without an arccosine: with S the cap's radius, H the horizon's angle and E the slack,
  // visible when angle(mean, -c) < S + H + E, i.e. when S + H + E >= pi or
  // mean.(-c/|c|) > cos(S + H + E), by the angle-sum formulas.
  static M faces_away(const D c[3], D r, const D u[3][3], const D len[3]) {
    const D zero(0.0), one(1.0);
    D unit[3][3], mean[3];
    for (int k = 0; k < 3; ++k) {
      const D inv = one / len[k];
      for (int a = 0; a < 3; ++a) unit[k][a] = u[k][a] * inv;
    }
    for (int a = 0; a < 3; ++a) mean[a] = unit[0][a] + unit[1][a] + unit[2][a];
    const D mlen = L::sqrt(dot(mean, mean));
    const D inv_mlen = one / mlen;
    for (int a = 0; a < 3; ++a) mean[a] = mean[a] * inv_mlen;
    D cos_s = one;
    for (int k = 0; k < 3; ++k) cos_s = min(cos_s, dot(mean, unit[k]));
    cos_s = max(cos_s, D(-1.0));
    const D sin_s = L::sqrt(max(zero, one - cos_s * cos_s));
    const D clen = L::sqrt(dot(c, c));
    const D cos_h = r / clen, sin_h = L::sqrt(max(zero, one - cos_h * cos_h));
    const D cos_sh = cos_s * cos_h - sin_s * sin_h, sin_sh = sin_s * cos_h + cos_s * sin_h;
    constexpr double kE = PatchLimits::kHorizonSlack;
    const D cos_e(1 - 0.5 * kE * kE), sin_e(kE);
    const D cos_t = cos_sh * cos_e - sin_sh * sin_e, sin_t = sin_sh * cos_e + cos_sh * sin_e;
    return mlen > zero && sin_t > zero && !(-dot(mean, c) / clen > cos_t);
  }

  // Lanes [i, i + the policy's width) of `g`.
  static void compute(CurvedGroup& g, int i, int width, int height) {
    D p[3][3], n[3][3];
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) {
        p[k][a] = L::load(g.p[k][a] + i);
        n[k][a] = L::load(g.n[k][a] + i);
      }
    const SphereLanes<L> s = fit(p, n);
    L::store(s.fit, g.fit + i);
    D fields[ShadeStore::kCurvedFields];
    curved_fields(s, fields);
    for (int f = 0; f < ShadeStore::kCurvedFields; ++f) L::store(fields[f], g.curved[f] + i);
    const PatchLanes<L> patch_lanes = patch(s, p, L::load(g.front + i) != D(0.0), D(double(width)), D(double(height)));
    L::store(patch_lanes.setup, g.setup + i);
    for (int b = 0; b < 4; ++b) L::store(patch_lanes.box[b], g.box[b] + i);
    for (int f = 0; f < ShadeStore::kPatchMeshBox; ++f) L::store(patch_lanes.block[f], g.block[f] + i);
  }
};

}  // namespace facet::pipeline
