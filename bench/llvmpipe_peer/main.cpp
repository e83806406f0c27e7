// facet_llvmpipe_peer: the same scene, camera, lights and illumination equation as facet,
// drawn by Mesa's llvmpipe (OpenGL 3.3 core through OSMesa), so that `facet sweep --peer
// llvmpipe` and the benchmarks can put llvmpipe's run time and error beside facet's
// (docs/performance.md, "llvmpipe"). Vertex buffers are uploaded once; a frame is glClear,
// one draw per instance and glFinish, timed alone; the image is read back once, after
// the last frame, and written like `facet render --out` (alpha = object id), so
// `facet compare --interior` measures it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "facet/builtin_scenes.hpp"
#include "facet/io.hpp"
#include "facet/scene.hpp"
#include "gl_context.hpp"
#include "scene_draw.hpp"

namespace {

using facet::Status;
using facet::StatusCode;

struct PeerOptions {
  std::string scene = "spheres";
  int divs = 15;
  std::string rings = "y";
  int floor_divs = 1;
  std::string shading = "phong";
  std::string size;
  int threads = 0;
  int frames = 0;
  std::string out;
  std::string draw = "auto";
  bool json = false;
};

bool is_builtin(const std::string& name) {
  for (std::string_view n : facet::builtin_scene_names())
    if (n == name) return true;
  return false;
}

Status load_scene(const PeerOptions& o, facet::Scene& scene) {
  if (is_builtin(o.scene)) {
    facet::BuiltinSceneOptions tessellation;
    tessellation.divs = o.divs;
    tessellation.rings = o.rings == "angle"       ? facet::SphereRings::even_in_angle
                         : o.rings == "icosphere" ? facet::SphereRings::icosphere
                                                  : facet::SphereRings::even_in_y;
    tessellation.floor_divs = o.floor_divs;
    if (Status s = facet::make_builtin_scene(o.scene, tessellation, scene); !s.ok()) return s;
  } else if (o.rings != "y" || o.floor_divs != 1) {
    return Status::error(StatusCode::invalid_argument, "--rings and --floor-divs apply to built-in scenes only");
  } else if (Status s = facet::io::load_scene_file(o.scene, scene, o.divs); !s.ok()) {
    return s;
  }
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(o.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 1 || h < 1 || w > 8192 ||
        h > 8192)
      return Status::error(StatusCode::invalid_argument,
                           "--size '" + o.size + "': expected WxH with W and H in 1..8192");
    scene.width = w, scene.height = h;
  }
  return facet::validate(scene);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double time_frame(const facet::peer::SceneDraw& draw) {
  const auto start = std::chrono::steady_clock::now();
  draw.draw_frame();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int fail(const Status& s) {
  std::cerr << "facet_llvmpipe_peer: " << s.message << '\n';
  return s.code == StatusCode::invalid_argument || s.code == StatusCode::invalid_scene ||
                 s.code == StatusCode::parse_error
             ? 2
             : 1;
}

int run(const PeerOptions& o) {
  const facet::Shading mode = *facet::parse_shading(o.shading);  // the option's check accepted it
  facet::Scene scene;
  if (Status s = load_scene(o, scene); !s.ok()) return fail(s);
  facet::peer::GlContext gl;
  if (Status s = gl.create(scene.width, scene.height, o.threads); !s.ok()) return fail(s);
  facet::peer::SceneDraw draw;
  if (Status s = draw.upload(scene, mode, scene.width, scene.height); !s.ok()) return fail(s);

  // One warm-up frame (llvmpipe compiles its shader variants on first use), then N timed.
  // --draw auto first times a few frames of each draw method and keeps the faster, so
  // llvmpipe is measured at its best for the mesh (SceneDraw::set_indexed).
  const int timed = std::max(o.frames, 1);
  bool indexed = o.draw == "indexed" && draw.can_index();
  if (o.draw == "auto" && draw.can_index() && o.frames > 0) {
    double best[2];
    for (int method = 0; method < 2; ++method) {
      draw.set_indexed(method == 1);
      draw.draw_frame();
      std::vector<double> trial;
      for (int i = 0; i < 3; ++i) trial.push_back(time_frame(draw));
      best[method] = median(trial);
    }
    indexed = best[1] < best[0];
  }
  draw.set_indexed(indexed);
  if (o.frames > 0) draw.draw_frame();
  std::vector<double> frame_ms;
  for (int i = 0; i < timed; ++i) frame_ms.push_back(time_frame(draw));
  if (!o.out.empty()) {
    facet::io::Image image{scene.width, scene.height, gl.read_rgba()};
    if (Status s = facet::io::write_png(o.out, image); !s.ok()) return fail(s);
  }

  std::uint64_t triangles = 0;
  for (const facet::Instance& instance : scene.instances) triangles += scene.models[instance.model].triangles.size();
  const double med = median(frame_ms), lo = *std::min_element(frame_ms.begin(), frame_ms.end());
  std::vector<double> sorted = frame_ms;  // nearest rank, as `facet render --json`
  std::sort(sorted.begin(), sorted.end());
  const double p99 = sorted[std::size_t(std::ceil(0.99 * double(sorted.size()))) - 1];
  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = o.scene;
    j["divs"] = o.divs;
    j["rings"] = o.rings;
    j["floor_divs"] = o.floor_divs;
    j["width"] = scene.width;
    j["height"] = scene.height;
    j["shading"] = facet::to_string(mode);
    j["renderer"] = "llvmpipe";
    j["draw"] = indexed ? "indexed" : "arrays";
    j["gl_renderer"] = gl.renderer();
    j["gl_version"] = gl.version();
    j["threads"] = o.threads;
    j["frames"] = frame_ms.size();
    j["warmup_frames"] = o.frames > 0 ? 1 : 0;
    j["median_ms"] = med;
    j["p99_ms"] = p99;
    j["min_ms"] = lo;
    j["frame_ms"] = frame_ms;
    j["scene_triangles"] = triangles;
    j["out"] = o.out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.out);
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s %dx%d %s: %s (%s), %d frame%s: median %.3f ms, min %.3f ms%s\n", o.scene.c_str(), scene.width,
                scene.height, facet::to_string(mode), gl.renderer().c_str(), indexed ? "indexed" : "arrays", timed,
                timed == 1 ? "" : "s", med, lo,
                o.out.empty() ? "" : (" -> " + o.out).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  PeerOptions o;
  CLI::App app{
      "facet_llvmpipe_peer: a facet scene drawn by Mesa's llvmpipe through OSMesa, with facet's "
      "projection and illumination equation in GLSL, timed per frame (glClear + draw + glFinish)."};
  app.name("facet_llvmpipe_peer");
  app.add_option("--scene", o.scene, "a built-in scene name or a JSON scene file")->capture_default_str();
  app.add_option("--divs", o.divs, "sphere tessellation (3..4096)")
      ->capture_default_str()
      ->check(CLI::Range(3, 4096).description(""));
  app.add_option("--rings", o.rings,
                 "built-in spheres' mesh: y (the book's rings), angle (even in latitude) or icosphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "angle", "icosphere"}).description(""));
  app.add_option("--floor-divs", o.floor_divs, "the spheres floor as an N x N grid of quads, 1..1024")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024).description(""));
  app.add_option("--shading", o.shading, "flat, gouraud or phong")
      ->capture_default_str()
      ->check(CLI::IsMember({"flat", "gouraud", "phong"}).description(""));
  app.add_option("--size", o.size, "WxH; default the scene's canvas")->type_name("WxH");
  app.add_option("--threads", o.threads, "LP_NUM_THREADS, set before the context is created; 0 = llvmpipe's default")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024).description(""));
  app.add_option("--frames", o.frames, "time N frames after one warm-up (without it: one frame)")
      ->check(CLI::Range(1, 1000000).description(""));
  app.add_option("--out", o.out, "write the last frame as PNG (alpha: object id, as facet render --out)")
      ->type_name("FILE.png");
  app.add_option("--draw", o.draw,
                 "auto (time both, keep the faster), indexed (glDrawElements over shared corners) or arrays "
                 "(three vertices per triangle); flat is always arrays")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "indexed", "arrays"}).description(""));
  app.add_flag(
      "--json", o.json,
      "one JSON object: scene, divs, rings, floor_divs, width, height, shading, renderer, draw, gl_renderer, gl_version, "
      "threads, frames, warmup_frames, median_ms, p99_ms, min_ms, frame_ms, scene_triangles, out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "facet_llvmpipe_peer: " << e.what() << '\n';
    return 2;
  }
  return run(o);
}
