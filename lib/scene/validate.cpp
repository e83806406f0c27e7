// Scene validation: every renderer may assume a scene that passed it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "base/message_text.hpp"
#include "base/scene_parts.hpp"
#include "facet/scene.hpp"
#include "facet/scene_view.hpp"

namespace facet {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Mat3& m) { return finite(m.row[0]) && finite(m.row[1]) && finite(m.row[2]); }

using pipeline::load_indices;
using pipeline::load_vec3;
using pipeline::SceneParts;

Vec3 vec3_at(const void* base, std::size_t stride, std::size_t i) {
  float v[3];
  load_vec3(base, stride, i, v);
  return {v[0], v[1], v[2]};
}
Vec3 position(const MeshView& m, std::size_t i) { return vec3_at(m.positions, m.position_stride, i); }

std::string model_label(std::size_t i, const MeshView& m) {
  return "model " + std::to_string(i) + " '" + abbreviated(m.name) + "'";
}

// Four significant digits, for the sizes in the bounding-sphere explanation.
std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::string point(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", double(p.x), double(p.y), double(p.z));
  return text;
}

// Why a model's bounding sphere is not finite. compute_bounds() takes the center of the
// positions' box and the farthest position from it, in float; recomputed here in double,
// a sphere that float cannot hold means positions too far out, else the bounds are stale.
std::string bounds_problem(const MeshView& m) {
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (std::size_t i = 0; i < m.position_count; ++i) {
    const Vec3 p = position(m, i);
    const double c[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  double r2 = 0;
  std::size_t farthest = 0;
  for (std::size_t i = 0; i < m.position_count; ++i) {
    const Vec3 p = position(m, i);
    const double dx = p.x - 0.5 * (lo[0] + hi[0]), dy = p.y - 0.5 * (lo[1] + hi[1]), dz = p.z - 0.5 * (lo[2] + hi[2]);
    if (dx * dx + dy * dy + dz * dz > r2) r2 = dx * dx + dy * dy + dz * dz, farthest = i;
  }
  const double fmax = std::numeric_limits<float>::max();
  const double center_max = std::max({std::abs(lo[0] + hi[0]), std::abs(lo[1] + hi[1]), std::abs(lo[2] + hi[2])}) / 2;
  if (m.position_count != 0 && (std::sqrt(r2) >= fmax || 2 * center_max >= fmax))
    return "position " + std::to_string(farthest) + " " + point(position(m, farthest)) +
           " lies too far out: the bounding sphere of the positions (radius " + short_number(std::sqrt(r2)) +
           ", center from the box's corner sum) overflows float, which holds up to " + short_number(fmax);
  return "bounding sphere (center " + point(m.bounds_center) + ", radius " + short_number(m.bounds_radius) +
         ") is invalid: call compute_bounds after changing positions";
}

Status fail(std::string msg) { return Status::error(StatusCode::invalid_scene, std::move(msg)); }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double max_abs(const Vec3& v) {
  return std::max({std::fabs(double(v.x)), std::fabs(double(v.y)), std::fabs(double(v.z))});
}
double length(const Vec3& v) { return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z); }

// "" inside the coordinate envelope, else what is outside it (docs/design.md section 12).
std::string coordinate_problem(const char* what, const Vec3& v) {
  if (max_abs(v) <= kMaxCoordinate) return "";
  return std::string(what) + " (" + number(v.x) + ", " + number(v.y) + ", " + number(v.z) +
         ") is outside the supported range: each coordinate at most " + number(kMaxCoordinate) + " in magnitude";
}

// Orientations must be rotations (or reflections): rows of unit length, pairwise
// orthogonal, each entry of O O^T within kOrthonormalTolerance of the identity's. Both
// renderers transform normals by the orientations themselves (docs/design.md section 1),
// which is right only for such matrices (the inverse transpose of O is O); a skew or a
// non-uniform scale in O would tilt normals. The tolerance admits matrices written with
// 3-4 decimals (0.7071); at it, a normal's direction is off by at most about 1e-3 rad.
constexpr double kOrthonormalTolerance = 1e-3;

// "" when m is orthonormal within the tolerance, else which rows fail and by how much.
std::string orthonormal_problem(const Mat3& m) {
  const Vec3* r = m.row;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      const double d = double(r[i].x) * r[j].x + double(r[i].y) * r[j].y + double(r[i].z) * r[j].z;
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > kOrthonormalTolerance)
        return "orientation is not a rotation: row " + std::to_string(i) + " . row " + std::to_string(j) + " = " +
               std::to_string(d) + ", expected " + (i == j ? "1" : "0") +
               " (rows must be orthogonal unit vectors within 1e-3; use 'scale' to scale)";
    }
  return "";
}

