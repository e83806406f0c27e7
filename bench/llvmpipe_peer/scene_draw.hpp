// A facet::Scene as GL objects: one vertex buffer per model, uploaded once, and one draw
// per instance with its instance-to-camera transform (docs/design.md section 1) as uniforms.
#pragma once

#include <vector>

#include "facet/scene.hpp"
#include "facet/shading.hpp"
#include "facet/status.hpp"

namespace facet::peer {

class SceneDraw {
 public:
  // Builds the program for `mode` and the scene's lights (build_program), uploads the
  // scene's models and sets the per-frame uniforms (the lights moved to camera space). Flat models are unrolled to
  // three vertices per triangle, each carrying the triangle's centroid and mean normal; Gouraud and Phong share one
  // vertex per distinct (position, normal, color) corner,
  // and are also uploaded unrolled (set_indexed). The scene must have passed facet::validate. Errors:
  // capacity_exceeded for more than 16 point or 16 directional lights (as facet's fast path); build_program's errors.
  Status upload(const Scene& scene, Shading mode, int width, int height);

  // One frame: glClear, one draw per instance, glFinish.
  void draw_frame() const;

  // Gouraud and Phong models are uploaded twice: indexed (one vertex per distinct corner,
  // glDrawElements) and unrolled (three vertices per triangle, glDrawArrays). Which one
  // llvmpipe draws faster depends on the mesh: on `spheres` 600x600 Gouraud, unrolled
  // took 15 ms against 36 indexed at divs 150, and 208 against 97 at divs 700, so the
  // peer times both and keeps the faster (main.cpp, --draw). Flat is always unrolled.
  void set_indexed(bool indexed) { indexed_ = indexed; }
  bool can_index() const { return !models_.empty() && models_.front().indexed_vao != 0; }

 private:
  struct ModelBuffers {
    unsigned indexed_vao = 0, arrays_vao = 0;  // indexed_vao 0: flat, unrolled only
    int indexed_count = 0, arrays_count = 0;   // indices, vertices to draw
  };
  struct InstanceDraw {
    int model = 0;
    float position_matrix[9], normal_matrix[9], translation[3];
    float specular = 0, alpha = 0;
  };
  std::vector<ModelBuffers> models_;
  std::vector<InstanceDraw> instances_;
  unsigned program_ = 0;
  bool indexed_ = false;
  float background_[3] = {};
  int u_position_matrix_ = -1, u_normal_matrix_ = -1, u_translation_ = -1, u_specular_ = -1, u_alpha_ = -1;
};

}  // namespace facet::peer
