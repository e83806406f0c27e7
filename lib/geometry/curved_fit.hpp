// Curved shading's per-triangle sphere (docs/design.md section 2, "Curved"): fitted once per
// triangle in set-up, read per pixel by tile pass 2.
#pragma once

#include "records/triangle_records.hpp"

namespace facet::pipeline {

// The fallback thresholds of the fit, relative to the triangle's longest edge L and the
// fitted radius r (docs/design.md section 2 states the rule and why).
struct CurvedLimits {
  static constexpr double kFlatSpread = 1e-10;            // sum |n_i - n_mean|^2 at most this: a plane
  static constexpr double kMaxRadius = 1024;              // |r| > 1024 L: the sphere is the plane to L/8192
  static constexpr double kMinRadius = 0.25;              // |r| < L/4: no sphere through the corners is that small
  static constexpr double kResidualOfEdge = 1.0 / 64;     // a corner off the sphere by more than L/64,
  static constexpr double kResidualOfRadius = 1.0 / 256;  // or |r|/256 (its normal turns 0.22 degrees)
  static constexpr double kReachOfEdge = 1;               // per pixel: the hit at most L from the chord
};

// The sphere c + r n_i ~ p_i fitted to the camera-space corners `p` and unit normals `n`
// by least squares (r = sum (p_i - p_mean).(n_i - n_mean) / sum |n_i - n_mean|^2,
// c = p_mean - r n_mean), in double, into the ShadeStore::curved fields of one record:
// c, r^2, 1/r, the squared reach. A triangle that falls back to plain Phong gets
// 1/r = 0 and reach^2 = -1 (no pixel takes the sphere). The result says which rule
// decided, for FrameStats::curved_planar and curved_misfit. (fit_curved is one lane of
// geometry/curved_lanes.hpp's fit, for triangles set up one at a time.)
enum class CurvedFit : unsigned char {
  sphere,  // fitted: pixels take the sphere
  planar,  // the normals agree, or the sphere is the plane to L/8192: Phong
  misfit,  // |r| < L/4 or a corner off the sphere (a crease, inconsistent normals), or no triangle: Phong
};
CurvedFit fit_curved(const float* const p[3], const float n[3][3], float out[ShadeStore::kCurvedFields]);

// Sphere patches (docs/design.md section 2, "Sphere patches"): a convex fit (r > 0) of a
// triangle with every corner in front of the near plane is drawn as the part of its
// sphere inside the cone from c through its corners, with the sphere's depth, besides its
// mesh coverage (front-facing triangles only).
struct PatchLimits {
  static constexpr double kSideTolerance = 1e-4;  // a pixel inside side k where m_k.(X - c) >= -1e-4 r
  static constexpr double kMinPlaneDistance = 0.05;  // c at least 0.05 r from the triangle's plane
  static constexpr double kHorizonSlack = 1e-3;      // radians added to the visibility cap test
};
// What geometry/curved_lanes.hpp decides for a fitted triangle.
enum class PatchSetup : unsigned char {
  patch,       // drawn as its patch
  hidden,      // no point of the patch faces the camera: culled as a back face
  off_screen,  // its box misses the view
  none,        // not a patch (camera inside the sphere, a corner or the patch behind the near
               // plane or beyond the guard band, c too near the plane): the triangle as before
};

// A cheap test, before any fit, that a back face's patch cannot face the camera (it draws
// nothing): every corner's normal points away from the direction to the triangle's
// centroid by more than the view angle the patch subtends and the fit's residual can turn
// it (curved_fit.cpp gives the bound).
bool surely_hidden(const float* const p[3], const float n[3][3]);

}  // namespace facet::pipeline
