// Small helpers of the scene model: rotations, bounds, names.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "facet/scene.hpp"
#include "facet/shading.hpp"

namespace facet {

Mat3 rotation_y(double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  const float c = float(std::cos(a)), s = float(std::sin(a));
  Mat3 m;
  m.row[0] = {c, 0, -s};
  m.row[1] = {0, 1, 0};
  m.row[2] = {s, 0, c};
  return m;
}

const char* to_string(StatusCode code) {
  switch (code) {
    case StatusCode::ok: return "ok";
    case StatusCode::invalid_scene: return "invalid scene";
    case StatusCode::invalid_argument: return "invalid argument";
    case StatusCode::capacity_exceeded: return "capacity exceeded";
    case StatusCode::unsupported: return "unsupported";
    case StatusCode::io_error: return "I/O error";
    case StatusCode::parse_error: return "parse error";
    case StatusCode::out_of_memory: return "out of memory";
  }
  return "unknown";
}

const char* to_string(Shading s) {
  switch (s) {
    case Shading::flat: return "flat";
    case Shading::gouraud: return "gouraud";
    case Shading::phong: return "phong";
    case Shading::curved: return "curved";
  }
  return "unknown";
}

std::optional<Shading> parse_shading(std::string_view name) {
  if (name == "flat") return Shading::flat;
  if (name == "gouraud") return Shading::gouraud;
  if (name == "phong") return Shading::phong;
  if (name == "curved") return Shading::curved;
  return std::nullopt;
}

}  // namespace facet
