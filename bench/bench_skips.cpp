// What each skip of the fast renderer saves (RendererSettings::skips), as a ratio taken in
// one run: every iteration renders the frame with all skips on and then with one skip
// off, on two renderers side by side, and times each call alone, so both halves see the
// same machine state. Counters: on_ms and off_ms (medians of the iterations), ratio =
// off_ms / on_ms (above 1: the skip saves that factor), and what the skip skipped in the
// frame with it on (FrameStats).
//
// Names:   skips/<scene>/<mode>/<W>x<H>/<skip>_off
// Scenes:  overdraw_f2b_N, overdraw_b2f_N: N quads filling the view, front to back or back
//          to front (N = 1, 4, 16, 64); behind_1000: 1,000 spheres behind the camera (and
//          empty: the same renderer on a scene with no instances, skip "none"); far_sphere:
//          a divs 700 sphere far away, covering a few hundred pixels; spheres: the book's, at
//          600x600 and 1920x1080; spheres_divs150: the same at divs 150, 600x600. Every
//          scene is rendered prepared (PreparedScene), as `facet render` does.
// Unchanged tiles (RendererSettings::keep_unchanged_tiles, opt-in, so "off" is the
// default renderer): skips/moving_sphere_divsD/<mode>/<W>x<H>/unchanged_tiles_off, the
// book's `spheres` at divs D with one small sphere crossing the view, 100 frames an
// iteration into the same views, each frame rendered by both renderers in turn; on_ms and
// off_ms are medians of the 100-frame sums, tiles_unchanged the mean per frame of tiles;
// skips/moving_light_divsD/...: the point light moves instead, so every tile changes
// every frame and the ratio is what hashing the tiles costs (below 1).
// Examples:
//          bench_skips --benchmark_filter='overdraw_f2b'
//          bench_skips --benchmark_filter='tile_depth_off'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/renderer.hpp"
#include "support/bench_main.hpp"

namespace {

using namespace facet;

constexpr const char* kDefaultFilter = "^skips/";

// N quads (two triangles each) filling a 16:9 view at depths 2, 3, ...: front to back in
// submission order, or the reverse.
Scene overdraw(int n, bool front_to_back) {
  Scene s;
  s.width = 1920, s.height = 1080;
  Model m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.normals = {{0, 0, -1}};
  // This winding faces a camera looking down +z.
  m.triangles = {Triangle{{0, 2, 1}, {0, 0, 0}, Color8{200, 120, 60}}, Triangle{{0, 3, 2}, {0, 0, 0}, Color8{200, 120, 60}}};
  compute_bounds(m);
  s.models.push_back(m);
  for (int i = 0; i < n; ++i) {
    const int k = front_to_back ? i : n - 1 - i;
    Instance in;
    in.scale = float(2 + k);
    in.position = {0, 0, float(2 + k)};
    in.specular = 10;
    s.instances.push_back(in);
  }
  s.lights = {Light{LightType::ambient, 0.2f, {}}, Light{LightType::point, 0.6f, {1, 2, 0}}};
  return s;
}

Scene spheres_behind(int n) {
  Scene s;
  s.width = 1920, s.height = 1080;
  s.models.push_back(make_sphere(15, Color8{0, 0, 200}));
  for (int i = 0; i < n; ++i) {
    Instance in;
    in.position = {float(i % 10 - 5), float(i / 10 % 10 - 5), float(-5 - i / 100)};
    s.instances.push_back(in);
  }
  s.lights = {Light{LightType::ambient, 1.0f, {}}};
  return s;
}

Scene far_sphere() {
  Scene s;
  s.width = 1920, s.height = 1080;
  s.models.push_back(make_sphere(700, Color8{0, 200, 0}));
  Instance in;
  in.position = {0, 0, 200};
  in.specular = 50;
  s.instances.push_back(in);
  s.lights = {Light{LightType::ambient, 0.2f, {}}, Light{LightType::directional, 0.6f, {1, 4, -4}}};
  return s;
}

struct Skip {
  const char* name;
  bool SkipSettings::*field;  // nullptr: nothing off (the scene against itself)
};
// "none" turns nothing off: its ratio is what the order of the two calls alone gives.
constexpr Skip kSkips[] = {{"none", nullptr},
                           {"instance_cull", &SkipSettings::instance_cull},
                           {"cluster_cull", &SkipSettings::cluster_cull},
                           {"small_triangle_cull", &SkipSettings::small_triangle_cull},
                           {"accepted_rectangle", &SkipSettings::accepted_rectangle},
                           {"block_level", &SkipSettings::block_level},
                           {"tile_depth", &SkipSettings::tile_depth},
                           {"covered_clear", &SkipSettings::covered_clear},
                           {"block_depth", &SkipSettings::block_depth},
                           {"covered_drop", &SkipSettings::covered_drop},
                           {"depth_in_cache", &SkipSettings::depth_in_cache}};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[(v.size() - 1) / 2];
}

