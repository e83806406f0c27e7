#include "reference/curved_surface.hpp"

#include <algorithm>
#include <cmath>

namespace facet::reference {

CurvedSphere fit_sphere(const CameraTriangle& t) {
  CurvedSphere out;
  const glm::dvec3 p_mean = (t[0].position + t[1].position + t[2].position) / 3.0;
  const glm::dvec3 n_mean = (t[0].normal + t[1].normal + t[2].normal) / 3.0;
  double along = 0, spread = 0, longest = 0;
  for (int i = 0; i < 3; ++i) {
    along += glm::dot(t[i].position - p_mean, t[i].normal - n_mean);
    spread += glm::dot(t[i].normal - n_mean, t[i].normal - n_mean);
    longest = std::max(longest, glm::length(t[(i + 1) % 3].position - t[i].position));
  }
  // Section 2's fallbacks: normals that agree (a plane), a radius beyond 1024 or below 1/4
  // of the longest edge, a corner farther from the sphere than L/64 or |r|/256.
  if (!(spread > 1e-10) || !(longest > 0)) return out;
  const double r = along / spread;
  if (!(std::fabs(r) <= 1024 * longest) || std::fabs(r) < 0.25 * longest) return out;
  const glm::dvec3 c = p_mean - r * n_mean;
  const double tolerance = std::min(longest / 64, std::fabs(r) / 256);
  for (int i = 0; i < 3; ++i)
    if (!(glm::length(t[i].position - (c + r * t[i].normal)) <= tolerance)) return out;
  out.fitted = true;
  out.center = c;
  out.radius = r;
  out.reach = longest;
  return out;
}

bool curved_point(const CurvedSphere& sphere, const glm::dvec3& chord, glm::dvec3& point, glm::dvec3& normal) {
  if (!sphere.fitted) return false;
  // The ray X = t D from the camera, D = chord / chord.z = (x', y', 1): |t D - c|^2 = r^2,
  // A t^2 - 2 B t + C = 0 with A = |D|^2, B = D.c, C = |c|^2 - r^2.
  const glm::dvec3 d = chord / chord.z;
  const double a = glm::dot(d, d), b = glm::dot(d, sphere.center);
  const double cc = glm::dot(sphere.center, sphere.center) - sphere.radius * sphere.radius;
  const double disc = b * b - a * cc;
  if (disc < 0) return false;  // the ray misses the sphere
  // A convex patch (r > 0) is seen where the ray enters the sphere, a concave one where it
  // leaves it.
  const double t = sphere.radius > 0 ? (b - std::sqrt(disc)) / a : (b + std::sqrt(disc)) / a;
  if (!(std::fabs(t - chord.z) * std::sqrt(a) <= sphere.reach)) return false;
  point = t * d;
  normal = (point - sphere.center) / sphere.radius;
  return true;
}

}  // namespace facet::reference
