#include "raytrace/intersect.hpp"

#include <cmath>

namespace facet::raytrace_detail {

std::optional<SphereRoots> intersect_sphere(const Ray& ray, const glm::dvec3& center, double radius) {
  // a t^2 + b t + c = 0 with a = <D, D>, b = 2 <CO, D>, c = <CO, CO> - r^2 (book, chapter 2).
  const glm::dvec3 co = ray.origin - center;
  const double a = glm::dot(ray.direction, ray.direction);
  const double b = 2.0 * glm::dot(co, ray.direction);
  const double c = glm::dot(co, co) - radius * radius;
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0) return std::nullopt;
  const double root = std::sqrt(discriminant);
  return SphereRoots{(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)};
}

std::optional<TriangleHit> intersect_triangle(const Ray& ray, const RayTriangle& tri) {
  // Solve origin + t D = v0 + u e1 + v e2 by Cramer's rule. det = <e1, D x e2>
  // = -<D, e1 x e2>, so det > 0 means the ray meets the front face.
  const glm::dvec3 p = glm::cross(ray.direction, tri.edge2);
  const double det = glm::dot(tri.edge1, p);
  if (det == 0) return std::nullopt;  // ray parallel to the plane
  const double inv_det = 1.0 / det;
  const glm::dvec3 s = ray.origin - tri.v0;
  const double u = glm::dot(s, p) * inv_det;
  if (u < 0 || u > 1) return std::nullopt;
  const glm::dvec3 q = glm::cross(s, tri.edge1);
  const double v = glm::dot(ray.direction, q) * inv_det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = glm::dot(tri.edge2, q) * inv_det;
  if (t < ray.t_min || t > ray.t_max) return std::nullopt;
  return TriangleHit{t, u, v, det > 0};
}

namespace {

// Whether the ray's line passes within `radius` of `center` at some t in range: a
// conservative test, so a miss here is a miss of every triangle inside.
bool meets_bounds(const Ray& ray, const glm::dvec3& center, double radius) {
  const auto roots = intersect_sphere(ray, center, radius);
  return roots && roots->t_far >= ray.t_min && roots->t_near <= ray.t_max;
}

}  // namespace

std::optional<Hit> closest_hit(const RayScene& scene, const Ray& ray, Sides sides) {
  std::optional<Hit> best;
  double best_t = ray.t_max;
  for (const RaySphere& s : scene.spheres) {
    const auto roots = intersect_sphere(ray, s.center, s.radius);
    if (!roots) continue;
    // From outside, t_near is where the ray enters (the front face); t_far is the inside.
    double t = roots->t_near;
    if (t < ray.t_min) {
      if (sides == Sides::front) continue;
      t = roots->t_far;
    }
    if (t < ray.t_min || t > best_t) continue;
    best_t = t;
    const glm::dvec3 point = ray.origin + t * ray.direction;
    best = Hit{t, s.instance, point - s.center, s.material.color, s.material.specular,
               s.material.reflective};
  }
  for (const RayMesh& m : scene.meshes) {
    if (!meets_bounds({ray.origin, ray.direction, ray.t_min, best_t}, m.bounds_center, m.bounds_radius))
      continue;
    for (const RayTriangle& tri : m.triangles) {
      const auto h = intersect_triangle({ray.origin, ray.direction, ray.t_min, best_t}, tri);
      if (!h || (sides == Sides::front && !h->front)) continue;
      best_t = h->t;
      // Normal interpolated from the corners with the barycentric weights.
      const glm::dvec3 n = (1.0 - h->u - h->v) * tri.normal[0] + h->u * tri.normal[1] + h->v * tri.normal[2];
      best = Hit{h->t, m.instance, n, tri.color, m.specular, m.reflective};
    }
  }
  return best;
}

bool any_hit(const RayScene& scene, const Ray& ray) {
  for (const RaySphere& s : scene.spheres) {
    const auto roots = intersect_sphere(ray, s.center, s.radius);
    if (!roots) continue;
    if ((roots->t_near >= ray.t_min && roots->t_near <= ray.t_max) ||
        (roots->t_far >= ray.t_min && roots->t_far <= ray.t_max))
      return true;
  }
  for (const RayMesh& m : scene.meshes) {
    if (!meets_bounds(ray, m.bounds_center, m.bounds_radius)) continue;
    for (const RayTriangle& tri : m.triangles)
      if (intersect_triangle(ray, tri)) return true;
  }
  return false;
}

}  // namespace facet::raytrace_detail
