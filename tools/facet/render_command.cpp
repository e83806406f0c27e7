// `facet render`: rasterize a scene, optionally time N frames, optionally write a PNG.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "cli.hpp"
#include "facet/renderer.hpp"
#include "image_files.hpp"
#include "render_backends.hpp"
#include "render_report.hpp"
#include "scene_source.hpp"

namespace facet::cli {
namespace {

struct RenderOptions {
  SceneOptions scene;
  std::string shading = "phong";
  std::string renderer = "fast";
  int threads = 0;
  std::string tasking = "automatic";
  std::string isa = "auto";
  std::string quality = "standard";
  int bin_budget_mib = 64;
  std::vector<std::string> no_skip;
  bool keep_unchanged_tiles = false;
  std::string region;  // "X,Y,W,H": draw only that band of the frame
  std::string out;
  int frames = 0;
  bool json = false;
  bool opaque = false;
};

// --shading all writes <stem>-flat.png, <stem>-gouraud.png, <stem>-phong.png.
std::string output_for(const std::string& out, bool all_modes, Shading mode) {
  if (out.empty() || !all_modes) return out;
  std::filesystem::path p(out);
  const std::string stem = p.stem().string() + "-" + to_string(mode);
  return (p.parent_path() / (stem + p.extension().string())).string();
}

std::uint64_t scene_triangles(const Scene& scene) {
  std::uint64_t n = 0;
  for (const Instance& instance : scene.instances) n += scene.models[instance.model].triangles.size();
  return n;
}

// --region X,Y,W,H of a frame_width x frame_height frame: the band, W x H at (X, Y). Its
// fit in the frame is the renderer's to check (render()'s messages).
Status parse_region(const std::string& text, int frame_width, int frame_height, FrameRegion& band, int& w, int& h) {
  int x = 0, y = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &x, &y, &w, &h, &tail) != 4 || w < 1 || h < 1)
    return Status::error(StatusCode::invalid_argument,
                         "--region '" + text + "': expected X,Y,W,H (integers, W and H positive)");
  band = FrameRegion{frame_width, frame_height, x, y};
  return Status::success();
}

// One render call, timed alone (steady_clock around the call and nothing else).
Status timed_render(RenderBackend& backend, const Scene& scene, Shading mode, Framebuffer& fb,
                    bool with_ids, FrameStats& stats, double& ms, const FrameRegion* band) {
  const ColorView color = fb.color();
  const IdView ids = with_ids ? fb.id_view() : IdView{};
  const auto start = std::chrono::steady_clock::now();
  const Status status = backend.render(scene, mode, color, ids, stats, band);
  const auto stop = std::chrono::steady_clock::now();
  ms = std::chrono::duration<double, std::milli>(stop - start).count();
  return status;
}

Status render_mode(const RenderOptions& o, RenderBackend& backend, const Scene& scene, Shading mode,
                   const std::string& out, RenderRun& run, const FrameRegion* band, int band_w, int band_h) {
  Framebuffer fb(band ? band_w : scene.width, band ? band_h : scene.height);
  run.scene = o.scene.scene;
  if (o.scene.divs_option->count() || is_builtin_scene(o.scene.scene)) run.divs = o.scene.divs;
  run.width = scene.width;
  run.height = scene.height;
  run.shading = mode;
  run.renderer = backend.name();
  run.isa = backend.isa();
  run.quality = backend.quality();
  run.threads = backend.threads();
  run.tasking = backend.tasking();
  run.timed_run = o.frames > 0;
  run.ids = !out.empty();
  run.scene_triangles = scene_triangles(scene);

  if (Status s = backend.prepare(scene); !s.ok()) return s;
  const int timed_frames = run.timed_run ? o.frames : 1;
  std::vector<FrameStats> stats(timed_frames);
  run.frame_ms.assign(timed_frames, 0.0);
  double warmup_ms = 0;
  FrameStats warmup_stats;
  if (run.timed_run)
    if (Status s = timed_render(backend, scene, mode, fb, run.ids, warmup_stats, warmup_ms, band); !s.ok())
      return s;
  for (int i = 0; i < timed_frames; ++i)
    if (Status s = timed_render(backend, scene, mode, fb, run.ids, stats[i], run.frame_ms[i], band); !s.ok())
      return s;
  run.stats = summarize_stats(stats);
  run.pixels_covered = fb.covered_pixels();
  run.memory_bytes = backend.memory_bytes();
  if (!out.empty()) {
    if (Status s = write_framebuffer(out, fb, o.opaque); !s.ok()) return s;
    run.out = out;
  }
  return Status::success();
}

