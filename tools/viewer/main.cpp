// facet_viewer: an interactive window on facet's built-in scenes, and the example of
// embedding the library in an application (README.md, "An interactive viewer").
//
// What an embedder does, in order: one Renderer created for the window's size; one
// staging buffer the frames are rendered into (a ColorView over it), streamed to an SDL
// texture with SDL_UpdateTexture; between frames, the scene rebuilt when divs or the mesh
// change, with Renderer::reserve() when it needs a larger bin budget. A frame allocates
// nothing: the scene's camera and light are written in place and render() reuses its memory.
#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "controls.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/facet.hpp"
#include "facet/io.hpp"
#include "script.hpp"
#include "tiny_font.hpp"

namespace {

using namespace facet;
using namespace facet::viewer;

struct Options {
  std::string scene = "spheres";
  std::string size = "600x600";
  std::string shading = "phong";
  int divs = 15;
  std::string rings = "y";
  int threads = 0;
  std::string screenshot;
  int frames = kScriptFrames + 1;
};

int fail(const std::string& what) {
  std::fprintf(stderr, "facet_viewer: %s\n", what.c_str());
  return 1;
}

bool parse_size(const std::string& text, int& w, int& h) {
  char extra = 0;
  return std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &extra) == 2 && w >= 16 && h >= 16 && w <= kMaxFramebufferSize &&
         h <= kMaxFramebufferSize;
}

const char* rings_name(SphereRings r) {
  return r == SphereRings::even_in_y ? "Y" : r == SphereRings::even_in_angle ? "ANGLE" : "ICOSPHERE";
}

// The status box in the top-left corner: where the text goes, so that a test can leave it
// out when it compares a screenshot with `facet render`.
constexpr int kTextScale = 2, kPad = 4, kLineGap = 4;
constexpr int kBoxChars = 24;
int box_width() { return 2 * kPad + text_width(std::string(kBoxChars, '0'), kTextScale); }
int box_height() { return 2 * kPad + 2 * text_height(kTextScale) + kLineGap; }

void draw_status(const ColorView& view, const ViewState& s, double ms) {
  char line1[64], line2[64];
  std::snprintf(line1, sizeof line1, "%s DIVS %d %s",
                s.shading == Shading::flat      ? "FLAT"
                : s.shading == Shading::gouraud ? "GOURAUD"
                                                : "PHONG",
                s.tessellation.divs, rings_name(s.tessellation.rings));
  std::snprintf(line2, sizeof line2, "%.2f MS", ms);
  darken(view, 0, 0, box_width(), box_height());
  draw_text(view, kPad, kPad, kTextScale, line1, 255, 255, 255);
  draw_text(view, kPad, kPad + text_height(kTextScale) + kLineGap, kTextScale, line2, 255, 255, 255);
}

std::size_t triangles_of(const Scene& scene) {
  std::size_t n = 0;
  for (const Instance& i : scene.instances) n += scene.models[i.model].triangles.size();
  return n;
}

// A bin budget that holds the scene's Phong records (140 B a triangle, and an eighth more
// for the bins) without a flush, between the default 64 MiB and 1 GiB.
std::size_t budget_for(const Scene& scene) {
  const std::size_t bytes = triangles_of(scene) * 140 * 8 / 7;
  return std::clamp(bytes, std::size_t(64) << 20, std::size_t(1) << 30);
}

int first_point_light(const Scene& scene) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type == LightType::point) return int(i);
  return -1;
}

// The instance that marks the light (close-light's small sphere): the one placed exactly
// at the light's position, or -1. It moves with the light.
int light_marker(const Scene& scene, int light) {
  if (light < 0) return -1;
  const Vec3 p = scene.lights[std::size_t(light)].vector;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Vec3 q = scene.instances[i].position;
    if (q.x == p.x && q.y == p.y && q.z == p.z) return int(i);
  }
  return -1;
}

struct Indices {
  int light = -1;   // the scene's first point light, which the mouse moves
  int marker = -1;  // light_marker()
};

Indices indices_of(const Scene& scene) {
  Indices i;
  i.light = first_point_light(scene);
  i.marker = light_marker(scene, i.light);
  return i;
}

// The camera and light of the state, written into the scene in place (no allocation).
void apply_view(const ViewState& s, Indices at, Scene& scene) {
  scene.camera = camera_of(s.orbit);
  const Vec3 light{float(s.light.x), float(s.light.y), float(s.light.z)};
  if (at.light >= 0) scene.lights[std::size_t(at.light)].vector = light;
  if (at.marker >= 0) scene.instances[std::size_t(at.marker)].position = light;
}

