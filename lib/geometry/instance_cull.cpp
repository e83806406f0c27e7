#include "geometry/instance_cull.hpp"

#include <cstdint>

namespace facet::pipeline {

std::optional<InstanceGeometry> visible_instance(const Scene& scene, std::size_t index, int width, int height,
                                                 const Vec3* unit_normals, bool frustum_cull) {
  const Instance& inst = scene.instances[index];
  const Model& model = scene.models[inst.model];
  const InstanceTransform xf = instance_to_camera(scene.camera, inst);
  float center[3];
  const Vec3& bc = model.bounds_center;
  for (int r = 0; r < 3; ++r) center[r] = xf.m[r][0] * bc.x + xf.m[r][1] * bc.y + xf.m[r][2] * bc.z + xf.t[r];
  if (model.triangles.empty() || (frustum_cull && sphere_outside_frustum(center, model.bounds_radius * inst.scale, width, height)))
    return std::nullopt;
  return InstanceGeometry{&model,
                          unit_normals ? unit_normals : model.normals.data(),
                          unit_normals != nullptr,
                          xf,
                          std::uint32_t(index + 1),
                          inst.specular,
                          simd::specular_cut(inst.specular)};
}

}  // namespace facet::pipeline
