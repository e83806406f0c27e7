// Counting how many triangles of a mesh cover each pixel, on the production fast path.
//
// The fast path keeps one winner per pixel, so a pixel drawn twice is invisible in one
// frame. The count renders the mesh in classes instead: triangles whose pixel boxes
// (the pixel centers within their corners' extent, projected in double) are pairwise disjoint share a class, so within
// a class render no pixel can be touched by two triangles, and summing the classes'
// coverage gives, per pixel, how many triangles cover it. Each triangle carries its index
// + 1 as its color (flat shading under ambient 1 alone gives floor(c 1 + 0.5) = c), so a
// frame also tells which triangle owns each pixel. Classes are found first-fit over 256
// per-pixel class bits; a triangle that fits none is rendered alone (a fan's spokes all
// meet at the hub). Nothing of this touches the kernels: every class is an ordinary
// render() of an ordinary scene.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "facet/renderer.hpp"
#include "facet/scene.hpp"

namespace facet::test {

// Triangle t's color: t + 1 in 24 bits (0 would read as black, a valid color but not an index).
inline Color8 index_color(std::size_t t) {
  const std::uint32_t v = std::uint32_t(t + 1);
  return {std::uint8_t(v & 255), std::uint8_t((v >> 8) & 255), std::uint8_t((v >> 16) & 255)};
}
// A color plane alone (the count needs nothing else; 8192x8192 is 256 MiB of it).
struct ColorFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  ColorFrame(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4) {}
  ColorView view() { return {rgba.data(), width, height, std::ptrdiff_t(width) * 4}; }
  std::size_t pixels() const { return std::size_t(width) * std::size_t(height); }
};

// The index + 1 a covered pixel shows, 0 where nothing is drawn.
inline std::uint32_t owner_at(const ColorFrame& f, std::size_t i) {
  const std::uint8_t* p = &f.rgba[i * 4];
  return p[3] == 255 ? std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 : 0;
}

// A scene that shows `model` (camera at the origin, instance at `position` with `scale`)
// under ambient light 1 alone, each triangle colored by its index.
inline Scene index_scene(Model model, int width, int height, Vec3 position = {}, float scale = 1.0f) {
  for (std::size_t t = 0; t < model.triangles.size(); ++t) model.triangles[t].color = index_color(t);
  compute_bounds(model);
  Scene s;
  s.name = "coverage count";
  s.width = width, s.height = height;
  s.models.push_back(std::move(model));
  Instance in;
  in.position = position;
  in.scale = scale;
  s.instances.push_back(in);
  Light ambient;
  ambient.intensity = 1.0f;
  s.lights.push_back(ambient);
  return s;
}

// Pixel boxes of the triangles of `s`'s first instance (no rotation): the pixels whose
// centers lie within the corners' extent, widened by 1/64 px for snapping and float
// rounding, clamped to the canvas; a triangle reaching z <= 1.01 gets the whole canvas (it
// may be cut by the near plane), one entirely nearer than 0.99 none (nothing of it is
// drawn). Two triangles can cover one pixel only if both boxes hold it.
struct Box {
  int x0, y0, x1, y1;  // inclusive; empty when x0 > x1
};
inline std::vector<Box> pixel_boxes(const Scene& s) {
  const Model& m = s.models[0];
  const Instance& in = s.instances[0];
  const int w = s.width, h = s.height;
  constexpr double kMargin = 1.0 / 64;
  std::vector<Box> out;
  out.reserve(m.triangles.size());
  for (const Triangle& t : m.triangles) {
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300, near = 1e300, far = -1e300;
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.positions[t.position[k]];
      const double x = double(in.position.x) + double(in.scale) * p.x - s.camera.position.x;
      const double y = double(in.position.y) + double(in.scale) * p.y - s.camera.position.y;
      const double z = double(in.position.z) + double(in.scale) * p.z - s.camera.position.z;
      near = std::min(near, z), far = std::max(far, z);
      const double sx = 0.5 * w + x / z * h, sy = 0.5 * h - y / z * h;
      lo_x = std::min(lo_x, sx), hi_x = std::max(hi_x, sx), lo_y = std::min(lo_y, sy), hi_y = std::max(hi_y, sy);
    }
    if (far < 0.99) {
      out.push_back({0, 0, -1, -1});
    } else if (near <= 1.01) {
      out.push_back({0, 0, w - 1, h - 1});
    } else {
      // Pixel p's center is p + 0.5: the centers in [lo, hi] are ceil(lo - 0.5) .. floor(hi - 0.5).
      const auto first = [](double lo, int n) { return int(std::clamp(std::ceil(lo - 0.5 - kMargin), 0.0, double(n))); };
      const auto last = [](double hi, int n) { return int(std::clamp(std::floor(hi - 0.5 + kMargin), -1.0, double(n - 1))); };
      out.push_back({first(lo_x, w), first(lo_y, h), last(hi_x, w), last(hi_y, h)});
    }
  }
  return out;
}

