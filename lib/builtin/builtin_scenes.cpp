// The book's reference scenes, exactly as docs/design.md section 3 gives them.
#include <array>
#include <new>
#include <string>

#include "base/message_text.hpp"
#include "facet/builtin_scenes.hpp"

namespace facet {
namespace {

constexpr Color8 kRed{255, 0, 0}, kGreen{0, 255, 0}, kBlue{0, 0, 255}, kYellow{255, 255, 0};

std::uint32_t add_model(Scene& s, Model m) {
  s.models.push_back(std::move(m));
  return std::uint32_t(s.models.size() - 1);
}

Instance sphere_instance(std::uint32_t model, Vec3 at, float scale, float specular,
                         float reflective) {
  Instance i;
  i.model = model;
  i.position = at;
  i.scale = scale;
  i.specular = specular;
  i.reflective = reflective;
  i.analytic_sphere = true;
  return i;
}

// The raytracer's lights (book chapter 3), shared by `spheres` and `raytracer`.
void add_book_lights(Scene& s) {
  s.lights = {{LightType::ambient, 0.2f, {}},
              {LightType::point, 0.6f, {2, 1, 0}},
              {LightType::directional, 0.2f, {1, 4, 4}}};
}

// The floor's trapezoid, far corners (-49,0,50) (49,0,50), near (0.999,0,1.01)
// (-0.999,0,1.01), as an n x n grid: grid point (i, j), i across from left to right, j
// from the far edge to the near one, is bilinear in the corners, and each cell is split
// like the book's two triangles [0,1,2] [0,2,3]. The corners are planar (y = 0), so every
// grid point is on the same plane. n = 1 is the book's floor as section 3 lists it
// (scenes/spheres.json holds the same arrays).
Model floor_grid(int n) {
  const Vec3 far_left{-49, 0, 50}, far_right{49, 0, 50}, near_right{0.999f, 0, 1.01f}, near_left{-0.999f, 0, 1.01f};
  if (n == 1) {
    Model floor;
    floor.name = "floor";
    floor.positions = {far_left, far_right, near_right, near_left};
    floor.normals = {{0, 1, 0}};
    floor.triangles = {{{0, 1, 2}, {0, 0, 0}, kYellow}, {{0, 2, 3}, {0, 0, 0}, kYellow}};
    compute_bounds(floor);
    return floor;
  }
  // Exact at the ends: t = 0 and t = 1 give the corner's own float.
  auto lerp = [](float a, float b, int k, int n) {
    return k == 0 ? a : k == n ? b : float(double(a) + (double(b) - double(a)) * k / n);
  };
  Model floor;
  floor.name = "floor";
  floor.normals = {{0, 1, 0}};
  for (int j = 0; j <= n; ++j) {
    const Vec3 left{lerp(far_left.x, near_left.x, j, n), 0, lerp(far_left.z, near_left.z, j, n)};
    const Vec3 right{lerp(far_right.x, near_right.x, j, n), 0, lerp(far_right.z, near_right.z, j, n)};
    for (int i = 0; i <= n; ++i)
      floor.positions.push_back({lerp(left.x, right.x, i, n), 0, lerp(left.z, right.z, i, n)});
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = b + std::uint32_t(n + 1), d = c - 1;
      floor.triangles.push_back({{a, b, c}, {0, 0, 0}, kYellow});
      floor.triangles.push_back({{a, c, d}, {0, 0, 0}, kYellow});
    }
  compute_bounds(floor);
  return floor;
}

Scene spheres(const BuiltinSceneOptions& o) {
  Scene s;
  s.name = "spheres";
  const auto red = add_model(s, make_sphere(o.divs, kRed, o.rings));
  const auto green = add_model(s, make_sphere(o.divs, kGreen, o.rings));
  const auto blue = add_model(s, make_sphere(o.divs, kBlue, o.rings));
  const auto floor_id = add_model(s, floor_grid(o.floor_divs));

  // Reflectivities are the book's (chapter 4); only the ray tracer uses them.
  s.instances.push_back(sphere_instance(red, {0, -1, 3}, 1, 500, 0.2f));
  Instance g = sphere_instance(green, {-2, 0, 4}, 1, 10, 0.4f);
  g.orientation = rotation_y(180);
  s.instances.push_back(g);
  s.instances.push_back(sphere_instance(blue, {2, 0, 4}, 1, 500, 0.3f));
  Instance f;
  f.model = floor_id;
  f.position = {0, -1, 0};
  f.specular = 50;
  f.reflective = 0.5f;
  s.instances.push_back(f);
  add_book_lights(s);
  return s;
}

Scene shading(const BuiltinSceneOptions& o) {
  Scene s;
  s.name = "shading";
  s.camera.position = {-3, 1, 2};
  s.camera.orientation = rotation_y(-30);
  const auto cube = add_model(s, make_cube());
  const auto sphere = add_model(s, make_sphere(o.divs, kGreen, o.rings));
  Instance a;
  a.model = cube;
  a.position = {-1.5f, 0, 7};
  a.scale = 0.75f;
  a.specular = 50;
  Instance b;
  b.model = cube;
  b.position = {1.25f, 2.5f, 7.5f};
  b.orientation = rotation_y(195);
  b.specular = 50;
  s.instances = {a, b, sphere_instance(sphere, {1.75f, -0.5f, 7}, 1.5f, 50, 0)};
  s.lights = {{LightType::ambient, 0.2f, {}},
              {LightType::directional, 0.2f, {-1, 0, 1}},
              {LightType::point, 0.6f, {-3, 2, -10}}};
  return s;
}

Scene close_light(const BuiltinSceneOptions& o) {
  Scene s;
  s.name = "close-light";
  Model face = make_cube();
  face.name = "cube-green-face";
  face.triangles = {face.triangles[2], face.triangles[3]};  // [4,0,3] [4,3,7], normal +x
  compute_bounds(face);
  const auto face_id = add_model(s, std::move(face));
  const auto sphere = add_model(s, make_sphere(o.divs, kYellow, o.rings));
  Instance f;
  f.model = face_id;
  f.position = {-2, 0, 5};
  f.orientation = rotation_y(-30);
  f.specular = 50;
  s.instances = {f, sphere_instance(sphere, {2.25f, 0, 5}, 0.1f, 50, 0)};
  s.lights = {{LightType::ambient, 0.2f, {}}, {LightType::point, 0.6f, {2.25f, 0, 5}}};
  return s;
}

Scene raytracer(const BuiltinSceneOptions& o) {
  Scene s;
  s.name = "raytracer";
  const auto red = add_model(s, make_sphere(o.divs, kRed, o.rings));
  const auto green = add_model(s, make_sphere(o.divs, kGreen, o.rings));
  const auto blue = add_model(s, make_sphere(o.divs, kBlue, o.rings));
  const auto yellow = add_model(s, make_sphere(o.divs, kYellow, o.rings));
  s.instances = {sphere_instance(red, {0, -1, 3}, 1, 500, 0.2f),
                 sphere_instance(blue, {2, 0, 4}, 1, 500, 0.3f),
                 sphere_instance(green, {-2, 0, 4}, 1, 10, 0.4f),
                 sphere_instance(yellow, {0, -5001, 0}, 5000, 1000, 0.5f)};
  add_book_lights(s);
  return s;
}

constexpr std::array<std::string_view, 4> kNames = {"spheres", "shading", "close-light",
                                                    "raytracer"};

}  // namespace

std::span<const std::string_view> builtin_scene_names() { return kNames; }

Status make_builtin_scene(std::string_view name, int divs, Scene& out) {
  BuiltinSceneOptions options;
  options.divs = divs;
  return make_builtin_scene(name, options, out);
}

Status make_builtin_scene(std::string_view name, const BuiltinSceneOptions& options, Scene& out) {
  if (options.divs < 3 || options.divs > 4096)
    return Status::errorf(StatusCode::invalid_argument, "divs must be in [3, 4096], got %d", options.divs);
  if (options.floor_divs < 1 || options.floor_divs > 1024)
    return Status::errorf(StatusCode::invalid_argument, "floor divs must be in [1, 1024], got %d", options.floor_divs);
  try {
    if (name == "spheres") out = spheres(options);
    else if (name == "shading") out = shading(options);
    else if (name == "close-light") out = close_light(options);
    else if (name == "raytracer") out = raytracer(options);
    else {
      Status st = Status::error(StatusCode::invalid_argument, "unknown scene '");
      append_abbreviated(st.message, name).append("' (built-in scenes: spheres, shading, close-light, raytracer)");
      return st;
    }
  } catch (const std::bad_alloc&) {  // a sphere of divs d holds 2 d^2 triangles: 33.5 million at 4096
    Status st = Status::error(StatusCode::out_of_memory, "out of memory building scene '");
    append_abbreviated(st.message, name).appendf("' at divs %d", options.divs);
    return st;
  }
  return Status::success();
}

}  // namespace facet
