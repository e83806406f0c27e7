// Scene validation: every renderer may assume a scene that passed it.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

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

// The messages below are built on the error path only, in the Status itself: validation
// runs on every Renderer::render of a plain Scene or a SceneView, and neither it nor its
// errors allocate.

Status invalid() { return Status::error(StatusCode::invalid_scene, {}); }

// invalid_scene, the message `prefix`, then fmt's text.
Status fail_after(Status st, const char* fmt, std::va_list args) {
  st.message.vappendf(fmt, args);
  return st;
}

Status fail(const char* fmt, ...) FACET_PRINTF_FORMAT(1, 2);
Status fail(const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  Status st = fail_after(invalid(), fmt, args);
  va_end(args);
  return st;
}

// "model I 'name': " (the name abbreviated, lib/base/message_text.hpp), "instance I: ",
// "light I: ": the prefixes of the messages about one object.
Status model_prefix(std::size_t i, const MeshView& m) {
  Status st = invalid();
  st.message.appendf("model %zu '", i);
  append_abbreviated(st.message, m.name).append("': ");
  return st;
}
Status indexed_prefix(const char* what, std::size_t i) {
  Status st = invalid();
  st.message.appendf("%s %zu: ", what, i);
  return st;
}

Status fail_model(std::size_t i, const MeshView& m, const char* fmt, ...) FACET_PRINTF_FORMAT(3, 4);
Status fail_model(std::size_t i, const MeshView& m, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  Status st = fail_after(model_prefix(i, m), fmt, args);
  va_end(args);
  return st;
}

Status fail_indexed(const char* what, std::size_t i, const char* fmt, ...) FACET_PRINTF_FORMAT(3, 4);
Status fail_indexed(const char* what, std::size_t i, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  Status st = fail_after(indexed_prefix(what, i), fmt, args);
  va_end(args);
  return st;
}

// "(x, y, z)" with four significant digits, for the bounding-sphere explanation.
StatusMessage& append_point(StatusMessage& out, const Vec3& p) {
  return out.appendf("(%.4g, %.4g, %.4g)", double(p.x), double(p.y), double(p.z));
}

// Why a model's bounding sphere is not finite. compute_bounds() takes the center of the
// positions' box and the farthest position from it, in float; recomputed here in double,
// a sphere that float cannot hold means positions too far out, else the bounds are stale.
void append_bounds_problem(StatusMessage& out, const MeshView& m) {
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
  if (m.position_count != 0 && (std::sqrt(r2) >= fmax || 2 * center_max >= fmax)) {
    append_point(out.appendf("position %zu ", farthest), position(m, farthest))
        .appendf(
            " lies too far out: the bounding sphere of the positions (radius %.4g, center from the box's corner "
            "sum) overflows float, which holds up to %.4g",
            std::sqrt(r2), fmax);
    return;
  }
  append_point(out.append("bounding sphere (center "), m.bounds_center)
      .appendf(", radius %.4g) is invalid: call compute_bounds after changing positions", double(m.bounds_radius));
}

double max_abs(const Vec3& v) {
  return std::max({std::fabs(double(v.x)), std::fabs(double(v.y)), std::fabs(double(v.z))});
}
double length(const Vec3& v) { return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z); }

// Inside the coordinate envelope (docs/design.md section 12).
bool in_envelope(const Vec3& v) { return max_abs(v) <= kMaxCoordinate; }

// What is outside the envelope, for a position that is not in_envelope().
Status& append_coordinate_problem(Status& st, const char* what, const Vec3& v) {
  st.message.appendf("%s (%g, %g, %g) is outside the supported range: each coordinate at most %g in magnitude", what,
                     double(v.x), double(v.y), double(v.z), kMaxCoordinate);
  return st;
}

// Orientations must be rotations (or reflections): rows of unit length, pairwise
// orthogonal, each entry of O O^T within kOrthonormalTolerance of the identity's. Both
// renderers transform normals by the orientations themselves (docs/design.md section 1),
// which is right only for such matrices (the inverse transpose of O is O); a skew or a
// non-uniform scale in O would tilt normals. The tolerance admits matrices written with
// 3-4 decimals (0.7071); at it, a normal's direction is off by at most about 1e-3 rad.
constexpr double kOrthonormalTolerance = 1e-3;

// The first entry of O O^T off the identity's by more than the tolerance, if any.
struct OrthonormalCheck {
  bool bad = false;
  int i = 0, j = 0;
  double dot = 0;
};

OrthonormalCheck check_orthonormal(const Mat3& m) {
  const Vec3* r = m.row;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      const double d = double(r[i].x) * r[j].x + double(r[i].y) * r[j].y + double(r[i].z) * r[j].z;
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > kOrthonormalTolerance) return {true, i, j, d};
    }
  return {};
}