// "" when a strided array of `count` elements of `element` bytes can be read, else why
// not: a null base, a stride below the element, or an extent past the address space.
std::string array_problem(const char* what, const void* base, std::size_t count, std::size_t stride,
                          std::size_t element, const char* element_name) {
  if (count == 0) return "";
  if (base == nullptr) return std::string(what) + ": null with count " + std::to_string(count);
  if (stride < element)
    return std::string(what) + ": stride " + std::to_string(stride) + " is smaller than " + element_name + " (" +
           std::to_string(element) + " bytes)";
  if (count - 1 > (SIZE_MAX - element) / stride)
    return std::string(what) + ": " + std::to_string(count) + " elements at stride " + std::to_string(stride) +
           " overflow the address space";
  return "";
}

// The arrays of a mesh can be read as declared: checked before any element is.
Status validate_layout(std::size_t mi, const MeshView& m) {
  if (m.index_type != IndexType::uint32 && m.index_type != IndexType::uint16)
    return fail(model_label(mi, m) + ": unknown index type " + std::to_string(int(m.index_type)));
  const std::size_t index_bytes = m.index_type == IndexType::uint16 ? 2 : 4;
  if (m.triangle_count > UINT32_MAX)
    return fail(model_label(mi, m) + ": " + std::to_string(m.triangle_count) +
                " triangles, more than the 2^32 - 1 a model may have");
  std::string p = array_problem("positions", m.positions, m.position_count, m.position_stride, 12, "a position");
  if (p.empty()) p = array_problem("normals", m.normals, m.normal_count, m.normal_stride, 12, "a normal");
  if (p.empty()) p = array_problem("indices", m.indices, m.triangle_count, m.index_stride, 3 * index_bytes, "a triangle's three indices");
  if (p.empty() && m.normal_indices)
    p = array_problem("normal indices", m.normal_indices, m.triangle_count, m.normal_index_stride, 3 * index_bytes,
                      "a triangle's three indices");
  if (p.empty() && m.colors && m.color_stride)
    p = array_problem("colors", m.colors, m.triangle_count, m.color_stride, sizeof(Color8), "a color");
  if (!p.empty()) return fail(model_label(mi, m) + ": " + p);
  return Status::success();
}

Status validate_model(std::size_t mi, const MeshView& m) {
  if (Status st = validate_layout(mi, m); !st.ok()) return st;
  for (std::size_t i = 0; i < m.position_count; ++i)
    if (!finite(position(m, i)))
      return fail(model_label(mi, m) + ": position " + std::to_string(i) + " is not finite");
  for (std::size_t i = 0; i < m.normal_count; ++i) {
    const Vec3 n = vec3_at(m.normals, m.normal_stride, i);
    if (!finite(n))
      return fail(model_label(mi, m) + ": normal " + std::to_string(i) + " is not finite");
    if (n.x == 0 && n.y == 0 && n.z == 0)
      return fail(model_label(mi, m) + ": normal " + std::to_string(i) + " is zero");
  }
  for (std::size_t t = 0; t < m.triangle_count; ++t) {
    std::uint32_t position_index[3], normal_index[3];
    load_indices(m.indices, m.index_stride, m.index_type, t, position_index);
    if (m.normal_indices) load_indices(m.normal_indices, m.normal_index_stride, m.index_type, t, normal_index);
    else std::copy(position_index, position_index + 3, normal_index);
    for (int c = 0; c < 3; ++c) {
      if (position_index[c] >= m.position_count)
        return fail(model_label(mi, m) + ": triangle " + std::to_string(t) + ": position index " +
                    std::to_string(position_index[c]) + " out of range (model has " +
                    std::to_string(m.position_count) + " positions)");
      if (normal_index[c] >= m.normal_count)
        return fail(model_label(mi, m) + ": triangle " + std::to_string(t) + ": normal index " +
                    std::to_string(normal_index[c]) + " out of range (model has " + std::to_string(m.normal_count) +
                    " normals)");
    }
  }
  if (!finite(m.bounds_center) || !std::isfinite(m.bounds_radius) || m.bounds_radius < 0)
    return fail(model_label(mi, m) + ": " + bounds_problem(m));
  return Status::success();
}

