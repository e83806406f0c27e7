#include "scene_source.hpp"

#include <charconv>
#include <filesystem>
#include <system_error>

#include "base/message_text.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/io.hpp"

namespace facet::cli {
namespace {

std::string builtin_list() {
  std::string list;
  for (std::string_view builtin : builtin_scene_names()) {
    if (!list.empty()) list += ", ";
    list += builtin;
  }
  return list;
}

bool parse_side(std::string_view text, int& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && out >= 1 && out <= kMaxCanvasSide;
}

}  // namespace

bool is_builtin_scene(const std::string& name) {
  for (std::string_view builtin : builtin_scene_names())
    if (builtin == name) return true;
  return false;
}

bool parse_size(const std::string& text, int& width, int& height) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  return parse_side(std::string_view(text).substr(0, x), width) &&
         parse_side(std::string_view(text).substr(x + 1), height);
}

void add_scene_options(CLI::App& app, SceneOptions& options) {
  app.add_option("--scene", options.scene,
                 "a built-in scene (" + builtin_list() + "), else a JSON scene file")
      ->type_name("NAME|FILE")
      ->capture_default_str();
  options.divs_option =
      app.add_option("--divs", options.divs,
                     "sphere tessellation, 3..4096 (2 N^2 triangles a sphere); given for "
                     "a scene file: replaces every sphere primitive's divs")
          ->type_name("N")
          ->capture_default_str()
          ->check(CLI::Range(3, 4096).description(""));
  app.add_option("--rings", options.rings,
                 "built-in spheres' mesh: y (the book's rings, even in y), angle (rings even in latitude) or "
                 "icosphere (a geodesic sphere of about as many triangles as --divs gives the rings)")
      ->type_name("y|angle|icosphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "angle", "icosphere"}).description(""));
  app.add_option("--floor-divs", options.floor_divs,
                 "the spheres scene's floor as an N x N grid of quads (1 = the book's two triangles), 1..1024")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024).description(""));
  app.add_option("--size", options.size, "canvas size (default: the scene's own, 600x600 for the built-ins)")
      ->type_name("WxH")
      ->check([](const std::string& text) -> std::string {
        int w = 0, h = 0;
        if (parse_size(text, w, h)) return {};
        return "bad size '" + text + "': expected WxH with W and H in 1.." +
               std::to_string(kMaxCanvasSide) + ", e.g. 600x600";
      }, "");
}

std::optional<SphereRings> parse_rings(const std::string& name) {
  if (name == "y") return SphereRings::even_in_y;
  if (name == "angle") return SphereRings::even_in_angle;
  if (name == "icosphere") return SphereRings::icosphere;
  return std::nullopt;
}

const char* rings_name(SphereRings rings) {
  switch (rings) {
    case SphereRings::even_in_y: return "y";
    case SphereRings::even_in_angle: return "angle";
    case SphereRings::icosphere: return "icosphere";
  }
  return "y";
}

Status resolve_scene(const SceneOptions& options, Scene& out) {
  BuiltinSceneOptions tessellation;
  tessellation.divs = options.divs;
  tessellation.rings = parse_rings(options.rings).value_or(SphereRings::even_in_y);  // the option's check accepted it
  tessellation.floor_divs = options.floor_divs;
  return build_scene(options.scene, tessellation, options.divs_option->count() > 0, options.size, out);
}

Status build_scene(const std::string& name, const BuiltinSceneOptions& tessellation, bool override_file_divs,
                   const std::string& size, Scene& out) {
  Scene scene;
  if (is_builtin_scene(name)) {
    if (Status s = make_builtin_scene(name, tessellation, scene); !s.ok()) return s;
  } else {
    std::error_code ec;
    const std::filesystem::file_status file = std::filesystem::status(name, ec);
    if (!std::filesystem::is_regular_file(file)) {
      const char* what = !std::filesystem::exists(file)            ? "no such file"
                         : std::filesystem::is_directory(file)     ? "a directory, not a file"
                         : std::filesystem::is_character_file(file) ? "a character device, not a regular file"
                         : std::filesystem::is_block_file(file)    ? "a block device, not a regular file"
                         : std::filesystem::is_fifo(file)          ? "a pipe, not a regular file"
                                                                   : "not a regular file";
      return Status::error(StatusCode::invalid_argument, "unknown scene '" + abbreviated(name) +
                                                             "': not a built-in scene (" + builtin_list() + ") and " +
                                                             what);
    }
    if (tessellation.rings != SphereRings::even_in_y || tessellation.floor_divs != 1)
      return Status::error(StatusCode::invalid_argument, "scene file '" + abbreviated(name) +
                                                             "': --rings and --floor-divs apply to built-in scenes only");
    if (Status s = io::load_scene_file(name, scene, override_file_divs ? tessellation.divs : 0); !s.ok()) return s;
  }
  if (!size.empty() && !parse_size(size, scene.width, scene.height))
    return Status::error(StatusCode::invalid_argument, "bad --size '" + size + "'");
  if (scene.width > kMaxCanvasSide || scene.height > kMaxCanvasSide)
    return Status::error(StatusCode::invalid_argument,
                         "canvas " + std::to_string(scene.width) + "x" +
                             std::to_string(scene.height) + " is larger than " +
                             std::to_string(kMaxCanvasSide) + " on a side");
  if (Status s = validate(scene); !s.ok()) return s;
  out = std::move(scene);
  return Status::success();
}

}  // namespace facet::cli
