// A validated scene with its unit normals, made once (include/facet/prepared_scene.hpp).
#include "facet/prepared_scene.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#include "base/unit_normal.hpp"
#include "scene/triangle_clusters.hpp"

namespace facet {

Status PreparedScene::prepare(Scene scene, PreparedScene& out) {
  if (Status st = validate(scene); !st.ok()) return st;
#if defined(__cpp_exceptions)
  try {
#endif
    std::size_t total = 0, clusters = 0;
    for (const Model& m : scene.models) {
      total += m.normals.size();
      clusters += (m.triangles.size() + kClusterTriangles - 1) / kClusterTriangles;
    }
    PreparedScene fresh;
    fresh.unit_normals_.reserve(total);
    fresh.first_normal_.reserve(scene.models.size());
    fresh.clusters_.reserve(clusters);
    fresh.first_cluster_.reserve(scene.models.size());
    fresh.cluster_summaries_.reserve(scene.models.size());
    for (const Model& m : scene.models) {
      fresh.first_cluster_.push_back(fresh.clusters_.size());
      append_triangle_clusters(m, fresh.clusters_);
      ClusterSummary sum{0, 0};
      for (std::size_t c = fresh.first_cluster_.back(); c < fresh.clusters_.size(); ++c) {
        const TriangleCluster& k = fresh.clusters_[c];
        if (k.spread < INFINITY) sum.best_half_height = std::max(sum.best_half_height, k.min_half_height);
        const double d = std::sqrt(double(k.center[0]) * k.center[0] + double(k.center[1]) * k.center[1] +
                                   double(k.center[2]) * k.center[2]) + k.radius;
        sum.extent = std::max(sum.extent, std::nextafter(float(d * (1 + 1e-6)), INFINITY));
      }
      fresh.cluster_summaries_.push_back(sum);
      fresh.first_normal_.push_back(fresh.unit_normals_.size());
      for (Vec3 n : m.normals) {
        pipeline::make_unit(n.x, n.y, n.z);
        fresh.unit_normals_.push_back(n);
      }
    }
    fresh.scene_ = std::move(scene);
    out = std::move(fresh);
#if defined(__cpp_exceptions)
  } catch (const std::bad_alloc&) {
    return Status::error(StatusCode::out_of_memory, "out of memory preparing the scene");
  }
#endif
  return Status::success();
}

}  // namespace facet
