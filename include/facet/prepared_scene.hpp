// facet: a scene checked once and kept with its per-scene caches, for the fast renderer.
//
// Renderer::render takes a Scene, a SceneView (facet/scene_view.hpp) or a PreparedScene.
// A plain Scene or a view is validated on every call (validate(), O(positions + normals +
// triangles)) and its normals are made unit per frame; there is no prepared view, since
// facet cannot keep memory it does not own from changing after the check. A PreparedScene is validated once, when it is made, and owns its scene, read-only
// from then on, so nothing can change it behind the check: render() trusts it, and reads
// the unit normals computed once here (docs/design.md section 11).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "facet/scene.hpp"
#include "facet/status.hpp"

namespace facet {

// Bounds of a run of kClusterTriangles consecutive triangles of a model (the last run may
// be shorter), made once by PreparedScene::prepare. The fast renderer skips a run whose
// every triangle faces away from the camera, or lies outside the view, by a margin no
// rounding or snapping can undo, without transforming or testing its triangles
// (SkipSettings::cluster_cull, docs/design.md section 4, "Clusters skipped whole"). Model
// space throughout.
inline constexpr std::size_t kClusterTriangles = 32;
struct TriangleCluster {
  float center[3], radius;  // a ball holding every corner of the run
  // A unit vector and max |n_i - axis| over the unit normals n_i (the direction of
  // cross(p1 - p0, p2 - p0)) of the run's triangles; infinity: the run is never skipped
  // (a triangle with three distinct but collinear corners, or none with area).
  float axis[3], spread;
  // Over the run's triangles with area (one with two equal corners has none, and a
  // renderer that snaps corners to its grid gives it none either): the smallest of
  // area / longest edge (half the height onto that edge), and the smallest longest edge.
  float min_half_height, min_longest_edge;
  // The run's smallest and largest corner position index, and 1 when every corner's normal
  // index equals its position index (meshes like the sphere), else 0: the renderer
  // transforms positions [position_lo, position_hi] a block at a time without reading
  // the run's triangles first.
  std::uint32_t position_lo, position_hi, paired;
};

class PreparedScene {
 public:
  PreparedScene() = default;  // the empty scene: nothing to draw, background only

  // Validates `scene` and takes it (pass std::move(scene) to avoid a copy), computing each
  // model's unit normals and triangle clusters. Errors: invalid_scene (validate()'s message, naming the model,
  // triangle, instance or light), out_of_memory. On error `out` is untouched. Cost:
  // O(positions + normals + triangles); the normals' memory again beside the scene's, and
  // 52 bytes per 32 triangles.
  static Status prepare(Scene scene, PreparedScene& out);

  const Scene& scene() const { return scene_; }
  // Model `model`'s normals made unit exactly as the fast renderer makes them per frame
  // for a plain Scene (the same bits), indexed like Model::normals; model < models.size().
  const Vec3* unit_normals(std::size_t model) const { return unit_normals_.data() + first_normal_[model]; }
  // Model `model`'s clusters: cluster c holds triangles [c, c + 1) * kClusterTriangles.
  const TriangleCluster* clusters(std::size_t model) const { return clusters_.data() + first_cluster_[model]; }
  // Over model `model`'s clusters: the largest min_half_height of those with a finite
  // spread (0: none; a frame in which even it is too small for the margin tests none of
  // them), and the largest |center| + radius (every corner's distance from the origin).
  struct ClusterSummary {
    float best_half_height, extent;
  };
  const ClusterSummary& cluster_summary(std::size_t model) const { return cluster_summaries_[model]; }

 private:
  Scene scene_;
  std::vector<Vec3> unit_normals_;         // every model's, back to back
  std::vector<std::size_t> first_normal_;  // per model: its first entry in unit_normals_
  std::vector<TriangleCluster> clusters_;   // every model's, back to back
  std::vector<std::size_t> first_cluster_;  // per model: its first entry in clusters_
  std::vector<ClusterSummary> cluster_summaries_;  // per model
};

}  // namespace facet
