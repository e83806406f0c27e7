// Ray intersection: ray-sphere (the book's quadratic, chapter 2), ray-triangle
// (Moller-Trumbore) and the closest hit over the whole RayScene, all in double.
// A ray is P = origin + t * direction with t in [t_min, t_max].
#pragma once

#include <glm/glm.hpp>
#include <optional>

#include "raytrace/ray_scene.hpp"

namespace facet::raytrace_detail {

struct Ray {
  glm::dvec3 origin, direction;  // direction need not be unit length
  double t_min, t_max;
};

// Which surfaces a ray can hit. Camera and reflection rays see front faces only, like the
// rasterizers, which cull back faces (a sphere's inside, a triangle facing away); shadow
// rays are blocked by either side.
enum class Sides { front, both };

// The two roots of <O + tD - C, O + tD - C> = r^2, smaller first; nullopt on a miss.
struct SphereRoots {
  double t_near, t_far;
};
std::optional<SphereRoots> intersect_sphere(const Ray& ray, const glm::dvec3& center, double radius);

// Moller-Trumbore: t and the barycentric weights (u of v1, v of v2) of the hit, nullopt
// on a miss or outside [t_min, t_max]. `front` is true when the ray meets the side that
// cross(edge1, edge2) points to.
struct TriangleHit {
  double t, u, v;
  bool front;
};
std::optional<TriangleHit> intersect_triangle(const Ray& ray, const RayTriangle& tri);

struct Hit {
  double t;
  std::uint32_t instance;
  glm::dvec3 normal;  // not normalized
  glm::dvec3 color;
  double specular, reflective;
};

// The closest hit with t in [t_min, t_max]. Cost: O(spheres + triangles of the meshes
// whose bounding sphere the ray meets).
std::optional<Hit> closest_hit(const RayScene& scene, const Ray& ray, Sides sides);

// Whether anything lies on the ray within [t_min, t_max] (shadow rays: both sides).
bool any_hit(const RayScene& scene, const Ray& ray);

}  // namespace facet::raytrace_detail