int run_render(const RenderOptions& o) {
  std::vector<Shading> modes;
  if (o.shading == "all") modes = {Shading::flat, Shading::gouraud, Shading::phong};
  else modes = {*parse_shading(o.shading)};  // the option's check accepted it
  const bool all_modes = modes.size() > 1;

  // Everything that can be checked is checked before the first render.
  if (!o.out.empty())
    if (Status s = check_output_path(o.out); !s.ok()) return report(s);
  Scene scene;
  if (Status s = resolve_scene(o.scene, scene); !s.ok()) return report(s);
  // A band is drawn by a renderer only as large as the band.
  FrameRegion band;
  int band_w = scene.width, band_h = scene.height;
  if (!o.region.empty())
    if (Status s = parse_region(o.region, scene.width, scene.height, band, band_w, band_h); !s.ok()) return report(s);
  const FrameRegion* banded = o.region.empty() ? nullptr : &band;
  std::unique_ptr<RenderBackend> backend;
  if (Status s = make_backend(o.renderer, o.threads, o.isa, o.bin_budget_mib, band_w, band_h, o.quality,
                              backend, o.tasking, o.no_skip, o.keep_unchanged_tiles);
      !s.ok())
    return report(s);

  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (Shading mode : modes) {
    RenderRun run;
    if (Status s = render_mode(o, *backend, scene, mode, output_for(o.out, all_modes, mode), run, banded, band_w, band_h); !s.ok())
      return report(s);
    if (o.json) runs.push_back(to_json(run));
    else std::cout << human_summary(run);
  }
  if (o.json) {
    if (all_modes) std::cout << nlohmann::ordered_json{{"runs", runs}}.dump(2) << '\n';
    else std::cout << runs[0].dump(2) << '\n';
  }
  return kExitOk;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* app = parent.add_subcommand("render", "rasterize a scene; time it with --frames");
  add_scene_options(*app, options->scene);
  app->add_option("--shading", options->shading,
                  "flat, gouraud, phong or curved (docs/design.md section 2); all: the first three in turn, to <out stem>-<mode>.png")
      ->type_name("MODE")
      ->capture_default_str()
      ->check(CLI::IsMember({"flat", "gouraud", "phong", "curved", "all"}).description(""));
  app->add_option("--renderer", options->renderer,
                  "fast (facet::Renderer) or reference (the scalar double-precision one)")
      ->type_name("NAME")
      ->capture_default_str()
      ->check(CLI::IsMember({"fast", "reference"}).description(""));
  app->add_option("--threads", options->threads,
                  "threads of the fast renderer, 0 = all cores (the reference uses 1)")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads).description(""));
  app->add_option("--tasking", options->tasking,
                  "how the fast renderer runs its parallel loops: automatic (oneTBB when built with it), onetbb, "
                  "std_threads (a std::thread pool of its own), none (the calling thread alone); those the build "
                  "has (FACET_TASKING)")
      ->type_name("NAME")
      ->capture_default_str()
      ->check(CLI::IsMember(tasking_names()).description(""));
  app->add_option("--isa", options->isa,
                  "kernels of the fast renderer: auto (the best this CPU has), scalar (one lane), "
                  "sse4.2, avx2, avx512 (x86-64) or neon (AArch64); those the build has (FACET_ISAS)")
      ->type_name("NAME")
      ->capture_default_str()
      ->check(CLI::IsMember(isa_names()).description(""));
  app->add_option("--quality", options->quality, std::string(kQualityHelp) + "; fast renderer only")
      ->type_name("LEVEL")
      ->capture_default_str();
  app->add_option("--bin-budget", options->bin_budget_mib,
                  "MiB of the fast renderer's triangle records and bins (RendererSettings::bin_budget_bytes); "
                  "a frame needing more is flushed in parts")
      ->type_name("MIB")
      ->capture_default_str()
      ->check(CLI::Range(1, int(kMaxBinBudgetBytes >> 20)).description(""));
  app->add_option("--no-skip", options->no_skip,
                  "turn a skip of the fast renderer off (RendererSettings::skips; same pixels, for measuring "
                  "its saving): " +
                      skip_names_listed() + "; repeatable")
      ->type_name("NAME")
      ->check(CLI::IsMember(skip_names()).description(""));
  app->add_flag("--keep-unchanged-tiles", options->keep_unchanged_tiles,
                "fast renderer: a tile whose input equals the previous frame's is left as it is "
                "(RendererSettings::keep_unchanged_tiles; same pixels; with --frames, every frame after the "
                "first redraws the same scene)");
  app->add_option("--region", options->region,
                  "draw only the band W x H at (X, Y) of the frame (X a multiple of 64) into a W x H image, with "
                  "a renderer of that size and the whole frame's pixels there (FrameRegion); fast renderer only")
      ->type_name("X,Y,W,H");
  app->add_option("--out", options->out,
                  "write the image (alpha: object id, see --opaque); nothing written without it")
      ->type_name("FILE.png");
  app->add_flag("--opaque", options->opaque,
                "write alpha 255 everywhere instead of object ids (pictures for people)");
  app->add_option("--frames", options->frames,
                  "time N frames after one warm-up: median and min ms, stages, counts")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000).description(""));
  app->add_flag("--json", options->json, "print the results as one JSON object on stdout");
  app->footer(std::string("Without --frames: renders once and prints one line with the time.\n") +
              kRenderJsonKeys + "\nExit status: 0 ok; 2 usage, scene parse or validation error; "
              "1 other failures. No output file is created or changed on error.");
  return {app, [options] { return run_render(*options); }};
}

}  // namespace facet::cli
