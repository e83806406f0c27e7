// `facet raytrace`: the analytic ray tracer (docs/design.md section 5), the algorithm's
// ground truth: true spheres, the same illumination, shadows and reflections optional.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "facet/raytrace.hpp"
#include "facet/renderer.hpp"
#include "image_files.hpp"
#include "scene_source.hpp"

namespace facet::cli {
namespace {

struct RaytraceCommandOptions {
  SceneOptions scene;
  int samples = 1;
  bool shadows = false;
  bool reflections = false;
  int threads = 0;
  std::string out;
  bool opaque = false;
};

int run_raytrace(const RaytraceCommandOptions& o) {
  if (!o.out.empty())
    if (Status s = check_output_path(o.out); !s.ok()) return report(s);
  Scene scene;
  if (Status s = resolve_scene(o.scene, scene); !s.ok()) return report(s);

  RaytraceOptions options;
  options.samples_per_axis = o.samples;
  options.shadows = o.shadows;
  options.reflections = o.reflections;
  options.threads = o.threads;
  Framebuffer fb(scene.width, scene.height);
  const auto start = std::chrono::steady_clock::now();
  if (Status s = raytrace(scene, options, fb.color(), {}, fb.id_view()); !s.ok()) return report(s);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!o.out.empty())
    if (Status s = write_framebuffer(o.out, fb, o.opaque); !s.ok()) return report(s);

  std::cout << o.scene.scene << ' ' << scene.width << 'x' << scene.height << ": ray traced, "
            << o.samples << 'x' << o.samples << " samples/pixel"
            << (o.shadows ? ", shadows" : "") << (o.reflections ? ", reflections" : "") << ", "
            << std::fixed << std::setprecision(3) << ms << " ms" << (o.out.empty() ? "" : " -> " + o.out) << '\n';
  return kExitOk;
}

}  // namespace

Command add_raytrace_command(CLI::App& parent) {
  auto options = std::make_shared<RaytraceCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "raytrace", "ray trace a scene analytically (true spheres): the ground truth");
  add_scene_options(*app, options->scene);
  app->add_option("--samples", options->samples, "N x N stratified samples per pixel, 1..64")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(1, 64).description(""));
  app->add_flag("--shadows", options->shadows, "cast shadows (book chapter 4; off by default)");
  app->add_flag("--reflections", options->reflections,
                "mirror reflections, depth 3 (book chapter 4; off by default)");
  app->add_option("--threads", options->threads, "threads, 0 = all cores")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads).description(""));
  app->add_option("--out", options->out, "write the image (alpha: object id, see --opaque)")
      ->type_name("FILE.png");
  app->add_flag("--opaque", options->opaque, "write alpha 255 everywhere instead of object ids");
  app->footer("Exit status: 0 ok; 2 usage, scene parse or validation error; 1 other failures.");
  return {app, [options] { return run_raytrace(*options); }};
}

}  // namespace facet::cli