void bench_skip(benchmark::State& state, const Scene& on_scene, const Scene& off_scene, Shading mode,
                bool SkipSettings::*field) {
  RendererSettings settings;
  settings.max_width = on_scene.width, settings.max_height = on_scene.height, settings.threads = 2;
  std::unique_ptr<Renderer> on, off;
  RendererSettings off_settings = settings;
  if (field) off_settings.skips.*field = false;
  if (!Renderer::create(settings, on).ok() || !Renderer::create(off_settings, off).ok()) {
    state.SkipWithError("Renderer::create failed");
    return;
  }
  // Prepared, as an embedder drawing the same scene every frame would (and as `facet
  // render` does): validated once, with the clusters' bounds.
  PreparedScene on_prepared, off_prepared;
  if (!PreparedScene::prepare(on_scene, on_prepared).ok() || !PreparedScene::prepare(off_scene, off_prepared).ok()) {
    state.SkipWithError("PreparedScene::prepare failed");
    return;
  }
  std::vector<std::uint8_t> pixels(std::size_t(on_scene.width) * on_scene.height * 4);
  const ColorView color{pixels.data(), on_scene.width, on_scene.height, std::ptrdiff_t(on_scene.width) * 4};
  FrameStats stats, off_stats;
  if (!on->render(on_prepared, mode, color, {}, {}, &stats).ok() ||
      !off->render(off_prepared, mode, color, {}, {}, &off_stats).ok()) {
    state.SkipWithError("render failed");
    return;
  }
  std::vector<double> on_ms, off_ms;
  on_ms.reserve(1 << 14), off_ms.reserve(1 << 14);
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    (void)on->render(on_prepared, mode, color, {}, {}, &stats);
    const auto t1 = Clock::now();
    (void)off->render(off_prepared, mode, color, {}, {}, &off_stats);
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(pixels.data());
    if (on_ms.size() < on_ms.capacity()) {
      on_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      off_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
  }
  const double a = median(on_ms), b = median(off_ms);
  state.counters["on_ms"] = a;
  state.counters["off_ms"] = b;
  state.counters["ratio"] = a > 0 ? b / a : 0;
  state.counters["instances_culled"] = double(stats.instances_culled);
  state.counters["back_cluster"] = double(stats.culled_back_cluster);
  state.counters["between_centers"] = double(stats.culled_between_centers);
  state.counters["pairs_whole"] = double(stats.tile_pairs_whole);
  state.counters["blocks_rejected"] = double(stats.blocks_rejected);
  state.counters["depth_culled"] = double(stats.triangles_depth_culled);
  state.counters["blocks_depth_culled"] = double(stats.blocks_depth_culled);
  state.counters["dropped"] = double(stats.triangles_dropped);
  state.counters["depth_rejected"] = double(stats.fragments_depth_rejected);
  state.counters["clears_skipped"] = double(stats.clears_skipped);
}

// `scene` with a small sphere added, its last instance, moved by place_small_sphere.
Scene with_small_sphere(Scene scene) {
  scene.models.push_back(make_sphere(15, Color8{250, 240, 40}));
  Instance in;
  in.model = std::uint32_t(scene.models.size() - 1);
  in.scale = 0.1f;
  in.specular = 20;
  scene.instances.push_back(in);
  return scene;
}
// Frame i of 100: left to right across the view in front of the big spheres.
void place_small_sphere(Scene& scene, int i) {
  scene.instances.back().position = {-1.2f + 0.024f * float(i), 0.7f, 2.6f};
}
// The light moving instead: every frame steps the point lights along x (never back).
void step_light(Scene& scene) {
  for (Light& l : scene.lights)
    if (l.type == LightType::point) l.vector.x += 0.001f;
}

