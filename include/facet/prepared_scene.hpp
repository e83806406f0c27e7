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
#include <vector>

#include "facet/scene.hpp"
#include "facet/status.hpp"

namespace facet {

class PreparedScene {
 public:
  PreparedScene() = default;  // the empty scene: nothing to draw, background only

  // Validates `scene` and takes it (pass std::move(scene) to avoid a copy), computing each
  // model's unit normals. Errors: invalid_scene (validate()'s message, naming the model,
  // triangle, instance or light), out_of_memory. On error `out` is untouched. Cost:
  // O(positions + normals + triangles); the normals' memory again beside the scene's.
  static Status prepare(Scene scene, PreparedScene& out);

  const Scene& scene() const { return scene_; }
  // Model `model`'s normals made unit exactly as the fast renderer makes them per frame
  // for a plain Scene (the same bits), indexed like Model::normals; model < models.size().
  const Vec3* unit_normals(std::size_t model) const { return unit_normals_.data() + first_normal_[model]; }

 private:
  Scene scene_;
  std::vector<Vec3> unit_normals_;         // every model's, back to back
  std::vector<std::size_t> first_normal_;  // per model: its first entry in unit_normals_
};

}  // namespace facet