Status validate_parts(const SceneParts& s) {
  if (s.width <= 0 || s.height <= 0)
    return fail("canvas size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                " is not positive");
  for (std::size_t i = 0; i < s.mesh_count(); ++i)
    if (Status st = validate_model(i, s.mesh(i)); !st.ok()) return st;
  for (std::size_t i = 0; i < s.instances.size(); ++i) {
    const Instance& in = s.instances[i];
    // Built on the error path only: Renderer::render validates every frame, and a frame
    // allocates nothing.
    const auto label = [i] { return "instance " + std::to_string(i); };
    if (in.model >= s.mesh_count())
      return fail(label() + ": model index " + std::to_string(in.model) + " out of range (scene has " +
                  std::to_string(s.mesh_count()) + " models)");
    if (!finite(in.position) || !finite(in.orientation))
      return fail(label() + ": position or orientation is not finite");
    if (const std::string problem = orthonormal_problem(in.orientation); !problem.empty())
      return fail(label() + ": " + problem);
    if (!std::isfinite(in.scale) || !(in.scale > 0))
      return fail(label() + ": scale must be positive, got " + std::to_string(in.scale));
    if (in.scale < float(kMinScale))  // as the float a caller writes, kMinScale passes
      return fail(label() + ": scale " + number(in.scale) + " is below the supported minimum " + number(kMinScale));
    if (const std::string p = coordinate_problem("position", in.position); !p.empty()) return fail(label() + ": " + p);
    // Where the model's vertices can reach in the world: its bounding sphere, scaled and
    // moved (the orientation keeps lengths).
    const MeshView m = s.mesh(in.model);
    const double reach = max_abs(in.position) + double(in.scale) * (length(m.bounds_center) + m.bounds_radius);
    if (!(reach <= kMaxCoordinate))
      return fail(label() + ": model " + std::to_string(in.model) + " '" + std::string(m.name) + "' at scale " + number(in.scale) +
                  " reaches " + number(reach) + " from the world origin, outside the supported range (at most " +
                  number(kMaxCoordinate) + ")");
    if (!std::isfinite(in.specular) || !(in.specular == kMatte || in.specular >= 0))
      return fail(label() + ": specular must be -1 (matte) or >= 0, got " + std::to_string(in.specular));
    if (!std::isfinite(in.reflective) || in.reflective < 0 || in.reflective > 1)
      return fail(label() + ": reflective must be in [0, 1], got " + std::to_string(in.reflective));
  }
  const Camera& camera = *s.camera;
  if (!finite(camera.position) || !finite(camera.orientation))
    return fail("camera: position or orientation is not finite");
  if (const std::string p = coordinate_problem("position", camera.position); !p.empty()) return fail("camera: " + p);
  if (const std::string problem = orthonormal_problem(camera.orientation); !problem.empty())
    return fail("camera: " + problem);
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    const auto label = [i] { return "light " + std::to_string(i); };
    if (l.type != LightType::ambient && l.type != LightType::point && l.type != LightType::directional)
      return fail(label() + ": unknown light type");
    if (!std::isfinite(l.intensity) || l.intensity < 0)
      return fail(label() + ": intensity must be finite and >= 0");
    if (!finite(l.vector)) return fail(label() + ": position/direction is not finite");
    if (l.type == LightType::directional && l.vector.x == 0 && l.vector.y == 0 && l.vector.z == 0)
      return fail(label() + ": directional light has a zero direction");
    if (l.intensity > kMaxIntensity)
      return fail(label() + ": intensity " + number(l.intensity) + " is above the supported maximum " +
                  number(kMaxIntensity));
    if (l.type == LightType::point) {
      if (const std::string p = coordinate_problem("position", l.vector); !p.empty()) return fail(label() + ": " + p);
    } else if (l.type == LightType::directional) {
      // The fast path normalizes it in float: its squared length must neither overflow nor
      // underflow.
      const double m = max_abs(l.vector);
      if (m > kMaxCoordinate || m < 1 / kMaxCoordinate)
        return fail(label() + ": direction (" + number(l.vector.x) + ", " + number(l.vector.y) + ", " +
                    number(l.vector.z) + ") is outside the supported range: largest |component| in [" +
                    number(1 / kMaxCoordinate) + ", " + number(kMaxCoordinate) + "]");
    }
  }
  return Status::success();
}

}  // namespace

Status validate(const Scene& scene) { return validate_parts(pipeline::parts_of(scene)); }
Status validate(const SceneView& scene) { return validate_parts(pipeline::parts_of(scene)); }

}  // namespace facet
