// The ray tracer's view of a Scene: everything moved to camera space once, in double, so
// that every ray starts from the camera at the origin (docs/design.md section 1).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "facet/scene.hpp"
#include "reference/illumination.hpp"

namespace facet::raytrace_detail {

struct Material {
  glm::dvec3 color;   // 0..255 per channel
  double specular;    // exponent, or kMatte
  double reflective;  // 0..1, book chapter 4
};

// A true sphere: an instance with analytic_sphere set.
struct RaySphere {
  glm::dvec3 center;
  double radius;
  std::uint32_t instance;
  Material material;
};

// A mesh triangle in camera space, kept as v0 and the two edges for Moller-Trumbore.
struct RayTriangle {
  glm::dvec3 v0, edge1, edge2;  // edge1 = v1 - v0, edge2 = v2 - v0
  glm::dvec3 normal[3];          // corner normals, camera space (not normalized)
  glm::dvec3 color;
};

// A mesh instance: its triangles, behind a bounding sphere tested first.
struct RayMesh {
  glm::dvec3 bounds_center;
  double bounds_radius;
  std::uint32_t instance;
  double specular, reflective;
  std::vector<RayTriangle> triangles;  // zero-area triangles are dropped
};

struct RayScene {
  std::vector<RaySphere> spheres;
  std::vector<RayMesh> meshes;
  reference::CameraSpaceLights lights;
  glm::dvec3 background;
};

// Builds the camera-space scene. `scene` must have passed validate().
// Cost: O(triangles of the mesh instances).
RayScene build_ray_scene(const Scene& scene);

}  // namespace facet::raytrace_detail
