// facet: the scene model (docs/design.md sections 1 to 3).
//
// Conventions: camera space is x right, y up, looking down +z (left-handed). A triangle
// (v0, v1, v2) faces along cross(v1 - v0, v2 - v0); faces pointing away from the camera
// are culled. Normals are stored per triangle corner and indexed like OBJ: a model has
// a position array and a normal array, and each corner names one of each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/status.hpp"

namespace facet {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

// Row-major 3x3 matrix; `row[i]` is the i-th row. Applied as column vectors: M * v.
struct Mat3 {
  Vec3 row[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
};

// The book's MakeOYRotationMatrix: rows [cos, 0, -sin] [0, 1, 0] [sin, 0, cos].
Mat3 rotation_y(double degrees);

struct Color8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Triangle {
  std::uint32_t position[3];  // indices into Model::positions
  std::uint32_t normal[3];    // indices into Model::normals
  Color8 color;
};

struct Model {
  std::string name;
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Triangle> triangles;
  // Bounding sphere in model space, used to cull whole instances. Filled by
  // compute_bounds() (the generators and loaders call it).
  Vec3 bounds_center;
  float bounds_radius = 0;
};

// Sets model.bounds_center/bounds_radius to a sphere enclosing every position.
void compute_bounds(Model& model);

constexpr float kMatte = -1.0f;  // specular exponent meaning "no specular term"

struct Instance {
  std::uint32_t model = 0;  // index into Scene::models
  Vec3 position;
  Mat3 orientation;
  float scale = 1.0f;       // uniform, > 0
  float specular = kMatte;  // exponent s, or kMatte
  float reflective = 0.0f;  // ray tracer only (book chapter 4), 0..1
  // True when the model is a unit sphere centered at its origin: the ray tracer then
  // intersects it as a true sphere of radius `scale` at `position`.
  bool analytic_sphere = false;
};

struct Camera {
  Vec3 position;
  Mat3 orientation;  // world to camera is transpose(orientation) * translate(-position)
};

enum class LightType : std::uint8_t { ambient, point, directional };

struct Light {
  LightType type = LightType::ambient;
  float intensity = 0;
  Vec3 vector;  // position for point lights, direction toward the light for directional
};

struct Scene {
  std::string name;
  std::vector<Model> models;
  std::vector<Instance> instances;
  std::vector<Light> lights;
  Camera camera;
  int width = 600, height = 600;  // canvas size the scene was authored for
  Color8 background;              // black unless the scene says otherwise
};

// The supported numeric envelope (docs/design.md section 12), enforced by validate():
// every world-space coordinate a scene can produce (instance and camera positions, point
// light positions, and each instance's reach |position| + scale * (|bounds center| +
// bounds radius)) at most kMaxCoordinate in magnitude; instance scale at least kMinScale;
// light intensities at most kMaxIntensity; directional light vectors with a largest
// |component| in [1 / kMaxCoordinate, kMaxCoordinate]. Inside it both rasterizers are
// free of overflow and underflow; outside it a scene is refused rather than drawn wrong.
constexpr double kMaxCoordinate = 1e9;
constexpr double kMinScale = 1e-12;
constexpr double kMaxIntensity = 1e6;

// Checks indices in range, finite numbers, non-zero normals, positive scale and canvas
// size, known light types, orientations that are rotations, and the envelope above. The
// message names the offending model (by index and name), triangle, instance or light, e.g.
// "model 0 'cube': triangle 3: normal index 9 out of range (model has 6 normals)".
Status validate(const Scene& scene);

}  // namespace facet
