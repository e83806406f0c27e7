#include "geometry/camera_space.hpp"

#include <cmath>

namespace facet::pipeline {

namespace {
float row(const Mat3& m, int i, int j) {
  const Vec3& r = m.row[i];
  return j == 0 ? r.x : j == 1 ? r.y : r.z;
}
// transpose(O) * v
void to_camera(const Camera& c, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i)
    out[i] = row(c.orientation, 0, i) * v[0] + row(c.orientation, 1, i) * v[1] + row(c.orientation, 2, i) * v[2];
}
}  // namespace

InstanceTransform instance_to_camera(const Camera& camera, const Instance& in) {
  InstanceTransform out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // (O_c^T O_i)(i, j) = sum_k O_c(k, i) O_i(k, j)
      double s = 0;
      for (int k = 0; k < 3; ++k) s += double(row(camera.orientation, k, i)) * row(in.orientation, k, j);
      out.n[i][j] = float(s);
      out.m[i][j] = float(s * in.scale);
    }
  }
  const double d[3] = {double(in.position.x) - camera.position.x, double(in.position.y) - camera.position.y,
                       double(in.position.z) - camera.position.z};
  double t[3];
  to_camera(camera, d, t);
  for (int i = 0; i < 3; ++i) out.t[i] = float(t[i]);
  return out;
}

simd::LightSet light_set_in_camera_space(std::span<const Light> lights, const Camera& camera) {
  simd::LightSet out;
  for (const Light& l : lights) {
    double v[3] = {l.vector.x, l.vector.y, l.vector.z}, c[3];
    switch (l.type) {
      case LightType::ambient: out.ambient += l.intensity; break;
      case LightType::point:
        if (out.points == simd::LightSet::kMax) { ++out.overflow; break; }
        v[0] -= camera.position.x;
        v[1] -= camera.position.y;
        v[2] -= camera.position.z;
        to_camera(camera, v, c);
        for (int k = 0; k < 3; ++k) out.point_pos[out.points][k] = float(c[k]);
        out.point_intensity[out.points++] = l.intensity;
        break;
      case LightType::directional:
        if (out.directionals == simd::LightSet::kMax) { ++out.overflow; break; }
        to_camera(camera, v, c);
        for (int k = 0; k < 3; ++k) out.dir_vec[out.directionals][k] = float(c[k]);
        out.dir_intensity[out.directionals++] = l.intensity;
        break;
    }
  }
  return out;
}

bool sphere_outside_frustum(const float c[3], float radius, int width, int height) {
  if (c[2] + radius < 1.0f) return true;
  const double kx = 0.5 * width / height, ky = 0.5;
  const double nx = 1.0 / std::sqrt(1.0 + kx * kx), ny = 1.0 / std::sqrt(1.0 + ky * ky);
  // Inside half-spaces: kx z + x >= 0, kx z - x >= 0, ky z + y >= 0, ky z - y >= 0.
  const double r = double(radius) * 1.0001 + 1e-6;
  if ((kx * c[2] + c[0]) * nx < -r) return true;
  if ((kx * c[2] - c[0]) * nx < -r) return true;
  if ((ky * c[2] + c[1]) * ny < -r) return true;
  if ((ky * c[2] - c[1]) * ny < -r) return true;
  return false;
}

}  // namespace facet::pipeline
