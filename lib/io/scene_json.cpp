// load_scene_file: the JSON scene format of docs/scene-format.md, read into a Scene.
#include <cmath>
#include <filesystem>
#include <cctype>
#include <unordered_map>

#include "base/message_text.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/io.hpp"
#include "io/file_bytes.hpp"
#include "io/json_fields.hpp"

namespace facet::io {
namespace {

constexpr int kDefaultDivs = 15;
constexpr int kMinDivs = 3, kMaxDivs = 4096;  // as make_builtin_scene
constexpr int kMaxCanvas = 8192;  // kMaxFramebufferSize: no renderer takes a larger view
constexpr std::size_t kMaxListedModels = 8;  // names an unknown-model message lists

class SceneReader {
 public:
  SceneReader(const JsonFields& json, std::filesystem::path folder, int divs_override)
      : j_(json), folder_(std::move(folder)), divs_override_(divs_override) {}

  void read(Scene& s) {
    const JsonNode root = j_.root();
    j_.check_keys(root, {"canvas", "background", "camera", "lights", "models", "instances"}, "the scene");
    read_canvas(j_.require(root, "canvas", "the scene"), s);
    if (auto bg = j_.find(root, "background")) s.background = j_.color(*bg);
    if (auto cam = j_.find(root, "camera")) read_camera(*cam, s.camera);
    const auto lights = j_.elements(j_.require(root, "lights", "the scene"));
    for (std::size_t i = 0; i < lights.size(); ++i) s.lights.push_back(read_light(lights[i], i));
    const auto models = j_.elements(j_.require(root, "models", "the scene"));
    for (std::size_t i = 0; i < models.size(); ++i) s.models.push_back(read_model(models[i], i));
    const auto instances = j_.elements(j_.require(root, "instances", "the scene"));
    for (std::size_t i = 0; i < instances.size(); ++i)
      s.instances.push_back(read_instance(instances[i], i));
  }

  // JSON location of the element a facet::validate() message names ("model 0 'cube':
  // normal 2 is zero", "instance 1: ...", "light 0: ...", "camera: ...").
  std::string pointer_for_validation_message(const std::string& message) const {
    for (const std::string kind : {"model", "instance", "light"}) {
      if (message.rfind(kind + " ", 0) != 0) continue;
      const std::size_t first = kind.size() + 1;
      std::size_t last = first;
      while (last < message.size() && std::isdigit(static_cast<unsigned char>(message[last]))) ++last;
      if (last == first) break;
      const std::string index = message.substr(first, last - first);
      const std::string pointer = "/" + kind + "s/" + index;
      const std::size_t mi = std::stoul(index);
      if (kind != "model" || mi >= explicit_model_.size() || !explicit_model_[mi]) return pointer;
      // "model 0 'cube': normal 2 is zero" -> "/models/0/normals/2"
      const std::string head = "model " + index + " '" + abbreviated(model_names_[mi]) + "': ";
      for (const auto& [word, key] : {std::pair<std::string, std::string>{"position ", "/vertices/"},
                                      {"normal ", "/normals/"}}) {
        if (message.compare(0, head.size() + word.size(), head + word) != 0) continue;
        const std::size_t digits = head.size() + word.size();
        std::size_t end = digits;
        while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
        if (end > digits) return pointer + key + message.substr(digits, end - digits);
      }
      return pointer;
    }
    if (message.rfind("camera", 0) == 0) return "/camera";
    if (message.rfind("canvas", 0) == 0) return "/canvas";
    return "";
  }

 private:
  void read_canvas(const JsonNode& node, Scene& s) {
    j_.check_keys(node, {"width", "height"}, "the canvas");
    s.width = j_.integer(j_.require(node, "width", "the canvas"), 1, kMaxCanvas);
    s.height = j_.integer(j_.require(node, "height", "the canvas"), 1, kMaxCanvas);
  }

