// facet_viewer under a virtual X server (xvfb-run): its scripted input changes mode, divs,
// camera and light, and its screenshot is `facet render` of the view it reports, pixel
// for pixel outside the status box (README.md, "An interactive viewer").
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "facet/io.hpp"
#include "support/run_program.hpp"

using namespace facet;
using namespace facet::test;

namespace {

// SDL's X11 and video-driver libraries keep allocations past exit, which LeakSanitizer
// (CI's ASan stage) would report as the viewer's; the rest of ASan and UBSan stay on.
// SDL's software renderer, so that the test does not depend on the X server's OpenGL (Mesa
// under Xvfb, JIT-compiled, slow to start under a sanitizer); the texture upload and the
// read-back are the same calls either way.
const std::string kSetup =
    "export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 SDL_VIDEODRIVER=x11 SDL_RENDER_DRIVER=software";

std::string viewer(const std::string& args) { return std::string("-a '") + FACET_VIEWER + "' " + args; }

// Runs the scripted viewer on `scene_name` and checks its screenshot against `facet render`
// of the view it reports; `min_lit` is the share of pixels that must show the scene.
void check_screenshot(const std::string& scene_name, double min_lit) {
  INFO(scene_name);
  TempFolder folder("viewer");
  const ProgramRun run = run_program(
      folder, FACET_XVFB_RUN,
      viewer("--scene " + scene_name + " --size 320x240 --divs 15 --screenshot shot.png --frames 8"), kSetup);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json state = nlohmann::json::parse(run.out);
  // The script played out: Gouraud then Phong, divs 15 -> 30, the camera orbited off the
  // scene's, the light dragged left and down.
  nlohmann::json scene = nlohmann::json::parse(slurp(FACET_SOURCE_DIR "/scenes/" + scene_name + ".json"));
  CHECK(state["shading"] == "phong");
  CHECK(state["divs"] == 30);
  CHECK(state["rings"] == "y");
  CHECK(state["camera"]["position"] !=
        scene.value("camera", nlohmann::json::object()).value("position", nlohmann::json()));
  CHECK(state["camera"]["orientation"][0][0].get<double>() < 0.999);
  int point_lights = 0;
  for (auto& light : scene["lights"])
    if (light["type"] == "point" && point_lights++ == 0) {
      CHECK(state["point_light"][0].get<double>() < light["position"][0].get<double>());
      CHECK(state["point_light"][1].get<double>() < light["position"][1].get<double>());
      light["position"] = state["point_light"];
    }
  REQUIRE(point_lights == 1);
  // close-light's marker sphere follows the light; the spheres scene has none.
  const int marker = state["light_marker"];
  CHECK(marker == (scene_name == "close-light" ? 1 : -1));
  if (marker >= 0) scene["instances"][std::size_t(marker)]["position"] = state["point_light"];

  io::Image shot;
  REQUIRE(io::read_png(folder / "shot.png", shot).ok());
  REQUIRE(shot.width == 320);
  REQUIRE(shot.height == 240);
  // Not blank: enough of the frame is scene.
  int lit = 0;
  for (std::size_t i = 0; i < shot.rgba.size(); i += 4) lit += shot.rgba[i] + shot.rgba[i + 1] + shot.rgba[i + 2] > 0;
  CHECK(lit > min_lit * 320 * 240);

  // The same view through the command line: the scene's file with the reported camera
  // and light.
  scene["camera"] = {{"position", state["camera"]["position"]}, {"orientation", state["camera"]["orientation"]}};
  {
    std::ofstream out(folder / "view.json");
    out << scene.dump(1);
  }
  const ProgramRun render = run_program(
      folder, FACET_CLI, "render --scene view.json --divs 30 --shading phong --size 320x240 --opaque --out ref.png");
  INFO(render.err);
  REQUIRE(render.exit_code == 0);
  io::Image ref;
  REQUIRE(io::read_png(folder / "ref.png", ref).ok());
  REQUIRE(ref.rgba.size() == shot.rgba.size());

  // Equal outside the status box; inside it the status text differs from the scene.
  const int box_w = state["status_box"][2], box_h = state["status_box"][3];
  CHECK(box_w > 0);
  CHECK(box_h > 0);
  int differ_outside = 0, differ_inside = 0, white_inside = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const std::size_t i = 4 * (std::size_t(y) * 320 + x);
      const bool differ =
          shot.rgba[i] != ref.rgba[i] || shot.rgba[i + 1] != ref.rgba[i + 1] || shot.rgba[i + 2] != ref.rgba[i + 2];
      if (x < box_w && y < box_h) {
        differ_inside += differ;
        white_inside += shot.rgba[i] == 255 && shot.rgba[i + 1] == 255 && shot.rgba[i + 2] == 255;
      } else {
        differ_outside += differ;
      }
    }
  CHECK(differ_outside == 0);
  CHECK(differ_inside > 0);
  CHECK(white_inside > 50);  // the status line's glyphs
}

}  // namespace

TEST_CASE("the viewer's screenshot after scripted input equals facet render of the same view") {
  check_screenshot("spheres", 1.0 / 3);
  check_screenshot("close-light", 1.0 / 50);
}

TEST_CASE("the viewer refuses bad options with a message") {
  TempFolder folder("viewer");
  const ProgramRun size = run_program(folder, FACET_VIEWER, "--size 10x10000 --screenshot s.png");
  CHECK(size.exit_code == 1);
  CHECK(contains(size.err, "bad --size '10x10000'"));
  const ProgramRun scene = run_program(folder, FACET_VIEWER, "--scene nowhere --screenshot s.png");
  CHECK(scene.exit_code == 2);
  const ProgramRun frames = run_program(folder, FACET_VIEWER, "--frames 3");
  CHECK(frames.exit_code == 2);
  CHECK(contains(frames.err, "--screenshot"));
  CHECK(!std::filesystem::exists(folder.path / "s.png"));
}
