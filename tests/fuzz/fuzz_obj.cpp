// libFuzzer target: the OBJ loader (facet::io::load_obj), then the model it accepts, as
// one instance in front of the camera, rendered by the fast renderer and the reference.
//
// Input: one byte choosing the normals (file, flat, smooth) and the renderer's mode and
// ISA, then the OBJ text.
#include <cstdint>
#include <string>

#include "facet/io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t choice = data[0];
  const facet::io::ObjNormals normals = facet::io::ObjNormals(choice % 3);
  const std::string path = facet::fuzz::write_file("model.obj", data + 1, size - 1);
  facet::Model model;
  if (!facet::io::load_obj(path, normals, {200, 120, 40}, model).ok()) return 0;
  facet::Scene scene;
  scene.models.push_back(std::move(model));
  facet::Instance instance;
  instance.position = {0, 0, 4};
  instance.specular = 20;
  scene.instances.push_back(instance);
  scene.lights = {{facet::LightType::ambient, 0.2f, {}},
                  {facet::LightType::point, 0.6f, {2, 1, 0}},
                  {facet::LightType::directional, 0.2f, {1, 4, 4}}};
  facet::fuzz::render_both(scene, std::uint8_t(choice / 3));
  return 0;
}