  // "rotation_y": degrees about y (the book's MakeOYRotationMatrix), or "orientation":
  // a full matrix; at most one of them. Identity when neither is given.
  Mat3 read_orientation(const JsonNode& object, const std::string& owner) {
    const auto degrees = j_.find(object, "rotation_y");
    const auto matrix = j_.find(object, "orientation");
    if (degrees && matrix)
      j_.fail_at_key(*matrix, "give either 'rotation_y' or 'orientation' in " + owner + ", not both");
    if (degrees) return rotation_y(j_.number(*degrees));
    if (matrix) return j_.mat3(*matrix);
    return Mat3{};
  }

  void read_camera(const JsonNode& node, Camera& cam) {
    j_.check_keys(node, {"position", "rotation_y", "orientation"}, "the camera");
    if (auto p = j_.find(node, "position")) cam.position = j_.vec3(*p);
    cam.orientation = read_orientation(node, "the camera");
  }

  Light read_light(const JsonNode& node, std::size_t i) {
    const std::string owner = "light " + std::to_string(i);
    j_.expect_object(node);
    const JsonNode type = j_.require(node, "type", owner);
    const std::string name = j_.string(type);
    Light l;
    if (name == "ambient") {
      l.type = LightType::ambient;
      j_.check_keys(node, {"type", "intensity"}, owner + " (ambient)");
    } else if (name == "point") {
      l.type = LightType::point;
      j_.check_keys(node, {"type", "intensity", "position"}, owner + " (point)");
      l.vector = j_.vec3(j_.require(node, "position", owner));
    } else if (name == "directional") {
      l.type = LightType::directional;
      j_.check_keys(node, {"type", "intensity", "direction"}, owner + " (directional)");
      const JsonNode dir = j_.require(node, "direction", owner);
      l.vector = j_.vec3(dir);
      if (l.vector.x == 0 && l.vector.y == 0 && l.vector.z == 0)
        j_.fail(dir, "'direction' of " + owner + " is zero");
    } else {
      j_.fail(type, "unknown light type '" + abbreviated(name) + "' in " + owner +
                        " (expected ambient, point or directional)");
    }
    const JsonNode intensity = j_.require(node, "intensity", owner);
    l.intensity = j_.number(intensity);
    if (l.intensity < 0) j_.fail(intensity, "'intensity' of " + owner + " is negative");
    return l;
  }

  Model read_model(const JsonNode& node, std::size_t i) {
    j_.expect_object(node);
    const JsonNode name_node = j_.require(node, "name", "model " + std::to_string(i));
    const std::string name = j_.string(name_node);
    if (const auto [it, fresh] = model_index_.emplace(name, std::uint32_t(i)); !fresh)
      j_.fail(name_node, "duplicate model name '" + abbreviated(name) + "' (models " + std::to_string(it->second) +
                             " and " + std::to_string(i) + ")");
    model_names_.push_back(name);
    const std::string owner = "model '" + abbreviated(name) + "'";
    const int kinds = int(node.value->contains("vertices")) + int(node.value->contains("obj")) +
                      int(node.value->contains("sphere"));
    if (kinds != 1)
      j_.fail(node, owner + " must have exactly one of 'vertices', 'obj' or 'sphere'");
    explicit_model_.push_back(node.value->contains("vertices"));
    sphere_model_.push_back(node.value->contains("sphere"));
    Model m;
    if (node.value->contains("vertices")) m = read_explicit_model(node, owner);
    else if (node.value->contains("obj")) m = read_obj_model(node, owner);
    else m = read_sphere_model(node, owner);
    m.name = name;
    return m;
  }

