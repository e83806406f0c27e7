// The viewer's view of a scene: an orbit camera around a target and the point light the
// mouse moves, kept in double and written into the Scene's float camera and light.
#pragma once

#include "facet/scene.hpp"

namespace facet::viewer {

struct Vec3d {
  double x = 0, y = 0, z = 0;
};

struct Orbit {
  Vec3d target;         // the point the camera looks at and turns around
  double distance = 5;  // camera to target
  double yaw = 0;       // radians about world y; 0 looks down +z
  double pitch = 0;     // radians, up positive, within +-kMaxPitch
};

constexpr double kMaxPitch = 1.48;  // about 85 degrees: the view never flips over the pole

// The orbit that reproduces `camera` looking at the point `distance` ahead of it (its yaw
// and pitch from the camera's forward axis, the third column of its orientation).
Orbit orbit_from(const Camera& camera, double distance);

// The camera of an orbit: forward f = (sin yaw cos pitch, sin pitch, cos yaw cos pitch),
// right r = (cos yaw, 0, -sin yaw), up u = f x r; orientation columns (r, u, f) (camera
// space x right, y up, z forward: design.md section 1), position target - distance f.
// yaw = pitch = 0 gives the identity orientation.
Camera camera_of(const Orbit& orbit);

// Turns the orbit by (dyaw, dpitch) radians, pitch clamped to +-kMaxPitch.
void turn(Orbit& orbit, double dyaw, double dpitch);

// Moves `light` in the camera's view plane by (right, up) world units.
Vec3d moved_in_view(const Orbit& orbit, Vec3d light, double right, double up);

}  // namespace facet::viewer
