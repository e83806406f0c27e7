// A scene as the pipeline and validation read it: an owning Scene or a borrowed SceneView
// behind one accessor, so that both take the same code to the same bits (docs/design.md
// section 4, "Borrowed scene views"). A Model is read through view_of(model), a MeshView
// over its own vectors; mesh(i) builds it on the fly, so a Scene needs no array of views.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "facet/scene.hpp"
#include "facet/scene_view.hpp"

namespace facet::pipeline {

struct SceneParts {
  std::span<const Model> models;      // a Scene's, or empty
  std::span<const MeshView> meshes;   // a SceneView's, or empty
  bool borrowed = false;              // meshes, not models
  std::span<const Instance> instances;
  std::span<const Light> lights;
  const Camera* camera = nullptr;
  int width = 0, height = 0;
  Color8 background;

  std::size_t mesh_count() const { return borrowed ? meshes.size() : models.size(); }
  MeshView mesh(std::size_t i) const { return borrowed ? meshes[i] : view_of(models[i]); }
};

inline SceneParts parts_of(const Scene& s) {
  return SceneParts{s.models, {}, false, s.instances, s.lights, &s.camera, s.width, s.height, s.background};
}
inline SceneParts parts_of(const SceneView& s) {
  return SceneParts{{}, s.meshes, true, s.instances, s.lights, &s.camera, s.width, s.height, s.background};
}

// Element i of a strided array of three floats (positions, normals). memcpy: the caller's
// array need not be aligned, and the bytes are read as the floats they hold.
[[gnu::always_inline]] inline void load_vec3(const void* base, std::size_t stride, std::size_t i, float out[3]) {
  std::memcpy(out, static_cast<const unsigned char*>(base) + i * stride, 3 * sizeof(float));
}

// The three indices of triangle t in a strided index array of `type`.
[[gnu::always_inline]] inline void load_indices(const void* base, std::size_t stride, IndexType type, std::size_t t,
                                                std::uint32_t out[3]) {
  const unsigned char* p = static_cast<const unsigned char*>(base) + t * stride;
  if (type == IndexType::uint16) {
    std::uint16_t v[3];
    std::memcpy(v, p, sizeof v);
    out[0] = v[0], out[1] = v[1], out[2] = v[2];
  } else {
    std::memcpy(out, p, 3 * sizeof(std::uint32_t));
  }
}

// Triangle t of `mesh` as a Triangle (position and normal indices, color).
inline Triangle load_triangle(const MeshView& mesh, std::size_t t) {
  Triangle tri;
  load_indices(mesh.indices, mesh.index_stride, mesh.index_type, t, tri.position);
  if (mesh.normal_indices)
    load_indices(mesh.normal_indices, mesh.normal_index_stride, mesh.index_type, t, tri.normal);
  else
    std::memcpy(tri.normal, tri.position, sizeof tri.normal);
  if (mesh.colors && mesh.color_stride)
    std::memcpy(&tri.color, reinterpret_cast<const unsigned char*>(mesh.colors) + t * mesh.color_stride, sizeof(Color8));
  else
    tri.color = mesh.color;
  return tri;
}

// The mesh's triangles as a Triangle array when they are one (a Model's own, or a caller's
// array laid out as Triangle is): the geometry stage then reads them in place instead of
// a chunk at a time through load_triangle. Otherwise nullptr.
inline const Triangle* triangle_array(const MeshView& mesh) {
  const auto* base = static_cast<const unsigned char*>(mesh.indices);
  if (mesh.index_type != IndexType::uint32 || mesh.index_stride != sizeof(Triangle) || base == nullptr ||
      reinterpret_cast<std::uintptr_t>(base) % alignof(Triangle) != 0)
    return nullptr;
  if (mesh.normal_indices != base + offsetof(Triangle, normal) || mesh.normal_index_stride != sizeof(Triangle))
    return nullptr;
  if (reinterpret_cast<const unsigned char*>(mesh.colors) != base + offsetof(Triangle, color) ||
      mesh.color_stride != sizeof(Triangle))
    return nullptr;
  return reinterpret_cast<const Triangle*>(base);
}

}  // namespace facet::pipeline
