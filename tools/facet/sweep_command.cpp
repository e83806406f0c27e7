// `facet sweep`: run time against error over shading modes x tessellations x sizes (docs/performance.md,
// "Run time against error"). Each point: the fast renderer's median ms per frame and its
// error against the analytic ray tracer and against the reference rasterizer (a
// tessellation is divs, the sphere's rings and the floor's grid); with
// `--peer llvmpipe`, Mesa's llvmpipe at the same point, run right after facet's so that
// both are timed at the same moment. Writes CSV, JSON and a gnuplot PNG; prints a summary.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include <oneapi/tbb/info.h>

#include "cli.hpp"
#include "facet/raytrace.hpp"
#include "facet/reference.hpp"
#include "render_report.hpp"
#include "scene_source.hpp"
#include "sweep_peer.hpp"
#include "sweep_plot.hpp"
#include "sweep_point.hpp"
#include "sweep_report.hpp"

namespace facet::cli {
namespace {

struct SweepOptions {
  std::string scene = "spheres";
  std::vector<std::string> shading = {"flat", "gouraud", "phong"};
  std::vector<int> divs = {4, 8, 15, 30, 60, 120, 240, 480};
  std::vector<std::string> sizes = {"600x600", "1920x1080"};
  std::vector<std::string> rings = {"y"};
  std::vector<int> floor_divs = {1};
  std::vector<std::string> quality = {"standard"};
  bool quick = false;
  int threads = 0;
  std::string isa = "auto";
  int frames = 0;
  double min_ms = 250;
  int interior = 2;
  bool no_reference = false;
  int reference_max_divs = 4096;
  std::string peer;
  std::string peer_path;
  std::string out = "sweep";
  std::string plotter = "gnuplot";
  double target_rmse = 1.0;
  double budget_ms = 16.7;
  bool quiet = false;
  // Which of the options above were given (--quick only changes the others' defaults).
  CLI::Option *divs_option = nullptr, *sizes_option = nullptr, *min_ms_option = nullptr;
};

std::string duration_text(double seconds) {
  if (seconds < 60) return std::to_string(int(std::lround(seconds))) + " s";
  const long s = std::lround(seconds);
  return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
}

std::string point_name(const SweepPoint& p) {
  return p.renderer + " " + to_string(p.shading) + " divs " + std::to_string(p.divs) + " " + std::to_string(p.width) +
         "x" + std::to_string(p.height) +
         (p.quality.empty() || p.quality == "standard" ? std::string() : " quality " + p.quality);
}

class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  void point_done(const SweepPoint& p) {
    ++done_;
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double left = elapsed / double(done_) * double(total_ - done_);
    std::fprintf(stderr, "facet sweep: [%zu/%zu] %s: %.3f ms", done_, total_, point_name(p).c_str(), p.median_ms);
    if (p.vs_raytrace.measured) std::fprintf(stderr, ", RMSE %.3f", p.vs_raytrace.all.rmse);
    std::fprintf(stderr, " | %s elapsed%s\n", duration_text(elapsed).c_str(),
                 done_ < total_ ? (", about " + duration_text(left) + " left").c_str() : "");
  }
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::size_t total_, done_ = 0;
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

struct Size {
  int width = 0, height = 0;
  std::string text;
};

Status check_output_prefix(const std::string& prefix) {
  const std::filesystem::path p(prefix);
  const std::filesystem::path folder = p.parent_path().empty() ? "." : p.parent_path();
  std::error_code ec;
  if (p.filename().empty() || !std::filesystem::is_directory(folder, ec))
    return Status::error(StatusCode::invalid_argument,
                         "--out '" + prefix +
                             "': expected a file prefix in an existing folder (writes PREFIX.csv, "
                             "PREFIX.json, PREFIX.gp, PREFIX.png)");
  return Status::success();
}

// What the options resolve to, checked before the first render.
struct SweepPlan {
  std::vector<Shading> modes;
  std::vector<Size> sizes;
  std::vector<std::string> qualities;  // canonical names (to_string), standard first when listed
  bool with_peer = false;
  std::string peer_path;
  Scene probe;  // the book's tessellation at the first divs: what the ray tracer traces
  int objects = 0;
  std::size_t total = 0;  // points
};

// What the points were measured with, for the machine record and the plot's title.
struct SweepRun {
  std::vector<SweepPoint> points;
  std::string isa, gl_renderer;
  int threads = 0;
};

// The tessellation of one cell, and the scene it builds.
struct Cell {
  std::string rings;
  int floor_divs = 1;
  int divs = 0;
};

void apply_quick(SweepOptions& o) {  // well under a minute on two cores: small frames, few divs
  if (!o.quick) return;
  if (!o.divs_option->count()) o.divs = {4, 15, 60};
  if (!o.sizes_option->count()) o.sizes = {"300x300"};
  if (!o.min_ms_option->count()) o.min_ms = 60;
}

BuiltinSceneOptions tessellation_of(const Cell& cell) {
  BuiltinSceneOptions t;
  t.divs = cell.divs;
  t.rings = *parse_rings(cell.rings);  // checked by the option
  t.floor_divs = cell.floor_divs;
  return t;
}

Status plan_sweep(const SweepOptions& o, SweepPlan& plan) {
  for (const std::string& name : o.shading) plan.modes.push_back(*parse_shading(name));  // checked by the option
  for (const std::string& text : o.sizes) {
    Size s{0, 0, text};
    if (!parse_size(text, s.width, s.height))
      return Status::error(StatusCode::invalid_argument,
                           "--sizes: bad size '" + text + "': expected WxH with W and H in 1..8192");
    plan.sizes.push_back(s);
  }
  if (Status s = check_output_prefix(o.out); !s.ok()) return s;
  plan.with_peer = !o.peer.empty();
  plan.peer_path = o.peer_path.empty() ? default_peer_path() : o.peer_path;
  if (plan.with_peer)
    if (Status s = check_peer(plan.peer_path); !s.ok()) return s;
  // Every tessellation is built once up front, so that a bad one fails before any work.
  // The ray tracer intersects true spheres, and the floor is the same plane however it
  // is cut, so the probe (the book's tessellation) is what it traces.
  if (Status s = build_scene(o.scene, tessellation_of({"y", 1, o.divs.front()}), true, o.sizes.front(), plan.probe);
      !s.ok())
    return s;
  plan.objects = int(plan.probe.instances.size());
  for (const std::string& rings : o.rings)
    for (int floor_divs : o.floor_divs) {
      Scene scene;
      if (Status s =
              build_scene(o.scene, tessellation_of({rings, floor_divs, o.divs.front()}), true, o.sizes.front(), scene);
          !s.ok())
        return s;
    }
  for (const std::string& name : o.quality) {
    const std::optional<ShadingQuality> q = parse_quality(name);
    if (!q)
      return Status::error(StatusCode::invalid_argument,
                           "--quality: unknown quality '" + name + "' (" + kQualityHelp + ")");
    // By the canonical name, so that "polynomial/newton" is the standard series.
    const std::string canonical = to_string(*q);
    if (std::find(plan.qualities.begin(), plan.qualities.end(), canonical) != plan.qualities.end())
      return Status::error(StatusCode::invalid_argument, "--quality: '" + name + "' is listed twice");
    plan.qualities.push_back(canonical);
  }
  // The standard level first: the others are measured against its image as well.
  std::stable_partition(plan.qualities.begin(), plan.qualities.end(),
                        [](const std::string& q) { return q == "standard"; });
  plan.total = plan.sizes.size() * o.rings.size() * o.floor_divs.size() * o.divs.size() * plan.modes.size() *
               (plan.qualities.size() + (plan.with_peer ? 1 : 0));
  return Status::success();
}

// One cell at one mode: facet's point, then (with the peer) llvmpipe's right after it, both
// measured against the ray tracer's `truth` and the reference rasterizer's image.
Status measure_cell(const SweepOptions& o, const SweepPlan& plan, const Size& size, const Cell& cell,
                    const Scene& scene, Shading mode, const std::vector<std::unique_ptr<RenderBackend>>& backends,
                    const ImageView& truth, Progress& progress, SweepRun& run) {
  std::optional<Framebuffer> reference;  // serves facet's point and the peer's
  if (!o.no_reference && cell.divs <= o.reference_max_divs) {
    reference.emplace(size.width, size.height);
    if (Status s = render_reference(scene, mode, reference->color(), {}, reference->id_view()); !s.ok()) return s;
  }
  auto measure = [&](SweepPoint& p, const ImageView& image) {
    p.vs_raytrace = measure_error(truth, image, o.interior, plan.objects);
    if (reference)
      p.vs_reference = measure_error(view_of(reference->image, reference->ids), image, o.interior, plan.objects);
  };

  SweepPoint fast;
  fast.renderer = "facet";
  fast.scene = o.scene;
  fast.shading = mode;
  fast.divs = cell.divs;
  fast.rings = cell.rings;
  fast.floor_divs = cell.floor_divs;
  fast.width = size.width, fast.height = size.height;
  for (const Instance& instance : scene.instances) fast.triangles += scene.models[instance.model].triangles.size();
  FramePolicy policy;
  policy.frames = o.frames;
  policy.min_total_ms = o.min_ms;
  // One point per quality, the standard one first (plan_sweep): its image is what the
  // others' vs_standard is measured against.
  std::optional<Framebuffer> standard;
  for (std::size_t q = 0; q < backends.size(); ++q) {
    SweepPoint point = fast;
    point.quality = plan.qualities[q];
    Framebuffer fb(size.width, size.height);
    if (Status s = time_fast_point(*backends[q], scene, mode, policy, fb, point); !s.ok()) return s;
    const ImageView image = view_of(fb.image, fb.ids);
    measure(point, image);
    if (standard)
      point.vs_standard = measure_error(view_of(standard->image, standard->ids), image, o.interior, plan.objects);
    else if (point.quality == "standard") point.vs_standard = measure_error(image, image, o.interior, plan.objects);
    if (point.quality == "standard") standard.emplace(std::move(fb));
    run.points.push_back(point);
    progress.point_done(run.points.back());
    if (q == 0) fast.frame_ms = point.frame_ms;  // the peer's frame count follows the first point's
  }
  // The peer draws the book's three modes; it has no curved shading, so that series is facet's alone.
  if (!plan.with_peer || mode == Shading::curved) return Status::success();

  SweepPoint peer = fast;
  peer.renderer = "llvmpipe";
  peer.quality.clear();
  PeerRequest request;
  request.path = plan.peer_path;
  request.scene = o.scene;
  request.divs = cell.divs;
  request.rings = cell.rings;
  request.floor_divs = cell.floor_divs;
  request.shading = mode;
  request.width = size.width, request.height = size.height;
  request.threads = run.threads;
  request.frames = o.frames > 0 ? o.frames : std::clamp(int(fast.frame_ms.size()), FramePolicy::kMinFrames, 100);
  request.png =
      (std::filesystem::temp_directory_path() / ("facet-sweep-" + std::to_string(::getpid()) + "-peer.png")).string();
  ImageWithIds image;
  const Status s = run_peer(request, peer, run.gl_renderer, image);
  std::error_code ec;
  std::filesystem::remove(request.png, ec);
  if (!s.ok()) return s;
  measure(peer, view_of(image.image, image.ids));
  run.points.push_back(peer);
  progress.point_done(run.points.back());
  return Status::success();
}

// Every cell at one size: one renderer sized for it, the ray tracer's image once.
Status measure_size(const SweepOptions& o, const SweepPlan& plan, const Size& size, Progress& progress, SweepRun& run) {
  std::vector<std::unique_ptr<RenderBackend>> backends(plan.qualities.size());
  for (std::size_t q = 0; q < backends.size(); ++q)
    if (Status s = make_backend("fast", o.threads, o.isa, 64, size.width, size.height, plan.qualities[q], backends[q]);
        !s.ok())
      return s;
  run.isa = backends[0]->isa();
  run.threads = backends[0]->threads();
  Scene traced = plan.probe;
  traced.width = size.width, traced.height = size.height;
  Framebuffer truth(size.width, size.height);
  RaytraceOptions trace;
  trace.threads = o.threads;
  if (Status s = raytrace(traced, trace, truth.color(), {}, truth.id_view()); !s.ok()) return s;
  const ImageView truth_view = view_of(truth.image, truth.ids);
  for (const std::string& rings : o.rings)
    for (int floor_divs : o.floor_divs)
      for (int divs : o.divs) {
        const Cell cell{rings, floor_divs, divs};
        Scene scene;
        if (Status s = build_scene(o.scene, tessellation_of(cell), true, size.text, scene); !s.ok()) return s;
        for (Shading mode : plan.modes)
          if (Status s = measure_cell(o, plan, size, cell, scene, mode, backends, truth_view, progress, run); !s.ok())
            return s;
      }
  return Status::success();
}

// CSV, JSON, the gnuplot script and (when the plotter runs) the PNG; `plotted` says which.
Status write_outputs(const SweepOptions& o, const SweepPlan& plan, const SweepRun& run,
                     const std::vector<SeriesSummary>& summary, double seconds, bool& plotted) {
  Machine machine = describe_machine(run.threads, run.isa);
  machine.gl_renderer = run.gl_renderer;
  nlohmann::ordered_json settings;
  settings["scene"] = o.scene;
  settings["shading"] = o.shading;
  settings["divs"] = o.divs;
  settings["sizes"] = o.sizes;
  settings["rings"] = o.rings;
  settings["floor_divs"] = o.floor_divs;
  settings["quality"] = plan.qualities;
  settings["interior"] = o.interior;
  settings["frames"] = o.frames > 0 ? nlohmann::ordered_json(o.frames) : nlohmann::ordered_json();
  settings["min_ms"] = o.min_ms;
  settings["reference"] = !o.no_reference;
  settings["reference_max_divs"] = o.reference_max_divs;
  settings["peer"] = plan.with_peer ? nlohmann::ordered_json(o.peer) : nlohmann::ordered_json();
  settings["seconds"] = seconds;
  if (Status s = write_text_file(o.out + ".csv", to_csv(run.points, plan.objects)); !s.ok()) return s;
  const nlohmann::ordered_json json =
      to_json(machine, settings, run.points, plan.objects, summary, o.target_rmse, o.budget_ms);
  if (Status s = write_text_file(o.out + ".json", json.dump(2) + "\n"); !s.ok()) return s;
  const std::string title = "facet sweep: " + o.scene + ", " + std::to_string(run.threads) + " threads, " + run.isa +
                            ", " + machine.cpu_model + (run.gl_renderer.empty() ? "" : "; " + run.gl_renderer);
  if (Status s = write_text_file(o.out + ".gp", gnuplot_script(run.points, o.out + ".png", title)); !s.ok()) return s;
  std::string why;
  plotted = run_plotter(o.plotter, o.out + ".gp", why);
  if (!plotted) std::cerr << "facet sweep: no plot: " << why << "; wrote " << o.out << ".csv, .json and .gp\n";
  return Status::success();
}

int run_sweep(SweepOptions o) {
  apply_quick(o);
  SweepPlan plan;
  if (Status s = plan_sweep(o, plan); !s.ok()) return report(s);
  Progress progress(plan.total, o.quiet);
  SweepRun run;
  run.points.reserve(plan.total);
  for (const Size& size : plan.sizes)
    if (Status s = measure_size(o, plan, size, progress, run); !s.ok()) return report(s);
  const double seconds = progress.elapsed_s();
  const std::vector<SeriesSummary> summary = summarize(run.points, o.target_rmse, o.budget_ms);
  bool plotted = false;
  if (Status s = write_outputs(o, plan, run, summary, seconds, plotted); !s.ok()) return report(s);
  std::cout << summary_text(run.points, summary, o.target_rmse, o.budget_ms);
  std::cout << "Wrote " << o.out << ".csv, " << o.out << ".json, " << o.out << ".gp"
            << (plotted ? ", " + o.out + ".png" : std::string()) << " (" << run.points.size() << " points, "
            << duration_text(seconds) << ")\n";
  return kExitOk;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto options = std::make_shared<SweepOptions>();
  SweepOptions& o = *options;
  CLI::App* app = parent.add_subcommand(
      "sweep", "run time against error over modes x divs x sizes: CSV, JSON, a Pareto plot, llvmpipe beside");
  app->add_option("--scene", o.scene, "a built-in scene or a JSON scene file (--divs replaces its sphere divs)")
      ->type_name("NAME|FILE")
      ->capture_default_str();
  app->add_option("--shading", o.shading, "modes, comma-separated")
      ->type_name("MODES")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"flat", "gouraud", "phong", "curved"}).description(""));
  o.divs_option = app->add_option("--divs", o.divs, "sphere tessellations, comma-separated, each 3..4096")
                      ->type_name("LIST")
                      ->delimiter(',')
                      ->capture_default_str()
                      ->check(CLI::Range(3, 4096).description(""));
  o.sizes_option = app->add_option("--sizes", o.sizes, "canvas sizes WxH, comma-separated")
                       ->type_name("LIST")
                       ->delimiter(',')
                       ->capture_default_str();
  app->add_option("--rings", o.rings,
                  "sphere meshes, comma-separated, each a series: y (the book's rings), angle (rings even in "
                  "latitude), icosphere (the frequency giving about as many triangles as the rings)")
      ->type_name("LIST")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "angle", "icosphere"}).description(""));
  app->add_option("--floor-divs", o.floor_divs,
                  "the spheres floor as N x N quads, comma-separated, each 1..1024 (1: the book's two triangles)")
      ->type_name("LIST")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(1, 1024).description(""));
  app->add_option(
         "--quality", o.quality,
         "facet's shading qualities, comma-separated, each a series of its own (" + std::string(kQualityHelp) + ")")
      ->type_name("LIST")
      ->delimiter(',')
      ->capture_default_str();
  app->add_flag("--quick", o.quick, "a short sweep: divs 4,15,60 at 300x300, 60 ms a point (options given win)");
  app->add_option("--threads", o.threads, "threads of the fast renderer, the ray tracer and llvmpipe; 0 = all cores")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(0, 256).description(""));
  app->add_option("--isa", o.isa,
                  "kernels of the fast renderer: auto, scalar, sse4.2, avx2, avx512 or neon; those the build has "
                  "(FACET_ISAS)")
      ->type_name("NAME")
      ->capture_default_str()
      ->check(CLI::IsMember(isa_names()).description(""));
  app->add_option("--frames", o.frames,
                  "exactly N timed frames a point after one warm-up (default: at least 5, until --min-ms)")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000).description(""));
  o.min_ms_option = app->add_option("--min-ms", o.min_ms, "without --frames: time at least this long a point (ms)")
                        ->type_name("MS")
                        ->capture_default_str()
                        ->check(CLI::Range(0.0, 1e6).description(""));
  app->add_option("--interior", o.interior, "leave out pixels within K pixels of an object boundary of the reference")
      ->type_name("K")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000).description(""));
  app->add_flag("--no-reference", o.no_reference, "skip the error against the reference rasterizer");
  app->add_option("--reference-max-divs", o.reference_max_divs,
                  "measure against the reference rasterizer only up to this divs")
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(3, 4096).description(""));
  app->add_option("--peer", o.peer, "also measure llvmpipe (the facet_llvmpipe_peer program), interleaved")
      ->type_name("llvmpipe")
      ->check(CLI::IsMember({"llvmpipe"}).description(""));
  app->add_option("--peer-path", o.peer_path, "the peer program (default: facet_llvmpipe_peer next to facet)")
      ->type_name("FILE");
  app->add_option("--out", o.out, "output prefix: writes PREFIX.csv, PREFIX.json, PREFIX.gp and PREFIX.png")
      ->type_name("PREFIX")
      ->capture_default_str();
  app->add_option("--plotter", o.plotter, "gnuplot program (name on PATH or path)")
      ->type_name("PROGRAM")
      ->capture_default_str();
  app->add_option("--target-rmse", o.target_rmse, "summary: the cheapest point reaching this RMSE (levels)")
      ->type_name("LEVELS")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 255.0).description(""));
  app->add_option("--budget-ms", o.budget_ms, "summary: the lowest error within this many ms per frame")
      ->type_name("MS")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9).description(""));
  app->add_flag("--quiet", o.quiet, "no progress on stderr");
  app->footer(std::string("Error is measured over the interior (compare --interior) against the ray tracer, run\n"
                          "once per size (it traces true spheres and the floor's plane, which no tessellation\n"
                          "changes), and against the reference rasterizer for each point. The plot and the\n"
                          "summary use the ray tracer's RMSE over all objects. Without gnuplot the sweep says\n"
                          "so and still writes CSV, JSON and the script.\n") +
              kSweepColumns + "\nExit status: 0 ok; 2 usage, scene parse or validation error; 1 other failures.");
  return {app, [options] { return run_sweep(*options); }};
}

}  // namespace facet::cli
