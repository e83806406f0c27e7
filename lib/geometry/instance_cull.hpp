// The first step of the geometry stage, per instance: its transform to camera space, and
// the whole-instance cull (no triangles, or the bounding sphere outside the frustum).
#pragma once

#include <cstddef>
#include <optional>

#include "base/scene_parts.hpp"
#include "facet/scene.hpp"
#include "geometry/geometry_stage.hpp"

namespace facet::pipeline {

// Instance `index` of `scene` as setup_triangles takes it, or nullopt when it is culled
// whole for a width x height view. `unit_normals`: its model's normals already made unit
// (a prepared scene's), or nullptr to read the model's own and make them unit per use.
// `frustum_cull` false (SkipSettings::instance_cull off) culls only instances with no
// triangles: the others' triangles are then culled one by one, to the same pixels.
// `clusters`: its model's (a prepared scene's, facet::TriangleCluster), or nullptr, and
// their summary; `cluster_cull`: skip those the cull would drop whole
// (SkipSettings::cluster_cull, not in curved frames).
std::optional<InstanceGeometry> visible_instance(const SceneParts& scene, std::size_t index, int width, int height,
                                                 const Vec3* unit_normals = nullptr, bool frustum_cull = true,
                                                 const TriangleCluster* clusters = nullptr,
                                                 const PreparedScene::ClusterSummary& summary = {0, 0},
                                                 bool cluster_cull = false);
inline std::optional<InstanceGeometry> visible_instance(const Scene& scene, std::size_t index, int width, int height,
                                                        const Vec3* unit_normals = nullptr, bool frustum_cull = true) {
  return visible_instance(parts_of(scene), index, width, height, unit_normals, frustum_cull);
}

}  // namespace facet::pipeline