// The looked-at point of a built-in scene: its spheres' mean distance along the view.
double orbit_distance(const Scene& scene) {
  const Mat3& m = scene.camera.orientation;
  double sum = 0;
  int n = 0;
  for (const Instance& i : scene.instances) {
    if (!i.analytic_sphere) continue;
    sum += (i.position.x - scene.camera.position.x) * m.row[0].z +
           (i.position.y - scene.camera.position.y) * m.row[1].z +
           (i.position.z - scene.camera.position.z) * m.row[2].z;
    ++n;
  }
  return n > 0 && sum / n > 1.5 ? sum / n : 5.0;
}

void print_state(const Options& o, const ViewState& s, const Scene& scene, Indices at, int width, int height) {
  const Camera& c = scene.camera;
  const Mat3& m = c.orientation;
  std::printf(
      "{\"screenshot\": \"%s\", \"width\": %d, \"height\": %d, \"frames\": %d, \"scene\": \"%s\", "
      "\"shading\": \"%s\", \"divs\": %d, \"rings\": \"%s\",\n",
      o.screenshot.c_str(), width, height, o.frames, o.scene.c_str(), to_string(s.shading), s.tessellation.divs,
      s.tessellation.rings == SphereRings::even_in_y       ? "y"
      : s.tessellation.rings == SphereRings::even_in_angle ? "angle"
                                                           : "icosphere");
  std::printf(
      " \"camera\": {\"position\": [%.9g, %.9g, %.9g], \"orientation\": [[%.9g, %.9g, %.9g], [%.9g, %.9g, "
      "%.9g], [%.9g, %.9g, %.9g]]},\n",
      c.position.x, c.position.y, c.position.z, m.row[0].x, m.row[0].y, m.row[0].z, m.row[1].x, m.row[1].y, m.row[1].z,
      m.row[2].x, m.row[2].y, m.row[2].z);
  const Vec3 p = at.light >= 0 ? scene.lights[std::size_t(at.light)].vector : Vec3{};
  std::printf(" \"point_light\": [%.9g, %.9g, %.9g], \"light_marker\": %d, \"status_box\": [0, 0, %d, %d]}\n", p.x, p.y,
              p.z, at.marker, std::min(box_width(), width), std::min(box_height(), height));
}