void bench_unchanged_tiles(benchmark::State& state, const Scene& base, Shading mode, bool move_light) {
  constexpr int kSequence = 100;
  Scene scene = base;
  RendererSettings settings;
  settings.max_width = scene.width, settings.max_height = scene.height, settings.threads = 2;
  RendererSettings on_settings = settings;
  on_settings.keep_unchanged_tiles = true;
  std::unique_ptr<Renderer> on, off;
  if (!Renderer::create(on_settings, on).ok() || !Renderer::create(settings, off).ok()) {
    state.SkipWithError("Renderer::create failed");
    return;
  }
  // Each renderer its own views: the renderer keeping tiles is promised they stay its own.
  const std::size_t bytes = std::size_t(scene.width) * scene.height * 4;
  std::vector<std::uint8_t> on_pixels(bytes), off_pixels(bytes);
  const ColorView on_color{on_pixels.data(), scene.width, scene.height, std::ptrdiff_t(scene.width) * 4};
  const ColorView off_color{off_pixels.data(), scene.width, scene.height, std::ptrdiff_t(scene.width) * 4};
  FrameStats stats;
  place_small_sphere(scene, kSequence - 1);
  if (!on->render(scene, mode, on_color, {}, {}, &stats).ok() || !off->render(scene, mode, off_color).ok()) {
    state.SkipWithError("render failed");
    return;
  }
  std::vector<double> on_ms, off_ms;
  on_ms.reserve(1 << 12), off_ms.reserve(1 << 12);
  std::uint64_t unchanged = 0, frames = 0, tiles = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    double on_sum = 0, off_sum = 0;
    for (int i = 0; i < kSequence; ++i) {
      if (move_light) step_light(scene);
      else place_small_sphere(scene, i);
      const auto t0 = Clock::now();
      (void)on->render(scene, mode, on_color, {}, {}, &stats);
      const auto t1 = Clock::now();
      (void)off->render(scene, mode, off_color);
      const auto t2 = Clock::now();
      on_sum += std::chrono::duration<double, std::milli>(t1 - t0).count();
      off_sum += std::chrono::duration<double, std::milli>(t2 - t1).count();
      unchanged += stats.tiles_unchanged;
      tiles += stats.tiles_unchanged + stats.tiles_rasterized + stats.tiles_empty;
      ++frames;
    }
    benchmark::DoNotOptimize(on_pixels.data());
    benchmark::DoNotOptimize(off_pixels.data());
    if (on_ms.size() < on_ms.capacity()) on_ms.push_back(on_sum), off_ms.push_back(off_sum);
  }
  const double a = median(on_ms), b = median(off_ms);
  state.counters["on_ms"] = a;
  state.counters["off_ms"] = b;
  state.counters["ratio"] = a > 0 ? b / a : 0;
  state.counters["tiles_unchanged"] = frames ? double(unchanged) / double(frames) : 0;
  state.counters["tiles"] = frames ? double(tiles) / double(frames) : 0;
}

void register_all() {
  static std::vector<std::pair<std::string, Scene>> scenes;
  for (int n : {1, 4, 16, 64}) {
    scenes.emplace_back("overdraw_f2b_" + std::to_string(n), overdraw(n, true));
    scenes.emplace_back("overdraw_b2f_" + std::to_string(n), overdraw(n, false));
  }
  scenes.emplace_back("behind_1000", spheres_behind(1000));
  scenes.emplace_back("far_sphere", far_sphere());
  Scene spheres;
  if (make_builtin_scene("spheres", 15, spheres).ok()) {
    scenes.emplace_back("spheres", spheres);  // 600x600, the book's size
    spheres.width = 1920, spheres.height = 1080;
    scenes.emplace_back("spheres", spheres);
  }
  Scene dense;
  if (make_builtin_scene("spheres", 150, dense).ok()) scenes.emplace_back("spheres_divs150", dense);
  static Scene empty = spheres_behind(0);
  const Shading modes[] = {Shading::gouraud, Shading::phong};
  for (const auto& [scene_name, scene] : scenes) {
    for (Shading mode : modes) {
      for (const Skip& skip : kSkips) {
        char name[160];
        std::snprintf(name, sizeof name, "skips/%s/%s/%dx%d/%s_off", scene_name.c_str(), to_string(mode), scene.width,
                      scene.height, skip.name);
        const Scene* sc = &scene;
        const auto field = skip.field;
        benchmark::RegisterBenchmark(name, [sc, mode, field](benchmark::State& s) { bench_skip(s, *sc, *sc, mode, field); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  // 1,000 instances behind the camera against a scene with none: what the instance cull
  // leaves (off_ms / on_ms near 1: the culled instances cost next to nothing).
  const Scene* behind = &scenes[8].second;
  benchmark::RegisterBenchmark("skips/behind_1000_vs_empty/gouraud/1920x1080/none_off",
                               [behind](benchmark::State& s) { bench_skip(s, empty, *behind, Shading::gouraud, nullptr); })
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  static std::vector<std::pair<int, Scene>> moving;
  for (int divs : {15, 150}) {
    Scene base;
    if (!make_builtin_scene("spheres", divs, base).ok()) continue;
    base.width = 1920, base.height = 1080;
    moving.emplace_back(divs, with_small_sphere(base));
  }
  for (bool move_light : {false, true})
    for (const auto& [divs, scene] : moving)
      for (Shading mode : modes) {
        char name[160];
        std::snprintf(name, sizeof name, "skips/moving_%s_divs%d/%s/%dx%d/unchanged_tiles_off",
                      move_light ? "light" : "sphere", divs, to_string(mode), scene.width, scene.height);
        const Scene* sc = &scene;
        benchmark::RegisterBenchmark(name, [sc, mode, move_light](benchmark::State& s) {
          bench_unchanged_tiles(s, *sc, mode, move_light);
        })->UseRealTime()->Unit(benchmark::kMillisecond);
      }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  return facet::bench::run_benchmarks(argc, argv, kDefaultFilter);
}
