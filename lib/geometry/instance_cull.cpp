#include "geometry/instance_cull.hpp"

#include <cstdint>

namespace facet::pipeline {

std::optional<InstanceGeometry> visible_instance(const SceneParts& scene, std::size_t index, int width, int height,
                                                 const Vec3* unit_normals, bool frustum_cull,
                                                 const TriangleCluster* clusters,
                                                 const PreparedScene::ClusterSummary& summary, bool cluster_cull) {
  const Instance& inst = scene.instances[index];
  const MeshView mesh = scene.mesh(inst.model);
  const InstanceTransform xf = instance_to_camera(*scene.camera, inst);
  float center[3];
  const Vec3& bc = mesh.bounds_center;
  for (int r = 0; r < 3; ++r) center[r] = xf.m[r][0] * bc.x + xf.m[r][1] * bc.y + xf.m[r][2] * bc.z + xf.t[r];
  if (mesh.triangle_count == 0 ||
      (frustum_cull && sphere_outside_frustum(center, mesh.bounds_radius * inst.scale, width, height)))
    return std::nullopt;
  // The ball only decides which tests to try (a wrong one costs time, not pixels); the
  // extent bounds every corner (the clusters' own balls, not the model's bounds).
  const InstanceBall ball{{center[0], center[1], center[2]},
                          double(mesh.bounds_radius) * inst.scale * 1.001,
                          double(summary.extent),
                          double(summary.best_half_height)};
  return InstanceGeometry{mesh,
                          triangle_array(mesh),
                          unit_normals ? static_cast<const void*>(unit_normals) : mesh.normals,
                          unit_normals ? sizeof(Vec3) : mesh.normal_stride,
                          unit_normals != nullptr,
                          xf,
                          std::uint32_t(index + 1),
                          inst.specular,
                          simd::specular_cut(inst.specular),
                          cluster_cull_for(xf, clusters, ball, cluster_cull, width, height)};
}

}  // namespace facet::pipeline