// The classes' scenes: each holds a subset of the triangles (with their global index
// colors) whose boxes are pairwise disjoint, positions compacted in their original order.
inline std::vector<Scene> class_scenes(const Scene& whole) {
  const std::vector<Box> boxes = pixel_boxes(whole);
  const int w = whole.width, h = whole.height;
  // 256 class bits a pixel on small canvases (sub-pixel meshes put dozens of boxes on one
  // pixel), 64 on large ones (a few big triangles; 8 bytes a pixel).
  const std::size_t words = std::size_t(w) * h <= (std::size_t(1) << 20) ? 4 : 1;
  std::vector<std::uint64_t> taken(std::size_t(w) * h * words, 0);
  std::vector<std::vector<std::uint32_t>> members(64 * words);
  for (std::uint32_t t = 0; t < boxes.size(); ++t) {
    const Box& b = boxes[t];
    int c = -1;
    for (std::size_t k = 0; k < words && c < 0; ++k) {
      std::uint64_t used = 0;
      for (int y = b.y0; y <= b.y1; ++y)
        for (int x = b.x0; x <= b.x1; ++x) used |= taken[(std::size_t(y) * w + x) * words + k];
      if (used != ~std::uint64_t(0)) c = int(64 * k) + __builtin_ctzll(~used);
    }
    if (c < 0) {
      members.push_back({t});
      continue;
    }
    members[std::size_t(c)].push_back(t);
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x) taken[(std::size_t(y) * w + x) * words + std::size_t(c / 64)] |= std::uint64_t(1) << (c % 64);
  }
  const Model& m = whole.models[0];
  std::vector<Scene> out;
  for (const auto& list : members) {
    if (list.empty()) continue;
    Scene s = whole;
    Model& cm = s.models[0];
    cm.triangles.clear();
    cm.positions.clear();
    std::vector<std::uint32_t> remap(m.positions.size(), ~0u);
    std::vector<std::uint32_t> used;
    for (std::uint32_t t : list)
      for (std::uint32_t p : m.triangles[t].position) used.push_back(p);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    for (std::uint32_t p : used) {
      remap[p] = std::uint32_t(cm.positions.size());
      cm.positions.push_back(m.positions[p]);
    }
    for (std::uint32_t t : list) {
      Triangle tri = m.triangles[t];
      for (std::uint32_t& p : tri.position) p = remap[p];
      cm.triangles.push_back(tri);
    }
    compute_bounds(cm);
    out.push_back(std::move(s));
  }
  return out;
}

// Per pixel: how many triangles cover it, and (where exactly one does) which (index + 1).
struct CoverageCount {
  std::vector<std::uint8_t> count;
  std::vector<std::uint32_t> owner;
};

// Renders every class with `renderer` (flat) into `frame` and sums the coverage. False
// when a render fails (the status is in `status`).
inline bool count_coverage(Renderer& renderer, const std::vector<Scene>& classes, ColorFrame& frame,
                           CoverageCount& out, Status& status) {
  const std::size_t n = frame.pixels();
  out.count.assign(n, 0);
  out.owner.assign(n, 0);
  for (const Scene& s : classes) {
    status = renderer.render(s, Shading::flat, frame.view());
    if (!status.ok()) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t o = owner_at(frame, i);
      if (o == 0) continue;
      out.count[i] = std::uint8_t(std::min(255, out.count[i] + 1));
      out.owner[i] = o;
    }
  }
  return true;
}

}  // namespace facet::test
