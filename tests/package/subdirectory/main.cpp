// Draws one square, built in code, with the core library alone (facet::facet): no book
// scenes, no files. Exit 0 when the square is where the projection puts it.
#include <cstdio>
#include <memory>
#include <vector>

#include <facet/facet.hpp>

int main() {
  // A square of side 2 at z = 4 facing the camera: it covers x_s, y_s in W/2 +- (1/4) H.
  facet::Model square;
  square.name = "square";
  square.positions = {{-1, -1, 4}, {1, -1, 4}, {1, 1, 4}, {-1, 1, 4}};
  square.normals = {{0, 0, -1}};
  square.triangles = {{{0, 2, 1}, {0, 0, 0}, {200, 100, 50}}, {{0, 3, 2}, {0, 0, 0}, {200, 100, 50}}};
  facet::compute_bounds(square);
  facet::Scene scene;
  scene.width = scene.height = 64;
  scene.models.push_back(square);
  scene.instances.push_back({});
  scene.lights.push_back({facet::LightType::ambient, 1.0f, {}});
  if (const facet::Status s = facet::validate(scene); !s.ok()) {
    std::fprintf(stderr, "consumer: validate: %s\n", s.message.c_str());
    return 1;
  }

  facet::RendererSettings settings;
  settings.max_width = settings.max_height = 64;
  settings.threads = 1;
  std::unique_ptr<facet::Renderer> renderer;
  std::vector<std::uint8_t> rgba(64 * 64 * 4);
  const facet::ColorView color{rgba.data(), 64, 64, 64 * 4};
  if (const facet::Status s = facet::Renderer::create(settings, renderer); !s.ok()) return 1;
  if (const facet::Status s = renderer->render(scene, facet::Shading::flat, color); !s.ok()) {
    std::fprintf(stderr, "consumer: render: %s\n", s.message.c_str());
    return 1;
  }
  int covered = 0;
  for (int i = 0; i < 64 * 64; ++i) covered += rgba[i * 4 + 3] == 255;
  const std::uint8_t* center = &rgba[(32 * 64 + 32) * 4];
  std::printf("square: %d pixels covered, center (%d, %d, %d)\n", covered, center[0], center[1], center[2]);
  // 32 x 32 pixels (x_s, y_s in [16, 48)), the material color at full ambient light.
  return covered == 32 * 32 && center[0] == 200 && center[1] == 100 && center[2] == 50 ? 0 : 1;
}
