// `--scene NAME|FILE`, `--divs N` and `--size WxH`: the options every rendering command
// shares, and how they become a Scene and a canvas size.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "facet/builtin_scenes.hpp"
#include "facet/scene.hpp"

namespace facet::cli {

struct SceneOptions {
  std::string scene = "spheres";  // a built-in name, else a path to a JSON scene file
  int divs = 15;                  // sphere tessellation of the built-ins
  std::string size;               // "WxH"; empty: the scene's own canvas
  std::string rings = "y";        // the built-ins' sphere mesh: y (the book's rings), angle or icosphere
  int floor_divs = 1;             // the `spheres` floor as an N x N grid
  CLI::Option* divs_option = nullptr;
};

// "y" -> even_in_y, "angle" -> even_in_angle, "icosphere" -> icosphere; nothing for another name.
std::optional<SphereRings> parse_rings(const std::string& name);
const char* rings_name(SphereRings rings);

// Adds --scene, --divs and --size to `app`, with their checks (a malformed --size or an
// out-of-range --divs is a CLI11 validation error, reported before anything runs).
void add_scene_options(CLI::App& app, SceneOptions& options);

// True for a name make_builtin_scene accepts.
bool is_builtin_scene(const std::string& name);

// Parses "WxH" with W and H in [1, kMaxCanvasSide]. Returns false on anything else.
constexpr int kMaxCanvasSide = 8192;
bool parse_size(const std::string& text, int& width, int& height);

// Builds the scene: a built-in name (make_builtin_scene with --divs, default 15) wins;
// otherwise `scene` is a file loaded with facet::io::load_scene_file, where --divs, only
// when given, overrides every sphere primitive's divs. Then applies --size to the canvas
// and validates the result. Errors: invalid_argument (unknown name and no such file, a
// canvas beyond kMaxCanvasSide), parse_error / invalid_scene / io_error from the loader.
Status resolve_scene(const SceneOptions& options, Scene& out);

// The same for a scene named by value: `tessellation` builds a built-in; of it, a scene
// file takes only divs (for its sphere primitives), and only when `override_file_divs`;
// other rings or floor divs with a file are invalid_argument. `size` "" keeps the canvas.
Status build_scene(const std::string& name, const BuiltinSceneOptions& tessellation, bool override_file_divs,
                   const std::string& size, Scene& out);

}  // namespace facet::cli
