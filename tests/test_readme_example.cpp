// The README's embedding example, verbatim, compiled and run: if the API drifts, this fails.
#include <doctest/doctest.h>

#include <facet/builtin_scenes.hpp>  // facet::reference: the book's scenes
#include <facet/facet.hpp>           // facet::facet: scenes, validation, views, the renderer
#include <vector>

namespace {
// --- begin README example ---
int render_spheres(std::vector<std::uint8_t>& rgba) {      // 600 x 600 x 4 bytes
  facet::Scene scene;
  if (!facet::make_builtin_scene("spheres", 15, scene).ok()) return 1;  // or build your own
  facet::RendererSettings settings;                        // all memory is sized here
  settings.max_width = 600, settings.max_height = 600, settings.threads = 2;
  std::unique_ptr<facet::Renderer> renderer;
  if (!facet::Renderer::create(settings, renderer).ok()) return 1;
  rgba.resize(600 * 600 * 4);
  const facet::ColorView color{rgba.data(), 600, 600, 600 * 4};  // caller-owned pixels
  return renderer->render(scene, facet::Shading::phong, color).ok() ? 0 : 1;
}
// --- end README example ---
}  // namespace

TEST_CASE("the README's embedding example renders the spheres scene") {
  std::vector<std::uint8_t> rgba;
  REQUIRE(render_spheres(rgba) == 0);
  REQUIRE(rgba.size() == 600u * 600u * 4u);
  // The red sphere at (0, -1, 3) covers the image center; the sky above it is background.
  const std::uint8_t* center = &rgba[(300 * 600 + 300) * 4];
  CHECK(center[0] > 100);
  CHECK(center[1] == 0);
  CHECK(center[3] == 255);
  const std::uint8_t* sky = &rgba[(20 * 600 + 300) * 4];
  CHECK(sky[3] == 0);
}
