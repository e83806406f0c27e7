// Whole frames of the fast renderer (docs/performance.md) over the built-in scenes, the three
// shading modes, sizes 600x600 / 1920x1080 / 3840x2160, divs 15 / 150 / 700, threads 1 and 2,
// and the kernels of the best ISA this CPU has against the scalar (one-lane) build of the
// same algorithm.
//
// Names:   frame/<scene>/<mode>/<W>x<H>/divs=<d>/threads=<t>/isa=<best|scalar>
// Default: with no --benchmark_filter, a short subset runs (spheres, all modes, 600x600 and
//          1920x1080, divs 15 and 150, threads 2, best ISA: 12 benchmarks, about a minute).
// Full matrix (324 benchmarks, tens of minutes; sphere(700) scenes take seconds to build):
//          bench_frame --benchmark_filter=all
// Examples:
//          bench_frame --benchmark_filter='frame/spheres/phong/1920x1080/divs=150/'   # threads, ISA
//          bench_frame --benchmark_filter='/divs=700/threads=2/isa=best'
//
// Time is wall-clock (UseRealTime): the renderer's own oneTBB workers do the work, so the
// benchmark thread's CPU time would undercount. Counters: triangles/s (triangles of the
// instances not culled) and shaded pixels/s as rates, the stage split in ms per frame
// (FrameStats; bench_stages runs each stage alone), flushes per frame, the median and 99th
// percentile of the iterations' wall times (median_ms, p99_ms), and the renderer's memory. The label is the ISA in use.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "support/bench_main.hpp"

namespace {

using facet::FrameStats;
using facet::Isa;
using facet::Renderer;
using facet::RendererSettings;
using facet::Scene;
using facet::Shading;
using facet::Status;

constexpr const char* kDefaultFilter =
    "^frame/spheres/[a-z]+/(600x600|1920x1080)/divs=(15|150)/threads=2/isa=best/";

struct Config {
  std::string scene;
  Shading shading;
  int width, height, divs, threads;
  Isa isa;
};

// Scenes are built once per (name, divs) and shared by every benchmark that uses them.
const Scene* cached_scene(const std::string& name, int divs, std::string& error) {
  static std::map<std::pair<std::string, int>, Scene> cache;
  const auto key = std::make_pair(name, divs);
  auto it = cache.find(key);
  if (it == cache.end()) {
    Scene s;
    const Status st = facet::make_builtin_scene(name, divs, s);
    if (!st.ok()) {
      error = "make_builtin_scene: " + std::string(st.message);
      return nullptr;
    }
    it = cache.emplace(key, std::move(s)).first;
  }
  return &it->second;
}

void bench_frame(benchmark::State& state, const Config& c) {
  std::string error;
  const Scene* scene = cached_scene(c.scene, c.divs, error);
  if (!scene) {
    state.SkipWithError(error.c_str());
    return;
  }
  RendererSettings settings;
  settings.max_width = c.width;
  settings.max_height = c.height;
  settings.threads = c.threads;
  settings.isa = c.isa;
  std::unique_ptr<Renderer> renderer;
  if (const Status st = Renderer::create(settings, renderer); !st.ok()) {
    error = std::string("Renderer::create: ") + facet::to_string(st.code) + ": " + std::string(st.message);
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<std::uint8_t> pixels(std::size_t(c.width) * c.height * 4);
  const facet::ColorView color{pixels.data(), c.width, c.height, std::ptrdiff_t(c.width) * 4};

  FrameStats stats;
  // Warm-up: the first frame may allocate and touches every buffer once.
  if (const Status st = renderer->render(*scene, c.shading, color, {}, {}, &stats); !st.ok()) {
    error = std::string("render: ") + facet::to_string(st.code) + ": " + std::string(st.message);
    state.SkipWithError(error.c_str());
    return;
  }

  double triangles = 0, pixels_shaded = 0, geometry = 0, binning = 0, tile = 0, resolve = 0, flushes = 0;
  // Each iteration's wall time, for the median and 99th percentile beside Google
  // Benchmark's mean: reserved up front, so the timed loop does not allocate (the
  // iterations past the reservation are timed but not kept).
  std::vector<double> frame_ms;
  frame_ms.reserve(1 << 16);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const Status st = renderer->render(*scene, c.shading, color, {}, {}, &stats);
    if (!st.ok()) {
      state.SkipWithError("render failed during the timed loop");
      break;
    }
    benchmark::DoNotOptimize(pixels.data());
    benchmark::ClobberMemory();
    if (frame_ms.size() < frame_ms.capacity())
      frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    triangles += double(stats.triangles_in);
    pixels_shaded += double(stats.fragments_shaded);
    geometry += stats.geometry_ms;
    binning += stats.binning_ms;
    tile += stats.tile_ms;
    resolve += stats.resolve_ms;
    flushes += stats.flushes;
  }
  using benchmark::Counter;
  state.counters["triangles/s"] = Counter(triangles, Counter::kIsRate);
  state.counters["pixels/s"] = Counter(pixels_shaded, Counter::kIsRate);
  state.counters["geometry_ms"] = Counter(geometry, Counter::kAvgIterations);
  state.counters["binning_ms"] = Counter(binning, Counter::kAvgIterations);
  state.counters["tile_ms"] = Counter(tile, Counter::kAvgIterations);
  state.counters["resolve_ms"] = Counter(resolve, Counter::kAvgIterations);
  state.counters["flushes"] = Counter(flushes, Counter::kAvgIterations);
  std::sort(frame_ms.begin(), frame_ms.end());
  if (!frame_ms.empty()) {  // nearest rank, as `facet render --json`
    state.counters["median_ms"] = frame_ms[(frame_ms.size() - 1) / 2];
    state.counters["p99_ms"] = frame_ms[std::size_t(std::ceil(0.99 * double(frame_ms.size()))) - 1];
  }
  state.counters["memory_MiB"] = Counter(double(renderer->memory_bytes()) / (1 << 20));
  state.SetLabel(facet::to_string(renderer->isa()));
}

void register_matrix() {
  const char* scenes[] = {"spheres", "shading", "close-light"};
  const Shading modes[] = {Shading::flat, Shading::gouraud, Shading::phong};
  const std::pair<int, int> sizes[] = {{600, 600}, {1920, 1080}, {3840, 2160}};
  const int divs_list[] = {15, 150, 700};
  const int threads_list[] = {1, 2};
  const std::pair<Isa, const char*> isas[] = {{Isa::automatic, "best"}, {Isa::scalar, "scalar"}};
  for (const char* scene : scenes)
    for (Shading mode : modes)
      for (auto [w, h] : sizes)
        for (int divs : divs_list)
          for (int threads : threads_list)
            for (auto [isa, isa_name] : isas) {
              char name[160];
              std::snprintf(name, sizeof name, "frame/%s/%s/%dx%d/divs=%d/threads=%d/isa=%s", scene,
                            facet::to_string(mode), w, h, divs, threads, isa_name);
              const Config c{scene, mode, w, h, divs, threads, isa};
              benchmark::RegisterBenchmark(name, [c](benchmark::State& s) { bench_frame(s, c); })
                  ->UseRealTime()
                  ->Unit(benchmark::kMillisecond);
            }
}

}  // namespace

int main(int argc, char** argv) {
  register_matrix();
  return facet::bench::run_benchmarks(argc, argv, kDefaultFilter);
}