  // The book's notation: positions, normals, and triangles naming a position and a
  // normal for each corner.
  Model read_explicit_model(const JsonNode& node, const std::string& owner) {
    j_.check_keys(node, {"name", "vertices", "normals", "triangles"}, owner);
    Model m;
    for (const JsonNode& v : j_.elements(j_.require(node, "vertices", owner))) m.positions.push_back(j_.vec3(v));
    for (const JsonNode& n : j_.elements(j_.require(node, "normals", owner))) m.normals.push_back(j_.vec3(n));
    const auto triangles = j_.elements(j_.require(node, "triangles", owner));
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const std::string tri_owner = "triangle " + std::to_string(t) + " of " + owner;
      const JsonNode& tri = triangles[t];
      j_.check_keys(tri, {"vertices", "normals", "color"}, tri_owner);
      Triangle out{};
      read_corner_indices(j_.require(tri, "vertices", tri_owner), m.positions.size(), "vertex",
                          "vertices", tri_owner, out.position);
      read_corner_indices(j_.require(tri, "normals", tri_owner), m.normals.size(), "normal",
                          "normals", tri_owner, out.normal);
      out.color = j_.color(j_.require(tri, "color", tri_owner));
      m.triangles.push_back(out);
    }
    compute_bounds(m);
    return m;
  }

  void read_corner_indices(const JsonNode& node, std::size_t count, const char* noun,
                           const char* plural, const std::string& owner, std::uint32_t out[3]) {
    const auto e = j_.elements(node, "an array of 3 indices");
    if (e.size() != 3)
      j_.fail(node, "expected an array of 3 indices for " + describe_pointer(node.pointer) + " of " +
                        owner + ", got " + std::to_string(e.size()) + " elements");
    for (int c = 0; c < 3; ++c) {
      out[c] = j_.index(e[c]);
      if (out[c] >= count)
        j_.fail(e[c], owner + ": " + noun + " index " + std::to_string(out[c]) +
                          " out of range (model has " + std::to_string(count) + " " + plural + ")");
    }
  }

  Model read_obj_model(const JsonNode& node, const std::string& owner) {
    j_.check_keys(node, {"name", "obj", "normals", "color"}, owner);
    const JsonNode file = j_.require(node, "obj", owner);
    const std::filesystem::path relative = j_.string(file);
    const std::filesystem::path resolved = relative.is_absolute() ? relative : folder_ / relative;
    ObjNormals mode = ObjNormals::from_file;
    if (auto n = j_.find(node, "normals")) {
      const std::string s = j_.string(*n);
      if (s == "file") mode = ObjNormals::from_file;
      else if (s == "flat") mode = ObjNormals::flat;
      else if (s == "smooth") mode = ObjNormals::smooth;
      else
        j_.fail(*n, "expected \"file\", \"flat\" or \"smooth\" for 'normals' of " + owner + ", got \"" +
                        abbreviated(s) + "\"");
    }
    const Color8 color = j_.color(j_.require(node, "color", owner));
    Model m;
    if (Status st = load_obj(resolved.string(), mode, color, m); !st.ok())
      j_.fail(file, std::string(st.message), st.code);
    return m;
  }

  Model read_sphere_model(const JsonNode& node, const std::string& owner) {
    j_.check_keys(node, {"name", "sphere"}, owner);
    const JsonNode sphere = j_.require(node, "sphere", owner);
    j_.check_keys(sphere, {"divs", "color"}, "the sphere of " + owner);
    int divs = kDefaultDivs;
    if (auto d = j_.find(sphere, "divs")) divs = j_.integer(*d, kMinDivs, kMaxDivs);
    if (divs_override_ > 0) divs = divs_override_;
    return make_sphere(divs, j_.color(j_.require(sphere, "color", "the sphere of " + owner)));
  }

