#include "scene_source.hpp"

#include <charconv>
#include <filesystem>
#include <system_error>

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
  app.add_option("--size", options.size, "canvas size (default: the scene's own, 600x600 for the built-ins)")
      ->type_name("WxH")
      ->check([](const std::string& text) -> std::string {
        int w = 0, h = 0;
        if (parse_size(text, w, h)) return {};
        return "bad size '" + text + "': expected WxH with W and H in 1.." +
               std::to_string(kMaxCanvasSide) + ", e.g. 600x600";
      }, "");
}

Status resolve_scene(const SceneOptions& options, Scene& out) {
  return build_scene(options.scene, options.divs, options.divs_option->count() > 0, options.size, out);
}

Status build_scene(const std::string& name, int divs, bool override_file_divs, const std::string& size, Scene& out) {
  Scene scene;
  if (is_builtin_scene(name)) {
    if (Status s = make_builtin_scene(name, divs, scene); !s.ok()) return s;
  } else {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(name, ec))
      return Status::error(StatusCode::invalid_argument,
                           "unknown scene '" + name + "': not a built-in scene (" + builtin_list() + ") and no such file");
    if (Status s = io::load_scene_file(name, scene, override_file_divs ? divs : 0); !s.ok()) return s;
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
