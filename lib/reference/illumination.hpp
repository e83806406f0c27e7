// The book's illumination equation in double precision (docs/design.md section 2), shared by
// the two references (reference rasterizer and ray tracer). The fast path has its own.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "facet/scene.hpp"

namespace facet::reference {

struct LightD {
  LightType type;
  double intensity;
  glm::dvec3 vector;  // camera space: position (point) or direction toward light
};

// The scene's lights in camera space (the camera sits at the origin there).
struct CameraSpaceLights {
  double ambient = 0;  // sum of ambient intensities
  std::vector<LightD> lights;  // point and directional only
};

glm::dmat4 world_to_camera(const Camera& camera);
glm::dmat4 instance_to_world(const Instance& instance);
glm::dmat3 normal_to_world(const Instance& instance);  // orientation only
CameraSpaceLights lights_in_camera_space(const Scene& scene);

inline glm::dvec3 to_dvec3(const Vec3& v) { return {v.x, v.y, v.z}; }

// I = I_ambient + sum_i I_i <N, L_i> / (|N| |L_i|)           (when > 0)
//                      + I_i (<R_i, V> / (|R_i| |V|))^s       (when <R_i, V> > 0, s != -1)
// with R_i = 2 N <N, L_i> - L_i for unit N. `n` need not be unit length; `view` = C - P.
// `light_visible(i)` lets the ray tracer drop shadowed lights; nullptr = all visible.
double illuminate(const CameraSpaceLights& lights, const glm::dvec3& point, const glm::dvec3& n,
                  const glm::dvec3& view, double specular,
                  bool (*light_visible)(const void* ctx, const LightD& light, const glm::dvec3& p) = nullptr,
                  const void* ctx = nullptr);

}  // namespace facet::reference