  Instance read_instance(const JsonNode& node, std::size_t i) {
    const std::string owner = "instance " + std::to_string(i);
    j_.check_keys(node, {"model", "position", "rotation_y", "orientation", "scale", "specular", "reflective"},
                  owner);
    Instance in;
    const JsonNode model = j_.require(node, "model", owner);
    const std::string name = j_.string(model);
    const auto it = model_index_.find(name);
    if (it == model_index_.end()) {
      std::string known;
      for (std::size_t k = 0; k < model_names_.size() && k < kMaxListedModels; ++k)
        known += (known.empty() ? "" : ", ") + abbreviated(model_names_[k]);
      if (model_names_.size() > kMaxListedModels)
        known += " and " + std::to_string(model_names_.size() - kMaxListedModels) + " more";
      j_.fail(model, "unknown model '" + abbreviated(name) + "' in " + owner + " (models: " +
                         (known.empty() ? "none" : known) + ")");
    }
    in.model = it->second;
    in.analytic_sphere = sphere_model_[in.model];
    in.position = j_.vec3(j_.require(node, "position", owner));
    in.orientation = read_orientation(node, owner);
    if (auto s = j_.find(node, "scale")) {
      in.scale = j_.number(*s);
      if (!(in.scale > 0)) j_.fail(*s, "'scale' of " + owner + " must be positive");
    }
    if (auto s = j_.find(node, "specular")) {
      in.specular = j_.number(*s);
      if (in.specular != kMatte && in.specular < 0)
        j_.fail(*s, "'specular' of " + owner + " must be -1 (matte) or >= 0");
    }
    if (auto r = j_.find(node, "reflective")) {
      in.reflective = j_.number(*r);
      if (in.reflective < 0 || in.reflective > 1)
        j_.fail(*r, "'reflective' of " + owner + " must be in [0, 1]");
    }
    return in;
  }

  const JsonFields& j_;
  std::filesystem::path folder_;
  int divs_override_;
  std::unordered_map<std::string, std::uint32_t> model_index_;
  std::vector<std::string> model_names_;
  std::vector<bool> explicit_model_, sphere_model_;
};

}  // namespace

Status load_scene_file(const std::string& path, Scene& out, int divs_override) {
  if (divs_override != 0 && (divs_override < kMinDivs || divs_override > kMaxDivs))
    return Status::error(StatusCode::invalid_argument, "divs must be in [" + std::to_string(kMinDivs) +
                                                           ", " + std::to_string(kMaxDivs) + "], got " +
                                                           std::to_string(divs_override));
  try {
    std::string text;
    if (Status st = read_file_bytes(path, text); !st.ok()) return st;
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
      return Status::error(StatusCode::parse_error,
                           path_for_message(path) + ":1:1: the file is " + (text.empty() ? "empty" : "only white space") +
                               " (a scene file is a JSON object: docs/scene-format.md)");
    nlohmann::json doc;
    // Declared after doc, so destroyed first: doc's own destruction then allocates nothing,
    // which matters when it runs because an allocation failed.
    struct Dismantle {
      nlohmann::json& doc;
      ~Dismantle() { dismantle_json(doc); }
    } dismantle{doc};
    JsonSyntaxError syntax;
    if (!parse_json(text, doc, syntax)) {
      const TextPosition pos = position_of(text, syntax.offset);
      return Status::error(StatusCode::parse_error, path + ":" + std::to_string(pos.line) + ":" +
                                                        std::to_string(pos.column) + ": " + syntax.message);
    }
    const JsonFields fields(path, text, doc);
    SceneReader reader(fields, std::filesystem::path(path).parent_path(), divs_override);
    Scene scene;
    scene.name = std::filesystem::path(path).stem().string();
    reader.read(scene);
    if (Status st = validate(scene); !st.ok()) {
      const std::string message(st.message);
      const std::string pointer = reader.pointer_for_validation_message(message);
      return Status::error(StatusCode::invalid_scene, fields.where(pointer) + ": " + message);
    }
    out = std::move(scene);
    return Status::success();
  } catch (const LocatedError& e) {
    return Status::error(e.code, e.message);
  } catch (const std::bad_alloc&) {
    return Status::error(StatusCode::out_of_memory, path + ": out of memory while loading the scene");
  } catch (const std::exception& e) {
    return Status::error(StatusCode::parse_error, path + ": " + e.what());
  }
}

}  // namespace facet::io
