// facet: scenes borrowed from the caller's arrays (docs/design.md section 4, "Borrowed
// scene views"). A MeshView reads positions, normals, indices and colors where the caller
// keeps them (read-only memory, a mapped file, an interleaved vertex buffer), through byte
// strides, without a copy; a SceneView is a Scene whose models are MeshViews.
//
// The caller keeps every array alive and unchanged during each call that reads it
// (validate(), Renderer::render); facet never writes them and keeps no pointer after the
// call. Elements are read with memcpy, so no alignment is required.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "facet/scene.hpp"
#include "facet/status.hpp"

namespace facet {

enum class IndexType : std::uint8_t { uint32, uint16 };

struct MeshView {
  std::string_view name;  // for messages only
  // Position i is three floats (x, y, z) at positions + i * position_stride bytes.
  const void* positions = nullptr;
  std::size_t position_count = 0;
  std::size_t position_stride = sizeof(Vec3);  // at least 12
  // Normal i: three floats at normals + i * normal_stride; non-zero, any length.
  const void* normals = nullptr;
  std::size_t normal_count = 0;
  std::size_t normal_stride = sizeof(Vec3);  // at least 12
  // Triangle t: three position indices of `index_type` at indices + t * index_stride, and
  // three normal indices at normal_indices + t * normal_index_stride, or, when
  // normal_indices is null, corner k's normal index is its position index.
  IndexType index_type = IndexType::uint32;
  const void* indices = nullptr;
  std::size_t triangle_count = 0;  // below 2^32
  std::size_t index_stride = 3 * sizeof(std::uint32_t);  // at least 3 indices
  const void* normal_indices = nullptr;
  std::size_t normal_index_stride = 3 * sizeof(std::uint32_t);
  // Triangle t's color: the Color8 at colors + t * color_stride; color_stride 0 (or colors
  // null) gives every triangle `color`.
  const Color8* colors = nullptr;
  std::size_t color_stride = 0;
  Color8 color;
  // Bounding sphere in model space (compute_bounds below, or the caller's own, enclosing
  // every position): culls whole instances.
  Vec3 bounds_center;
  float bounds_radius = 0;
};

// A view of `model`'s own vectors (valid while the model is unchanged): positions and
// normals at stride 12, Triangle's position indices, normal indices and colors at stride
// sizeof(Triangle). Renders exactly as the model does.
MeshView view_of(const Model& model);

// As compute_bounds(Model&), with the same bits for the same positions. Reads
// mesh.positions: call it on a mesh whose positions pointer and count are valid.
void compute_bounds(MeshView& mesh);

// Instance::model indexes `meshes`. The spans are read during each call as well.
struct SceneView {
  std::string_view name;
  std::span<const MeshView> meshes;
  std::span<const Instance> instances;
  std::span<const Light> lights;
  Camera camera;
  int width = 600, height = 600;
  Color8 background;
};

// validate(const Scene&)'s checks and messages for the equivalent scene (a mesh is named
// "model i 'name'"), and what only a view can get wrong: a null array with a count above
// 0, a stride smaller than its element, an array whose extent overflows the address
// space, 2^32 or more triangles, e.g. "model 0 'hull': normals: stride 8 is smaller than a
// normal (12 bytes)". Success allocates nothing.
Status validate(const SceneView& scene);

}  // namespace facet
