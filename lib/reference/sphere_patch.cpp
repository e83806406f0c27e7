#include "reference/sphere_patch.hpp"

#include <algorithm>
#include <cmath>

#include "reference/clip_near.hpp"
#include "reference/projection.hpp"

namespace facet::reference {

namespace {
constexpr double kSideTolerance = 1e-4;     // inside side k where m_k.(X - c) >= -1e-4 r
constexpr double kMinPlaneDistance = 0.05;  // the centre at least r/20 from the plane
}  // namespace

bool make_sphere_patch(const CurvedSphere& sphere, const CameraTriangle& corners, int width, int height,
                       SpherePatch& out) {
  const glm::dvec3 c = sphere.center;
  const double r = sphere.radius;
  if (!sphere.fitted || !(r > 0) || !(glm::dot(c, c) > r * r)) return false;
  glm::dvec3 u[3];
  double farthest = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(corners[k].position.z >= kNearZ)) return false;
    u[k] = corners[k].position - c;
    farthest = std::max(farthest, glm::length(u[k]));
  }
  const glm::dvec3 n = glm::cross(u[1] - u[0], u[2] - u[0]);
  if (!(glm::length(n) > 0)) return false;
  const double d = std::fabs(glm::dot(glm::normalize(n), u[0]));
  if (!(d >= kMinPlaneDistance * r)) return false;
  // The patch's points are c + l (Y - c), Y on the triangle, l in [r / farthest, r / d]:
  // inside the hull of the corners scaled from c by those factors, whose screen box holds
  // the patch's.
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (int k = 0; k < 3; ++k)
    for (double l : {std::min(1.0, r / farthest), r / d}) {
      const glm::dvec3 h = c + l * u[k];
      if (!(h.z >= kNearZ)) return false;
      const double sx = 0.5 * width + h.x / h.z * height, sy = 0.5 * height - h.y / h.z * height;
      lo_x = std::min(lo_x, sx), hi_x = std::max(hi_x, sx), lo_y = std::min(lo_y, sy), hi_y = std::max(hi_y, sy);
    }
  out.center = c;
  out.radius = r;
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 m = glm::cross(u[k], u[(k + 1) % 3]);
    if (!(glm::length(m) > 0)) return false;
    m = glm::normalize(m);
    out.side[k] = glm::dot(m, u[(k + 2) % 3]) < 0 ? -m : m;
  }
  out.x0 = std::max(0, int(std::ceil(lo_x - 0.5)));
  out.x1 = std::min(width - 1, int(std::floor(hi_x - 0.5)));
  out.y0 = std::max(0, int(std::ceil(lo_y - 0.5)));
  out.y1 = std::min(height - 1, int(std::floor(hi_y - 0.5)));
  return true;
}

bool patch_hit(const SpherePatch& patch, int px, int py, int width, int height, glm::dvec3& point) {
  // The ray t D, D = (x', y', 1): |t D - c|^2 = r^2 at t = (b -+ sqrt(b^2 - a q)) / a,
  // a = |D|^2, b = D.c, q = |c|^2 - r^2; the entry is the smaller root.
  const glm::dvec3 dir = point_at_pixel(px, py, 1.0, width, height);
  const glm::dvec3& c = patch.center;
  const double a = glm::dot(dir, dir), b = glm::dot(dir, c);
  const double q = glm::dot(c, c) - patch.radius * patch.radius;
  const double disc = b * b - a * q;
  if (disc < 0 || !(b > 0)) return false;
  point = (b - std::sqrt(disc)) / a * dir;
  for (const glm::dvec3& m : patch.side)
    if (!(glm::dot(m, point - c) >= -kSideTolerance * patch.radius)) return false;
  return true;
}

}  // namespace facet::reference
