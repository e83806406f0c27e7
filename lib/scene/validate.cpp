// Scene validation: every renderer may assume a scene that passed it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "base/message_text.hpp"
#include "facet/scene.hpp"

namespace facet {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Mat3& m) { return finite(m.row[0]) && finite(m.row[1]) && finite(m.row[2]); }

std::string model_label(std::size_t i, const Model& m) {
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
std::string bounds_problem(const Model& m) {
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (const Vec3& p : m.positions) {
    const double c[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  double r2 = 0;
  std::size_t farthest = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3& p = m.positions[i];
    const double dx = p.x - 0.5 * (lo[0] + hi[0]), dy = p.y - 0.5 * (lo[1] + hi[1]), dz = p.z - 0.5 * (lo[2] + hi[2]);
    if (dx * dx + dy * dy + dz * dz > r2) r2 = dx * dx + dy * dy + dz * dz, farthest = i;
  }
  const double fmax = std::numeric_limits<float>::max();
  const double center_max = std::max({std::abs(lo[0] + hi[0]), std::abs(lo[1] + hi[1]), std::abs(lo[2] + hi[2])}) / 2;
  if (!m.positions.empty() && (std::sqrt(r2) >= fmax || 2 * center_max >= fmax))
    return "position " + std::to_string(farthest) + " " + point(m.positions[farthest]) +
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

Status validate_model(std::size_t mi, const Model& m) {
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    if (!finite(m.positions[i]))
      return fail(model_label(mi, m) + ": position " + std::to_string(i) + " is not finite");
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    const Vec3& n = m.normals[i];
    if (!finite(n))
      return fail(model_label(mi, m) + ": normal " + std::to_string(i) + " is not finite");
    if (n.x == 0 && n.y == 0 && n.z == 0)
      return fail(model_label(mi, m) + ": normal " + std::to_string(i) + " is zero");
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& tri = m.triangles[t];
    for (int c = 0; c < 3; ++c) {
      if (tri.position[c] >= m.positions.size())
        return fail(model_label(mi, m) + ": triangle " + std::to_string(t) + ": position index " +
                    std::to_string(tri.position[c]) + " out of range (model has " +
                    std::to_string(m.positions.size()) + " positions)");
      if (tri.normal[c] >= m.normals.size())
        return fail(model_label(mi, m) + ": triangle " + std::to_string(t) + ": normal index " +
                    std::to_string(tri.normal[c]) + " out of range (model has " +
                    std::to_string(m.normals.size()) + " normals)");
    }
  }
  if (!finite(m.bounds_center) || !std::isfinite(m.bounds_radius) || m.bounds_radius < 0)
    return fail(model_label(mi, m) + ": " + bounds_problem(m));
  return Status::success();
}

}  // namespace

Status validate(const Scene& s) {
  if (s.width <= 0 || s.height <= 0)
    return fail("canvas size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                " is not positive");
  for (std::size_t i = 0; i < s.models.size(); ++i)
    if (Status st = validate_model(i, s.models[i]); !st.ok()) return st;
  for (std::size_t i = 0; i < s.instances.size(); ++i) {
    const Instance& in = s.instances[i];
    // Built on the error path only: Renderer::render validates every frame, and a frame
    // allocates nothing.
    const auto label = [i] { return "instance " + std::to_string(i); };
    if (in.model >= s.models.size())
      return fail(label() + ": model index " + std::to_string(in.model) + " out of range (scene has " +
                  std::to_string(s.models.size()) + " models)");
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
    const Model& m = s.models[in.model];
    const double reach = max_abs(in.position) + double(in.scale) * (length(m.bounds_center) + m.bounds_radius);
    if (!(reach <= kMaxCoordinate))
      return fail(label() + ": model " + std::to_string(in.model) + " '" + m.name + "' at scale " + number(in.scale) +
                  " reaches " + number(reach) + " from the world origin, outside the supported range (at most " +
                  number(kMaxCoordinate) + ")");
    if (!std::isfinite(in.specular) || !(in.specular == kMatte || in.specular >= 0))
      return fail(label() + ": specular must be -1 (matte) or >= 0, got " + std::to_string(in.specular));
    if (!std::isfinite(in.reflective) || in.reflective < 0 || in.reflective > 1)
      return fail(label() + ": reflective must be in [0, 1], got " + std::to_string(in.reflective));
  }
  if (!finite(s.camera.position) || !finite(s.camera.orientation))
    return fail("camera: position or orientation is not finite");
  if (const std::string p = coordinate_problem("position", s.camera.position); !p.empty()) return fail("camera: " + p);
  if (const std::string problem = orthonormal_problem(s.camera.orientation); !problem.empty())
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

}  // namespace facet
