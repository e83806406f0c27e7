// Renders the book's spheres scene through the installed package: the core renderer,
// facet::reference's built-in scene and reference rasterizer, facet::io's PNG writer.
// Usage: consumer OUT_DIR. Exit 0 when the fast path agrees with the reference.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <facet/builtin_scenes.hpp>
#include <facet/compare.hpp>
#include <facet/facet.hpp>
#include <facet/io.hpp>
#include <facet/reference.hpp>

namespace {
int fail(const char* what, const facet::Status& status) {
  std::fprintf(stderr, "consumer: %s: %s %s\n", what, facet::to_string(status.code), status.message.c_str());
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  constexpr int kSize = 96;
  facet::Scene scene;
  if (auto s = facet::make_builtin_scene("spheres", 8, scene); !s.ok()) return fail("make_builtin_scene", s);
  facet::RendererSettings settings;
  settings.max_width = settings.max_height = kSize;
  settings.threads = 1;
  std::unique_ptr<facet::Renderer> renderer;
  if (auto s = facet::Renderer::create(settings, renderer); !s.ok()) return fail("Renderer::create", s);
  std::vector<std::uint8_t> fast(kSize * kSize * 4), reference(kSize * kSize * 4);
  const facet::ColorView fast_view{fast.data(), kSize, kSize, kSize * 4};
  const facet::ColorView reference_view{reference.data(), kSize, kSize, kSize * 4};
  if (auto s = renderer->render(scene, facet::Shading::phong, fast_view); !s.ok()) return fail("render", s);
  if (auto s = facet::render_reference(scene, facet::Shading::phong, reference_view); !s.ok())
    return fail("render_reference", s);
  const facet::ImageMetrics m =
      facet::compare_images({fast.data(), kSize, kSize, kSize * 4}, {reference.data(), kSize, kSize, kSize * 4}, 1);
  const std::string png = std::string(argv[1]) + "/spheres.png";
  if (auto s = facet::io::write_png(png, {kSize, kSize, fast}); !s.ok()) return fail("write_png", s);
  std::printf("spheres %dx%d: %llu interior pixels compared, RMSE %.3f levels against the reference, written to %s\n",
              kSize, kSize, static_cast<unsigned long long>(m.pixels_compared), m.rmse, png.c_str());
  // The section 5 bar of docs/design.md is far below this; the test is that the pieces link
  // and run, not the accuracy, which test_fast_accuracy measures.
  return m.pixels_compared > 1000 && m.rmse < 2 ? 0 : 1;
}
