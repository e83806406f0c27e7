// Camera-space set-up for one frame, in float (the fast path's own, independent of the
// references' double-precision transforms): instance-to-camera transforms, lights in
// camera space, and the view frustum for culling whole instances.
#pragma once

#include <span>

#include "facet/scene.hpp"
#include "shading/light_set.hpp"

namespace facet::pipeline {

// p_cam = m * p_model + t;  n_cam = n * n_model (orientation only: uniform scale).
struct InstanceTransform {
  float m[3][3], t[3], n[3][3];
};

// world to camera is transpose(O) * translate(-C); instance to world is
// translate(position) * orientation * scale (docs/design.md section 1).
InstanceTransform instance_to_camera(const Camera& camera, const Instance& instance);

// Sums ambient lights; point positions and directions move to camera space. Lights
// beyond LightSet::kMax of one kind are counted in `overflow` and left out.
simd::LightSet light_set_in_camera_space(std::span<const Light> lights, const Camera& camera);
inline simd::LightSet light_set_in_camera_space(const Scene& scene) {
  return light_set_in_camera_space(scene.lights, scene.camera);
}

// True when the sphere (camera space) lies entirely outside the frustum bounded by the
// near plane z = 1 and the four planes through the viewport's edges (x = +-W/(2H) z,
// y = +-z/2).
bool sphere_outside_frustum(const float center[3], float radius, int width, int height);

}  // namespace facet::pipeline
