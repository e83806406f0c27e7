// Borrowed scene views: a Model as a MeshView, and bounds through the strides.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "base/scene_parts.hpp"
#include "facet/scene_view.hpp"

namespace facet {

MeshView view_of(const Model& model) {
  MeshView v;
  v.name = model.name;
  v.positions = model.positions.data();
  v.position_count = model.positions.size();
  v.position_stride = sizeof(Vec3);
  v.normals = model.normals.data();
  v.normal_count = model.normals.size();
  v.normal_stride = sizeof(Vec3);
  v.index_type = IndexType::uint32;
  const auto* tris = reinterpret_cast<const unsigned char*>(model.triangles.data());
  v.indices = tris;
  v.triangle_count = model.triangles.size();
  v.index_stride = sizeof(Triangle);
  v.normal_indices = tris ? tris + offsetof(Triangle, normal) : nullptr;
  v.normal_index_stride = sizeof(Triangle);
  v.colors = tris ? reinterpret_cast<const Color8*>(tris + offsetof(Triangle, color)) : nullptr;
  v.color_stride = sizeof(Triangle);
  v.bounds_center = model.bounds_center;
  v.bounds_radius = model.bounds_radius;
  return v;
}

void compute_bounds(MeshView& mesh) {
  // Center of the axis-aligned box, radius to the farthest vertex: not minimal, but
  // tight for the book's models (exact for the sphere and the cube).
  if (mesh.position_count == 0 || mesh.positions == nullptr) {
    mesh.bounds_center = {};
    mesh.bounds_radius = 0;
    return;
  }
  const auto at = [&](std::size_t i) {
    float p[3];
    pipeline::load_vec3(mesh.positions, mesh.position_stride, i, p);
    return Vec3{p[0], p[1], p[2]};
  };
  Vec3 lo = at(0), hi = lo;
  for (std::size_t i = 0; i < mesh.position_count; ++i) {
    const Vec3 p = at(i);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 c = {0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y), 0.5f * (lo.z + hi.z)};
  double r2 = 0;
  for (std::size_t i = 0; i < mesh.position_count; ++i) {
    const Vec3 p = at(i);
    const double dx = p.x - c.x, dy = p.y - c.y, dz = p.z - c.z;
    r2 = std::max(r2, dx * dx + dy * dy + dz * dz);
  }
  mesh.bounds_center = c;
  // Round up so that float round-off never puts a vertex outside the sphere.
  mesh.bounds_radius = std::nextafter(float(std::sqrt(r2)), INFINITY);
}

void compute_bounds(Model& model) {
  MeshView view = view_of(model);
  compute_bounds(view);
  model.bounds_center = view.bounds_center;
  model.bounds_radius = view.bounds_radius;
}

}  // namespace facet
