// Small scenes and owned framebuffers for the reference rasterizer's tests.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "facet/reference.hpp"
#include "facet/scene.hpp"

namespace facet::test {

// A color, depth and id buffer of one size, with the views the renderers take.
struct Canvas {
  int width, height;
  std::vector<std::uint8_t> rgba;
  std::vector<float> inv_z;
  std::vector<std::uint32_t> ids;

  Canvas(int w, int h)
      : width(w), height(h), rgba(std::size_t(w) * h * 4), inv_z(std::size_t(w) * h), ids(std::size_t(w) * h) {}

  ColorView color() { return {rgba.data(), width, height, std::ptrdiff_t(width) * 4}; }
  DepthView depth() { return {inv_z.data(), width, height, width}; }
  IdView id_view() { return {ids.data(), width, height, width}; }

  std::array<int, 4> pixel(int x, int y) const {
    const std::uint8_t* p = &rgba[(std::size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  bool covered(int x, int y) const { return rgba[(std::size_t(y) * width + x) * 4 + 3] == 255; }
  float depth_at(int x, int y) const { return inv_z[std::size_t(y) * width + x]; }
  std::uint32_t id_at(int x, int y) const { return ids[std::size_t(y) * width + x]; }

  Status render(const Scene& scene, Shading shading, ReferenceStats* stats = nullptr) {
    return render_reference(scene, shading, color(), depth(), id_view(), stats);
  }
};

// The camera-space point (camera at the origin, identity orientation) at depth z that
// projects to screen position (xs, ys) on a width x height canvas: the inverse of
// x_s = W/2 + (x/z) H, y_s = H/2 - (y/z) H. Exact in float for the dyadic values the
// tests use.
inline Vec3 at_screen(double xs, double ys, double z, int width, int height) {
  return {float((xs - 0.5 * width) * z / height), float((0.5 * height - ys) * z / height), float(z)};
}

// A model of triangles given by corner positions, each corner with its own normal.
struct TriangleSoup {
  Model model;

  void add(const std::array<Vec3, 3>& p, const std::array<Vec3, 3>& n, Color8 color) {
    Triangle t;
    for (int i = 0; i < 3; ++i) {
      t.position[i] = std::uint32_t(model.positions.size());
      t.normal[i] = std::uint32_t(model.normals.size());
      model.positions.push_back(p[i]);
      model.normals.push_back(n[i]);
    }
    t.color = color;
    model.triangles.push_back(t);
  }
  void add(const std::array<Vec3, 3>& p, Vec3 n, Color8 color) { add(p, {n, n, n}, color); }
};

// A scene seen from the origin, one instance per model (in order), no lights yet.
inline Scene scene_of(const std::vector<Model>& models, float specular = kMatte) {
  Scene s;
  s.name = "test";
  for (std::size_t i = 0; i < models.size(); ++i) {
    Model m = models[i];
    compute_bounds(m);
    s.models.push_back(m);
    Instance in;
    in.model = std::uint32_t(i);
    in.specular = specular;
    s.instances.push_back(in);
  }
  return s;
}

}  // namespace facet::test
