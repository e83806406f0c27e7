#include "raytrace/trace.hpp"

#include <limits>

namespace facet::raytrace_detail {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The book's shadow check (chapter 4): a ray from P toward the light, t in [eps, 1] for a
// point light (L = position - P reaches it at t = 1), [eps, inf) for a directional one.
bool light_visible(const void* ctx, const reference::LightD& light, const glm::dvec3& p) {
  const RayScene& scene = *static_cast<const RayScene*>(ctx);
  if (light.type == LightType::point)
    return !any_hit(scene, {p, light.vector - p, kSecondaryTMin, 1.0});
  return !any_hit(scene, {p, light.vector, kSecondaryTMin, kInfinity});
}

// ReflectRay(R, N) = 2 N <N, R> - R for unit N.
glm::dvec3 reflect(const glm::dvec3& r, const glm::dvec3& unit_n) {
  return 2.0 * unit_n * glm::dot(unit_n, r) - r;
}

}  // namespace

glm::dvec3 trace_ray(const RayScene& scene, const TraceSettings& settings, const Ray& ray, Sides sides,
                     int depth) {
  return shade_hit(scene, settings, ray, closest_hit(scene, ray, sides), depth);
}

glm::dvec3 shade_hit(const RayScene& scene, const TraceSettings& settings, const Ray& ray,
                     const std::optional<Hit>& hit, int depth) {
  if (!hit) return scene.background;
  const glm::dvec3 point = ray.origin + hit->t * ray.direction;
  const glm::dvec3 n = glm::normalize(hit->normal);
  const glm::dvec3 view = -ray.direction;  // toward the ray's origin, as the book's V = -D
  const double intensity =
      reference::illuminate(scene.lights, point, n, view, hit->specular,
                            settings.shadows ? &light_visible : nullptr, &scene);
  const glm::dvec3 local = hit->color * intensity;
  const double r = hit->reflective;
  if (depth <= 0 || r <= 0) return local;
  const Ray bounce{point, reflect(view, n), kSecondaryTMin, kInfinity};
  const glm::dvec3 reflected = trace_ray(scene, settings, bounce, Sides::both, depth - 1);
  return local * (1.0 - r) + reflected * r;
}

}  // namespace facet::raytrace_detail
