#include "reference/illumination.hpp"

#include <cmath>

namespace facet::reference {

glm::dmat4 world_to_camera(const Camera& camera) {
  glm::dmat4 rot(1.0);  // transpose(O): column j of the result is row... element (i,j) = O(j,i)
  for (int i = 0; i < 3; ++i) {
    const Vec3& r = camera.orientation.row[i];
    // O(i, 0..2) = r; transpose(O)(j, i) = r[j]; glm is column-major: m[col][row].
    rot[i][0] = r.x;
    rot[i][1] = r.y;
    rot[i][2] = r.z;
  }
  glm::dmat4 translate(1.0);
  translate[3] = glm::dvec4(-camera.position.x, -camera.position.y, -camera.position.z, 1.0);
  return rot * translate;
}

glm::dmat3 normal_to_world(const Instance& in) {
  glm::dmat3 m(1.0);
  for (int i = 0; i < 3; ++i) {  // m(i, j) = orientation.row[i][j]; glm m[col][row]
    const Vec3& r = in.orientation.row[i];
    m[0][i] = r.x;
    m[1][i] = r.y;
    m[2][i] = r.z;
  }
  return m;
}

glm::dmat4 instance_to_world(const Instance& in) {
  const glm::dmat3 o = normal_to_world(in) * double(in.scale);
  glm::dmat4 m(o);
  m[3] = glm::dvec4(in.position.x, in.position.y, in.position.z, 1.0);
  return m;
}

CameraSpaceLights lights_in_camera_space(const Scene& scene) {
  CameraSpaceLights out;
  const glm::dmat4 w2c = world_to_camera(scene.camera);
  for (const Light& l : scene.lights) {
    switch (l.type) {
      case LightType::ambient: out.ambient += l.intensity; break;
      case LightType::point:
        out.lights.push_back({l.type, l.intensity, glm::dvec3(w2c * glm::dvec4(to_dvec3(l.vector), 1.0))});
        break;
      case LightType::directional:
        out.lights.push_back({l.type, l.intensity, glm::dvec3(w2c * glm::dvec4(to_dvec3(l.vector), 0.0))});
        break;
    }
  }
  return out;
}

double illuminate(const CameraSpaceLights& lights, const glm::dvec3& point, const glm::dvec3& n_in,
                  const glm::dvec3& view, double specular,
                  bool (*light_visible)(const void*, const LightD&, const glm::dvec3&), const void* ctx) {
  double intensity = lights.ambient;
  const glm::dvec3 n = glm::normalize(n_in);
  const double view_len = glm::length(view);
  for (const LightD& light : lights.lights) {
    const glm::dvec3 l = light.type == LightType::point ? light.vector - point : light.vector;
    if (light_visible && !light_visible(ctx, light, point)) continue;
    const double n_dot_l = glm::dot(n, l);
    const double l_len = glm::length(l);
    if (n_dot_l > 0) intensity += light.intensity * n_dot_l / l_len;
    if (specular != kMatte) {
      const glm::dvec3 r = 2.0 * n * n_dot_l - l;
      const double r_dot_v = glm::dot(r, view);
      if (r_dot_v > 0) intensity += light.intensity * std::pow(r_dot_v / (glm::length(r) * view_len), specular);
    }
  }
  return intensity;
}

}  // namespace facet::reference