int run(const Options& o) {
  int width = 0, height = 0;
  if (!parse_size(o.size, width, height)) return fail("bad --size '" + o.size + "': expected WxH, 16..8192 each");
  ViewState state;
  state.width = width;
  state.shading = *parse_shading(o.shading);  // the option's check accepted it
  state.tessellation.divs = o.divs;
  state.tessellation.rings = o.rings == "angle"       ? SphereRings::even_in_angle
                             : o.rings == "icosphere" ? SphereRings::icosphere
                                                      : SphereRings::even_in_y;
  Scene scene;
  if (Status s = make_builtin_scene(o.scene, state.tessellation, scene); !s.ok()) return fail(std::string(s.message));
  state.orbit = orbit_from(scene.camera, orbit_distance(scene));
  Indices at = indices_of(scene);
  if (at.light >= 0) {
    const Vec3 p = scene.lights[std::size_t(at.light)].vector;
    state.light = {p.x, p.y, p.z};
  }

  RendererSettings settings;
  settings.max_width = width, settings.max_height = height, settings.threads = o.threads;
  settings.bin_budget_bytes = budget_for(scene);
  std::unique_ptr<Renderer> renderer;
  if (Status s = Renderer::create(settings, renderer); !s.ok())
    return fail("cannot create the renderer: " + std::string(s.message));
  std::vector<std::uint8_t> staging(std::size_t(width) * height * 4);
  const ColorView view{staging.data(), width, height, std::ptrdiff_t(width) * 4};

  SDL_SetMainReady();
  if (SDL_Init(SDL_INIT_VIDEO) != 0) return fail(std::string("cannot start SDL video: ") + SDL_GetError());
  struct SdlQuit {
    ~SdlQuit() { SDL_Quit(); }
  } sdl_quit;
  const bool scripted = !o.screenshot.empty();
  SDL_Window* window =
      SDL_CreateWindow("facet viewer", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, width, height, 0);
  if (!window) return fail(std::string("cannot open a window: ") + SDL_GetError());
  SDL_Renderer* sdl = SDL_CreateRenderer(window, -1, scripted ? 0 : SDL_RENDERER_PRESENTVSYNC);
  if (!sdl) return fail(std::string("cannot create an SDL renderer: ") + SDL_GetError());
  // RGBA32 is R, G, B, A bytes in memory whatever the endianness: facet's ColorView layout.
  SDL_Texture* texture = SDL_CreateTexture(sdl, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING, width, height);
  if (!texture) return fail(std::string("cannot create a texture: ") + SDL_GetError());

  // The screenshot is read back from the window's renderer after the texture is drawn,
  // so it shows what the streaming path put on screen; its buffer is made once, here.
  io::Image image;
  if (scripted) image.width = width, image.height = height, image.rgba.resize(staging.size());
  auto last_title = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  for (int frame = 0; !state.quit; ++frame) {
    if (scripted && !push_scripted_events(frame)) return fail(std::string("cannot queue input: ") + SDL_GetError());
    SDL_Event event;
    while (SDL_PollEvent(&event)) handle_event(event, state);
    if (state.quit) break;
    if (state.scene_changed) {  // between frames: the only place the viewer allocates
      state.scene_changed = false;
      if (Status s = make_builtin_scene(o.scene, state.tessellation, scene); !s.ok())
        return fail(std::string(s.message));
      at = indices_of(scene);
      if (const std::size_t budget = budget_for(scene); budget > settings.bin_budget_bytes) {
        settings.bin_budget_bytes = budget;
        if (Status s = renderer->reserve(settings); !s.ok())
          return fail("cannot grow the renderer: " + std::string(s.message));
      }
    }
    apply_view(state, at, scene);
    const auto start = std::chrono::steady_clock::now();
    if (Status s = renderer->render(scene, state.shading, view); !s.ok())
      return fail("render: " + std::string(s.message));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    draw_status(view, state, ms);
    if (SDL_UpdateTexture(texture, nullptr, staging.data(), width * 4) != 0 ||
        SDL_RenderCopy(sdl, texture, nullptr, nullptr) != 0)
      return fail(std::string("cannot show the frame: ") + SDL_GetError());
    if (scripted && frame + 1 == o.frames &&
        SDL_RenderReadPixels(sdl, nullptr, SDL_PIXELFORMAT_RGBA32, image.rgba.data(), width * 4) != 0)
      return fail(std::string("cannot read the window back: ") + SDL_GetError());
    SDL_RenderPresent(sdl);
    if (const auto now = std::chrono::steady_clock::now(); now - last_title > std::chrono::milliseconds(500)) {
      char title[96];
      std::snprintf(title, sizeof title, "facet viewer: %s, divs %d, %.2f ms", to_string(state.shading),
                    state.tessellation.divs, ms);
      SDL_SetWindowTitle(window, title);
      last_title = now;
    }
    if (scripted && frame + 1 == o.frames) {
      if (Status s = io::write_png(o.screenshot, image); !s.ok()) return fail(std::string(s.message));
      print_state(o, state, scene, at, width, height);
      break;
    }
  }
  SDL_DestroyTexture(texture);
  SDL_DestroyRenderer(sdl);
  SDL_DestroyWindow(window);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{std::string("facet_viewer: facet's built-in scenes in a window, rendered on the CPU.\n") +
               kControlsHelp};
  app.add_option("--scene", o.scene, "spheres, shading or close-light")
      ->capture_default_str()
      ->check(CLI::IsMember({"spheres", "shading", "close-light"}).description(""));
  app.add_option("--size", o.size, "window size WxH")->capture_default_str();
  app.add_option("--shading", o.shading, "flat, gouraud or phong")
      ->capture_default_str()
      ->check(CLI::IsMember({"flat", "gouraud", "phong"}).description(""));
  app.add_option("--divs", o.divs, "sphere tessellation, 3..4096")->capture_default_str()->check(CLI::Range(3, 4096));
  app.add_option("--rings", o.rings, "sphere mesh: y, angle or icosphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "angle", "icosphere"}).description(""));
  app.add_option("--threads", o.threads, "render threads, 0 = all cores")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
  auto* shot = app.add_option("--screenshot", o.screenshot,
                              "play the scripted input (tools/viewer/script.hpp) for --frames frames, write the last "
                              "one to this PNG, print the view as JSON and exit");
  app.add_option("--frames", o.frames, "frames to render with --screenshot")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000))
      ->needs(shot);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }
  return run(o);
}
