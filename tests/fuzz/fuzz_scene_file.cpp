// libFuzzer target: the JSON scene-file parser (facet::io::load_scene_file), then the
// scene it accepts rendered by the fast renderer and the reference at 40x40.
//
// The input is the file's text. It sits in a private folder beside `m.obj` (a small
// pyramid), so that a scene's "obj": "m.obj" loads a model. Every sphere primitive is
// tessellated at divs 3 (divs_override) whatever the file says, so that "divs": 4096 costs
// a parse, not a billion triangles. A load may fail with any status; it must not crash.
#include <cstdint>
#include <string>

#include "facet/io.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

constexpr char kPyramidObj[] =
    "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\nv 0 1.5 0\n"
    "vn 0 0.5547 0.83205\nvn 0.83205 0.5547 0\nvn 0 0.5547 -0.83205\nvn -0.83205 0.5547 0\n"
    "f 1//1 2//1 5//1\nf 2//2 3//2 5//2\nf 3//3 4//3 5//3\nf 4//4 1//4 5//4\nf 1 4 3 2\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool model_written = [] {
    facet::fuzz::write_file("m.obj", reinterpret_cast<const std::uint8_t*>(kPyramidObj), sizeof kPyramidObj - 1);
    return true;
  }();
  (void)model_written;
  const std::string path = facet::fuzz::write_file("scene.json", data, size);
  facet::Scene scene;
  if (!facet::io::load_scene_file(path, scene, /*divs_override=*/3).ok()) return 0;
  facet::fuzz::render_both(scene, size > 0 ? data[size - 1] : 0);
  return 0;
}