Status& append_orthonormal_problem(Status& st, const OrthonormalCheck& c) {
  st.message.appendf(
      "orientation is not a rotation: row %d . row %d = %f, expected %s (rows must be orthogonal unit "
      "vectors within 1e-3; use 'scale' to scale)",
      c.i, c.j, c.dot, c.i == c.j ? "1" : "0");
  return st;
}

// One strided array of a mesh: `count` elements of `element` bytes, `stride` bytes apart.
struct StridedArray {
  const char* what;
  const void* base;
  std::size_t count, stride, element;
  const char* element_name;
};

// Whether the array can be read: not null with a count, a stride at least the element, an
// extent inside the address space. Runs every frame a view or a Scene is rendered, so the
// message is formatted only on failure (array_problem).
bool readable(const StridedArray& a) {
  return a.count == 0 ||
         (a.base != nullptr && a.stride >= a.element && a.count - 1 <= (SIZE_MAX - a.element) / a.stride);
}

Status array_problem(std::size_t mi, const MeshView& m, const StridedArray& a) {
  if (a.base == nullptr) return fail_model(mi, m, "%s: null with count %zu", a.what, a.count);
  if (a.stride < a.element)
    return fail_model(mi, m, "%s: stride %zu is smaller than %s (%zu bytes)", a.what, a.stride, a.element_name,
                      a.element);
  return fail_model(mi, m, "%s: %zu elements at stride %zu overflow the address space", a.what, a.count, a.stride);
}

// The arrays of a mesh can be read as declared: checked before any element is.
Status validate_layout(std::size_t mi, const MeshView& m) {
  if (m.index_type != IndexType::uint32 && m.index_type != IndexType::uint16)
    return fail_model(mi, m, "unknown index type %d", int(m.index_type));
  const std::size_t index_bytes = m.index_type == IndexType::uint16 ? 2 : 4;
  if (m.triangle_count > UINT32_MAX)
    return fail_model(mi, m, "%zu triangles, more than the 2^32 - 1 a model may have", m.triangle_count);
  const StridedArray arrays[] = {
      {"positions", m.positions, m.position_count, m.position_stride, 12, "a position"},
      {"normals", m.normals, m.normal_count, m.normal_stride, 12, "a normal"},
      {"indices", m.indices, m.triangle_count, m.index_stride, 3 * index_bytes, "a triangle's three indices"},
      {"normal indices", m.normal_indices, m.normal_indices ? m.triangle_count : 0, m.normal_index_stride,
       3 * index_bytes, "a triangle's three indices"},
      {"colors", m.colors, m.colors && m.color_stride ? m.triangle_count : 0, m.color_stride, sizeof(Color8),
       "a color"},
  };
  for (const StridedArray& a : arrays)
    if (!readable(a)) return array_problem(mi, m, a);
  return Status::success();
}

Status validate_model(std::size_t mi, const MeshView& m) {
  if (Status st = validate_layout(mi, m); !st.ok()) return st;
  for (std::size_t i = 0; i < m.position_count; ++i)
    if (!finite(position(m, i))) return fail_model(mi, m, "position %zu is not finite", i);
  for (std::size_t i = 0; i < m.normal_count; ++i) {
    const Vec3 n = vec3_at(m.normals, m.normal_stride, i);
    if (!finite(n)) return fail_model(mi, m, "normal %zu is not finite", i);
    if (n.x == 0 && n.y == 0 && n.z == 0) return fail_model(mi, m, "normal %zu is zero", i);
  }
  for (std::size_t t = 0; t < m.triangle_count; ++t) {
    std::uint32_t position_index[3], normal_index[3];
    load_indices(m.indices, m.index_stride, m.index_type, t, position_index);
    if (m.normal_indices) load_indices(m.normal_indices, m.normal_index_stride, m.index_type, t, normal_index);
    else std::copy(position_index, position_index + 3, normal_index);
    for (int c = 0; c < 3; ++c) {
      if (position_index[c] >= m.position_count)
        return fail_model(mi, m, "triangle %zu: position index %zu out of range (model has %zu positions)", t,
                          std::size_t(position_index[c]), m.position_count);
      if (normal_index[c] >= m.normal_count)
        return fail_model(mi, m, "triangle %zu: normal index %zu out of range (model has %zu normals)", t,
                          std::size_t(normal_index[c]), m.normal_count);
    }
  }
  if (!finite(m.bounds_center) || !std::isfinite(m.bounds_radius) || m.bounds_radius < 0) {
    Status st = model_prefix(mi, m);
    append_bounds_problem(st.message, m);
    return st;
  }
  return Status::success();
}

