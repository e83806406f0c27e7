#include "raytrace/ray_scene.hpp"

namespace facet::raytrace_detail {
namespace {

glm::dvec3 to_color(const Color8& c) { return {c.r, c.g, c.b}; }

glm::dvec3 transform_point(const glm::dmat4& m, const Vec3& p) {
  return glm::dvec3(m * glm::dvec4(reference::to_dvec3(p), 1.0));
}

// A sphere model carries one color (the generator gives every triangle the same one).
glm::dvec3 sphere_color(const Model& model) {
  return model.triangles.empty() ? glm::dvec3(255.0) : to_color(model.triangles.front().color);
}

RayMesh build_mesh(const Model& model, const Instance& in, std::uint32_t index,
                   const glm::dmat4& world_to_camera) {
  const glm::dmat4 to_camera = world_to_camera * reference::instance_to_world(in);
  // Normals follow the orientations only (uniform scale keeps them valid, docs/design.md section 1).
  const glm::dmat3 normal_to_camera = glm::dmat3(world_to_camera) * reference::normal_to_world(in);
  RayMesh mesh;
  mesh.bounds_center = transform_point(to_camera, model.bounds_center);
  mesh.bounds_radius = double(model.bounds_radius) * in.scale;
  mesh.instance = index;
  mesh.specular = in.specular;
  mesh.reflective = in.reflective;
  mesh.triangles.reserve(model.triangles.size());
  for (const Triangle& t : model.triangles) {
    RayTriangle rt;
    const glm::dvec3 v0 = transform_point(to_camera, model.positions[t.position[0]]);
    const glm::dvec3 v1 = transform_point(to_camera, model.positions[t.position[1]]);
    const glm::dvec3 v2 = transform_point(to_camera, model.positions[t.position[2]]);
    rt.v0 = v0;
    rt.edge1 = v1 - v0;
    rt.edge2 = v2 - v0;
    if (glm::cross(rt.edge1, rt.edge2) == glm::dvec3(0.0)) continue;  // e.g. sphere poles
    for (int c = 0; c < 3; ++c)
      rt.normal[c] = normal_to_camera * reference::to_dvec3(model.normals[t.normal[c]]);
    rt.color = to_color(t.color);
    mesh.triangles.push_back(rt);
  }
  return mesh;
}

}  // namespace

RayScene build_ray_scene(const Scene& scene) {
  RayScene out;
  const glm::dmat4 w2c = reference::world_to_camera(scene.camera);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& in = scene.instances[i];
    const Model& model = scene.models[in.model];
    const auto index = std::uint32_t(i);
    if (in.analytic_sphere) {
      out.spheres.push_back({transform_point(w2c, in.position), double(in.scale), index,
                             {sphere_color(model), in.specular, in.reflective}});
    } else {
      RayMesh mesh = build_mesh(model, in, index, w2c);
      if (!mesh.triangles.empty()) out.meshes.push_back(std::move(mesh));
    }
  }
  out.lights = reference::lights_in_camera_space(scene);
  out.background = to_color(scene.background);
  return out;
}

}  // namespace facet::raytrace_detail
