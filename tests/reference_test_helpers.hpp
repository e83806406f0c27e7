// Small scenes and owned framebuffers for the reference rasterizer's tests.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <memory>

#include "facet/reference.hpp"
#include "facet/renderer.hpp"
#include "facet/scene.hpp"
#include "support/frame_buffers.hpp"

namespace facet::test {

// A frame rendered by the reference rasterizer.
struct Canvas : FrameBuffers {
  using FrameBuffers::FrameBuffers;
  Status render(const Scene& scene, Shading shading, ReferenceStats* stats = nullptr) {
    return render_reference(scene, shading, color_view(), depth_view(), id_view(), stats);
  }
};

// The ISAs the fast path can be forced to, in the order tests report them.
constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};

// A frame rendered by the fast path with a forced ISA (one thread, 1 MiB budget: enough
// for the small scenes these tests draw). The scene must pass validate().
inline Status render_fast(const Scene& scene, Shading shading, Isa isa, FrameBuffers& out,
                          FrameStats* stats = nullptr) {
  RendererSettings settings;
  settings.max_width = out.width, settings.max_height = out.height;
  settings.threads = 1;
  settings.isa = isa;
  settings.bin_budget_bytes = std::size_t(1) << 20;
  std::unique_ptr<Renderer> renderer;
  if (Status st = Renderer::create(settings, renderer); !st.ok()) return st;
  if (Status st = validate(scene); !st.ok()) return st;
  return renderer->render(scene, shading, out.color_view(), out.depth_view(), out.id_view(), stats);
}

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
