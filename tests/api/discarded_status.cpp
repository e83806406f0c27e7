// Every status-returning call of the public headers, once with its Status dropped (each
// such line is marked DISCARDED) and once with it used. check_nodiscard.cmake compiles this
// file and requires one nodiscard warning on each marked line and none elsewhere: a call
// whose Status can be ignored silently fails it.
#include <facet/builtin_scenes.hpp>
#include <facet/facet.hpp>
#include <facet/io.hpp>
#include <facet/raytrace.hpp>
#include <facet/reference.hpp>

namespace {

void drop_every_status(facet::Renderer& r, const facet::Scene& scene, facet::Scene& out, facet::Model& model,
                       facet::io::Image& image, std::unique_ptr<facet::Renderer>& made, const facet::ColorView& color) {
  facet::validate(scene);                                                   // DISCARDED
  facet::check_views(color, {}, {});                                        // DISCARDED
  facet::Renderer::create({}, made);                                        // DISCARDED
  r.reserve({});                                                            // DISCARDED
  r.render(scene, facet::Shading::flat, color);                             // DISCARDED
  facet::make_builtin_scene("spheres", 15, out);                            // DISCARDED
  facet::make_builtin_scene("spheres", facet::BuiltinSceneOptions{}, out);  // DISCARDED
  facet::render_reference(scene, facet::Shading::flat, color);              // DISCARDED
  facet::raytrace(scene, {}, color);                                        // DISCARDED
  facet::io::load_scene_file("a.json", out);                                // DISCARDED
  facet::io::load_obj("a.obj", facet::io::ObjNormals::flat, {}, model);     // DISCARDED
  facet::io::write_png("a.png", image);                                     // DISCARDED
  facet::io::read_png("a.png", image);                                      // DISCARDED
  facet::Status::success();                                                 // DISCARDED
  facet::Status::error(facet::StatusCode::invalid_argument, "x");           // DISCARDED
}

bool use_every_status(facet::Renderer& r, const facet::Scene& scene, facet::Scene& out, const facet::ColorView& color) {
  (void)facet::validate(scene);  // a deliberate drop, said so
  const facet::Status s = r.render(scene, facet::Shading::flat, color);
  return s.ok() && facet::make_builtin_scene("spheres", 15, out).ok();
}

}  // namespace

int main() { return (&drop_every_status != nullptr) + (&use_every_status != nullptr); }
