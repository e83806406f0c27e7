// Orbit camera arithmetic (orbit.hpp).
#include "orbit.hpp"

#include <algorithm>
#include <cmath>

namespace facet::viewer {

namespace {

struct Axes {
  Vec3d right, up, forward;
};

Axes axes_of(const Orbit& o) {
  const double cy = std::cos(o.yaw), sy = std::sin(o.yaw), cp = std::cos(o.pitch), sp = std::sin(o.pitch);
  const Vec3d f{sy * cp, sp, cy * cp};
  const Vec3d r{cy, 0, -sy};
  const Vec3d u{f.y * r.z - f.z * r.y, f.z * r.x - f.x * r.z, f.x * r.y - f.y * r.x};  // f x r
  return {r, u, f};
}

}  // namespace

Orbit orbit_from(const Camera& camera, double distance) {
  const Mat3& m = camera.orientation;
  const Vec3d f{m.row[0].z, m.row[1].z, m.row[2].z};
  Orbit o;
  o.distance = distance;
  o.yaw = std::atan2(f.x, f.z);
  o.pitch = std::clamp(std::asin(std::clamp(f.y, -1.0, 1.0)), -kMaxPitch, kMaxPitch);
  o.target = {camera.position.x + distance * f.x, camera.position.y + distance * f.y,
              camera.position.z + distance * f.z};
  return o;
}

Camera camera_of(const Orbit& o) {
  const Axes a = axes_of(o);
  Camera c;
  c.orientation.row[0] = {float(a.right.x), float(a.up.x), float(a.forward.x)};
  c.orientation.row[1] = {float(a.right.y), float(a.up.y), float(a.forward.y)};
  c.orientation.row[2] = {float(a.right.z), float(a.up.z), float(a.forward.z)};
  c.position = {float(o.target.x - o.distance * a.forward.x), float(o.target.y - o.distance * a.forward.y),
                float(o.target.z - o.distance * a.forward.z)};
  return c;
}

void turn(Orbit& o, double dyaw, double dpitch) {
  o.yaw = std::remainder(o.yaw + dyaw, 2 * 3.14159265358979323846);
  o.pitch = std::clamp(o.pitch + dpitch, -kMaxPitch, kMaxPitch);
}

Vec3d moved_in_view(const Orbit& o, Vec3d p, double right, double up) {
  const Axes a = axes_of(o);
  return {p.x + right * a.right.x + up * a.up.x, p.y + right * a.right.y + up * a.up.y,
          p.z + right * a.right.z + up * a.up.z};
}

}  // namespace facet::viewer