Status validate_parts(const SceneParts& s) {
  if (s.width <= 0 || s.height <= 0) return fail("canvas size %dx%d is not positive", s.width, s.height);
  for (std::size_t i = 0; i < s.mesh_count(); ++i)
    if (Status st = validate_model(i, s.mesh(i)); !st.ok()) return st;
  for (std::size_t i = 0; i < s.instances.size(); ++i) {
    const Instance& in = s.instances[i];
    if (in.model >= s.mesh_count())
      return fail_indexed("instance", i, "model index %zu out of range (scene has %zu models)", std::size_t(in.model),
                          s.mesh_count());
    if (!finite(in.position) || !finite(in.orientation))
      return fail_indexed("instance", i, "position or orientation is not finite");
    if (const OrthonormalCheck c = check_orthonormal(in.orientation); c.bad) {
      Status st = indexed_prefix("instance", i);
      return append_orthonormal_problem(st, c);
    }
    if (!std::isfinite(in.scale) || !(in.scale > 0))
      return fail_indexed("instance", i, "scale must be positive, got %f", double(in.scale));
    if (in.scale < float(kMinScale))  // as the float a caller writes, kMinScale passes
      return fail_indexed("instance", i, "scale %g is below the supported minimum %g", double(in.scale), kMinScale);
    if (!in_envelope(in.position)) {
      Status st = indexed_prefix("instance", i);
      return append_coordinate_problem(st, "position", in.position);
    }
    // Where the model's vertices can reach in the world: its bounding sphere, scaled and
    // moved (the orientation keeps lengths).
    const MeshView m = s.mesh(in.model);
    const double reach = max_abs(in.position) + double(in.scale) * (length(m.bounds_center) + m.bounds_radius);
    if (!(reach <= kMaxCoordinate)) {
      Status st = indexed_prefix("instance", i);
      st.message.appendf("model %zu '", std::size_t(in.model));
      append_abbreviated(st.message, m.name)
          .appendf("' at scale %g reaches %g from the world origin, outside the supported range (at most %g)",
                   double(in.scale), reach, kMaxCoordinate);
      return st;
    }
    if (!std::isfinite(in.specular) || !(in.specular == kMatte || in.specular >= 0))
      return fail_indexed("instance", i, "specular must be -1 (matte) or >= 0, got %f", double(in.specular));
    if (!std::isfinite(in.reflective) || in.reflective < 0 || in.reflective > 1)
      return fail_indexed("instance", i, "reflective must be in [0, 1], got %f", double(in.reflective));
  }
  const Camera& camera = *s.camera;
  if (!finite(camera.position) || !finite(camera.orientation))
    return fail("camera: position or orientation is not finite");
  if (!in_envelope(camera.position)) {
    Status st = fail("camera: ");
    return append_coordinate_problem(st, "position", camera.position);
  }
  if (const OrthonormalCheck c = check_orthonormal(camera.orientation); c.bad) {
    Status st = fail("camera: ");
    return append_orthonormal_problem(st, c);
  }
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    if (l.type != LightType::ambient && l.type != LightType::point && l.type != LightType::directional)
      return fail_indexed("light", i, "unknown light type");
    if (!std::isfinite(l.intensity) || l.intensity < 0)
      return fail_indexed("light", i, "intensity must be finite and >= 0");
    if (!finite(l.vector)) return fail_indexed("light", i, "position/direction is not finite");
    if (l.type == LightType::directional && l.vector.x == 0 && l.vector.y == 0 && l.vector.z == 0)
      return fail_indexed("light", i, "directional light has a zero direction");
    if (l.intensity > kMaxIntensity)
      return fail_indexed("light", i, "intensity %g is above the supported maximum %g", double(l.intensity),
                          kMaxIntensity);
    if (l.type == LightType::point) {
      if (!in_envelope(l.vector)) {
        Status st = indexed_prefix("light", i);
        return append_coordinate_problem(st, "position", l.vector);
      }
    } else if (l.type == LightType::directional) {
      // The fast path normalizes it in float: its squared length must neither overflow nor
      // underflow.
      const double m = max_abs(l.vector);
      if (m > kMaxCoordinate || m < 1 / kMaxCoordinate)
        return fail_indexed(
            "light", i, "direction (%g, %g, %g) is outside the supported range: largest |component| in [%g, %g]",
            double(l.vector.x), double(l.vector.y), double(l.vector.z), 1 / kMaxCoordinate, kMaxCoordinate);
    }
  }
  return Status::success();
}

}  // namespace

Status validate(const Scene& scene) { return validate_parts(pipeline::parts_of(scene)); }
Status validate(const SceneView& scene) { return validate_parts(pipeline::parts_of(scene)); }

}  // namespace facet
