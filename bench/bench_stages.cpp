// Each stage of the fast path alone (docs/performance.md), single-threaded, over the built-in
// `spheres` scene: the cost of one stage without the others, the worker pool or flushes.
//
// Stages:
//   geometry  pipeline::setup_triangles over every visible instance in chunks of 4096
//             triangles, into one triangle store big enough for the whole frame;
//   binning   TileBins::reset + TileBins::bin of every stored record (records prepared once
//             by the geometry stage, outside the timed loop);
//   raster    tile pass 1 (TilePasses::rasterize: tile clear, coverage, 1/z, winners) over
//             every non-empty tile (bins prepared outside the timed loop), no shading;
//   shade     tile pass 2 (TilePasses::shade) over every tile from per-tile scratches that
//             pass 1 filled once outside the timed loop (pass 2 only reads them and the
//             depth, so every iteration does the same work); the scratches (80 KiB a tile)
//             come from memory, not from the cache;
//   tile      both passes per non-empty tile (ShadeKernels::tile), as the renderer runs
//             them: pass 2 reads what pass 1 just wrote. tile - raster is pass 2 in place.
// The kernels are those of the best ISA this CPU has (the label names it).
//
// Names:   stage/<stage>/spheres/<mode>/<W>x<H>/divs=<d>/threads=1
// Default: with no --benchmark_filter, a short subset runs (all five stages, Phong,
//          600x600 and 1920x1080, divs 15 and 150, with the quality and keyed points
//          below: 124 benchmarks, a few minutes).
// Full matrix (5 stages x 4 modes x 3 sizes x divs 15/150/700 and the points below: 366
//          benchmarks; sphere(700)
//          takes seconds to build, and the store holds every input triangle at once,
//          ~140 bytes each: 0.4 GB at divs 700):
//          bench_stages --benchmark_filter=all
// Phong shade and tile at other qualities: <name>/quality=<q>. The keyed pass 2 variants (divs 15
//          and 150): <name>/lights=<book|directional|matte|ambient>/quality=<standard|
//          fastest>/kernel=<keyed|general>, the scene with the point light removed, every
//          material matte, or ambient light alone; "general" runs the general kernel on the
//          same frame (the plain names run the frame's keyed variant, as the renderer does).
// ISA:     --isa=<scalar|sse4.2|avx2|avx512> runs that row's kernels (default: the best this
//          CPU has); a row that is not built or not supported is refused.
// Examples:
//          bench_stages --benchmark_filter='stage/raster/'
//          bench_stages --benchmark_filter='/phong/1920x1080/divs=700/'
//
// Time is the benchmark thread's CPU time (the stage runs on it alone; the machine may be
// shared). Counters (rates, per CPU second of the stage): triangles/s = input triangles of
// the visible instances (geometry) or stored records (binning, raster); pixels/s = pixels
// shaded (shade). Also: records and bin entries per frame (binning, raster), pixels per
// frame (shade).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "binning/tile_bins.hpp"
#include "facet/builtin_scenes.hpp"
#include "facet/renderer.hpp"
#include "shading/batch_lighting.hpp"
#include "geometry/camera_space.hpp"
#include "geometry/geometry_stage.hpp"
#include "geometry/instance_cull.hpp"
#include "kernels/kernels.hpp"
#include "shading/light_key.hpp"
#include "tile/tile_frame.hpp"
#include "tile/tile_stage.hpp"
#include "support/bench_main.hpp"

namespace {

using namespace facet;
using namespace facet::pipeline;

constexpr const char* kDefaultFilter = "^stage/[a-z]+/spheres/phong/(600x600|1920x1080)/divs=(15|150)/";
constexpr std::uint32_t kChunkTriangles = 4096;  // as the renderer's chunks

Isa g_isa = Isa::automatic;  // --isa; automatic: best_isa()

enum class Stage { geometry, binning, raster, shade, tile };
const char* to_string(Stage s) {
  switch (s) {
    case Stage::geometry: return "geometry";
    case Stage::binning: return "binning";
    case Stage::raster: return "raster";
    case Stage::tile: return "tile";
    default: return "shade";
  }
}

// The scene's lights and materials: the book's (ambient, point, directional; specular
// spheres), or with the point light removed, every material matte, or ambient light alone:
// the cases the keyed pass 2 variants serve (docs/design.md, "Kernel variants keyed on the
// frame").
enum class Lighting { book, directional, matte, ambient };
const char* to_string(Lighting l) {
  switch (l) {
    case Lighting::book: return "book";
    case Lighting::directional: return "directional";
    case Lighting::matte: return "matte";
    default: return "ambient";
  }
}

void apply_lighting(Scene& scene, Lighting l) {
  if (l == Lighting::matte)
    for (Instance& in : scene.instances) in.specular = kMatte;
  std::erase_if(scene.lights, [l](const Light& light) {
    return (l == Lighting::directional && light.type == LightType::point) ||
           (l == Lighting::ambient && light.type != LightType::ambient);
  });
}

struct Config {
  Shading shading;
  int width, height, divs;
  Lighting lighting = Lighting::book;
  bool operator==(const Config&) const = default;
};

// One frame's worth of every stage's input and output, as the renderer lays them out
// (Renderer::Impl::configure), but with a store big enough that nothing ever flushes.
struct Frame {
  Config config{};
  Isa isa = Isa::scalar;
  Scene scene;
  simd::LightSet lights{};
  ViewSetup view{};
  std::vector<InstanceGeometry> instances;
  std::uint64_t triangles_in = 0;
  std::uint32_t capacity = 0, records = 0;
  std::vector<std::byte> arena;
  TriangleStore store;
  std::unique_ptr<VertexCache> cache = std::make_unique<VertexCache>();
  TileBins bins;
  std::uint64_t bin_entries = 0;
  int tiles_x = 0, tiles_y = 0;
  std::vector<float> depth;
  std::vector<std::uint32_t> tile_epoch;
  std::vector<std::uint8_t> color;
  TileFrame tf{};
  TilePasses passes{};
  std::vector<TileScratch> scratch;  // shade: one per tile
  bool scratch_ready = false;

  // The geometry stage over the whole scene into records [0, records). False when the
  // store ran full (cannot happen with the capacity chosen below unless clipping explodes).
  bool run_geometry() {
    std::uint32_t used = 0;
    for (const InstanceGeometry& g : instances) {
      cache->clear();  // per instance, as the renderer does
      const std::uint32_t ntri = std::uint32_t(g.mesh.triangle_count);
      for (std::uint32_t begin = 0; begin < ntri;) {
        const std::uint32_t end = std::min(ntri, begin + kChunkTriangles);
        TriangleSink sink{store.raster, store.shade, used, capacity - used, 0};
        ChunkCounts counts;
        const std::uint32_t stop = setup_triangles(view, g, begin, end, *cache, sink, counts);
        used += sink.count;
        if (stop == begin && sink.count == 0 && begin < end) return false;
        begin = stop;
      }
    }
    records = used;
    return true;
  }

  // Bins every record; false when the pool ran dry.
  bool run_binning() {
    bins.reset(tiles_x, tiles_y);
    for (std::uint32_t i = 0; i < records; ++i)
      if (bins.bin(store.raster[i], i, 0) != TileBins::kNone) return false;
    return true;
  }
};

// The frame for `c`, prepared once and kept while benchmarks of the same config follow.
Frame* prepare(const Config& c, std::string& error) {
  static std::unique_ptr<Frame> current;
  if (current && current->config == c) return current.get();
  // Keep the scene when only the mode or the size change (sphere(700) takes seconds).
  Scene kept;
  const bool same_scene = current && current->config.divs == c.divs && current->config.lighting == c.lighting;
  if (same_scene) kept = std::move(current->scene);
  current.reset();
  current = std::make_unique<Frame>();
  Frame& f = *current;
  f.config = c;
  if (same_scene) {
    f.scene = std::move(kept);
  } else if (const Status st = make_builtin_scene("spheres", c.divs, f.scene); !st.ok()) {
    error = "make_builtin_scene: " + std::string(st.message);
    current.reset();
    return nullptr;
  } else {
    apply_lighting(f.scene, c.lighting);
  }
  f.isa = g_isa == Isa::automatic ? best_isa() : g_isa;
  f.lights = light_set_in_camera_space(f.scene);
  f.view = ViewSetup{c.width,
                     c.height,
                     c.shading,
                     &f.lights,
                     kernels_for(f.isa).at(kQualityStandard).light_batch[0],
                     kernels_for(f.isa).triangle_cull};
  f.view.survivor_setup = kernels_for(f.isa).survivor_setup;
  f.view.curved_setup = kernels_for(f.isa).curved_setup;

  // The visible instances, culled as Renderer::render does.
  std::uint64_t chunks = 0;
  for (std::size_t ii = 0; ii < f.scene.instances.size(); ++ii) {
    const std::optional<InstanceGeometry> g = visible_instance(f.scene, ii, c.width, c.height);
    if (!g) continue;
    f.instances.push_back(*g);
    f.triangles_in += g->mesh.triangle_count;
    chunks += (g->mesh.triangle_count + kChunkTriangles - 1) / kChunkTriangles;
  }

  // Store: every input triangle once, plus room for near-clip pieces and each chunk's
  // stop margin (setup_triangles stops with fewer than 2 * kMaxPiecesPerTriangle free).
  const std::uint64_t capacity = f.triangles_in + (chunks + 1) * 4 * kMaxPiecesPerTriangle + 1024;
  auto fail = [&](const char* why) -> Frame* {
    error = why;
    current.reset();
    return nullptr;
  };
  if (capacity > (std::uint64_t(1) << 30)) return fail("scene too large for the bench's store");
  // Laid out for the mode, as the renderer lays its arena out per frame.
  const int planes = attribute_planes(c.shading);
  f.arena.assign(std::size_t(capacity) * record_bytes(planes), std::byte{0});
  f.store = lay_out_triangle_store(f.arena.data(), f.arena.size(), planes, c.shading == Shading::curved);
  f.capacity = f.store.capacity;
  if (!f.run_geometry()) return fail("geometry: the bench's triangle store ran full");

  // Bins: enough blocks for every (record, tile) pair of the frame at once.
  f.tiles_x = tiles_for(c.width);
  f.tiles_y = tiles_for(c.height);
  const int tiles = f.tiles_x * f.tiles_y;
  for (std::uint32_t i = 0; i < f.records; ++i) {
    const RasterRecord& r = f.store.raster[i];
    f.bin_entries += std::uint64_t(r.x1 / kTileSize - r.x0 / kTileSize + 1) * (r.y1 / kTileSize - r.y0 / kTileSize + 1);
  }
  f.bins.allocate(std::size_t(f.bin_entries / BinBlock::kEntries) + std::size_t(tiles) + 1, tiles);
  if (!f.run_binning()) return fail("binning: the bench's bin pool ran dry");

  f.depth.assign(std::size_t(tiles) * kTileSize * kTileSize, 0.0f);
  f.tile_epoch.assign(std::size_t(tiles), 0u);
  f.color.assign(std::size_t(c.width) * c.height * 4, 0);
  f.tf = make_tile_frame(f.store, f.bins, TileDepth{f.depth.data(), f.tile_epoch.data(), 0},
                         ColorView{f.color.data(), c.width, c.height, std::ptrdiff_t(c.width) * 4}, IdView{}, c.shading,
                         f.lights, f.scene.background);
  f.passes = kernels_for(f.isa).passes(kQualityStandard);
  return &f;
}

// Pass 1 over every tile into its own scratch, once: the shade stage's input.
void prepare_scratch(Frame& f) {
  if (f.scratch_ready) return;
  const int tiles = f.tiles_x * f.tiles_y;
  f.scratch.resize(std::size_t(tiles));
  ++f.tf.epoch;
  for (int tile = 0; tile < tiles; ++tile) f.passes.rasterize(f.tf, tile, f.scratch[std::size_t(tile)]);
  f.scratch_ready = true;
}

// The pass 2 variant the renderer picks for the frame (keyed), or the general kernel.
int frame_variant(const Frame& f, const Config& c, bool keyed) {
  bool any_specular = false;
  for (const Instance& in : f.scene.instances) any_specular = any_specular || in.specular != kMatte;
  return ShadeKernels::tile_index(c.shading, simd::light_key_for(f.lights, any_specular), keyed);
}

// `quality`: the shading quality of the shade stage (facet/quality.hpp); the other stages
// run at the standard one. `keyed`: the shade stage runs the pass 2 variant of the frame's
// light key, as the renderer does (false: the general kernel).
void bench_stage(benchmark::State& state, Stage stage, const Config& c, ShadingQuality quality = kQualityStandard,
                 bool keyed = true) {
  std::string error;
  Frame* frame = prepare(c, error);
  if (!frame) {
    state.SkipWithError(error.c_str());
    return;
  }
  Frame& f = *frame;
  const int tiles = f.tiles_x * f.tiles_y;
  using benchmark::Counter;
  double triangles = 0, pixels = 0;
  switch (stage) {
    case Stage::geometry:
      for (auto _ : state) {
        if (!f.run_geometry()) {
          state.SkipWithError("geometry: the store ran full");
          break;
        }
        benchmark::DoNotOptimize(f.store.raster);
        benchmark::ClobberMemory();
        triangles += double(f.triangles_in);
      }
      break;
    case Stage::binning:
      for (auto _ : state) {
        if (!f.run_binning()) {
          state.SkipWithError("binning: the pool ran dry");
          break;
        }
        benchmark::ClobberMemory();
        triangles += double(f.records);
      }
      break;
    case Stage::raster: {
      const auto owned = std::make_unique<TileScratch>();
      TileScratch& scratch = *owned;
      for (auto _ : state) {
        ++f.tf.epoch;  // every tile is cleared on its first touch, as in a frame
        for (int tile = 0; tile < tiles; ++tile) {
          if (f.bins.tile_empty(tile)) continue;
          f.passes.rasterize(f.tf, tile, scratch);
          benchmark::DoNotOptimize(scratch.cx1);
        }
        benchmark::ClobberMemory();
        triangles += double(f.records);
      }
      break;
    }
    case Stage::tile: {
      // Both passes per tile, as the renderer runs them: pass 2 reads the scratch pass 1
      // just wrote, in cache. tile - raster is pass 2 in place.
      const TileKernel run = kernels_for(f.isa).at(quality).tile[frame_variant(f, c, keyed)];
      for (auto _ : state) {
        ++f.tf.epoch;
        TileCounts counts;
        for (int tile = 0; tile < tiles; ++tile) {
          if (f.bins.tile_empty(tile)) continue;
          run(f.tf, tile, counts);
        }
        benchmark::DoNotOptimize(f.color.data());
        benchmark::ClobberMemory();
        pixels += double(counts.fragments);
      }
      state.counters["pixels/s"] = Counter(pixels, Counter::kIsRate);
      state.counters["pixels"] = Counter(pixels, Counter::kAvgIterations);
      break;
    }
    case Stage::shade: {
      prepare_scratch(f);
      const TileShadeFn shade = kernels_for(f.isa).at(quality).shade[frame_variant(f, c, keyed)];
      for (auto _ : state) {
        TileCounts counts;
        for (int tile = 0; tile < tiles; ++tile) shade(f.tf, tile, f.scratch[std::size_t(tile)], counts);
        benchmark::DoNotOptimize(f.color.data());
        benchmark::ClobberMemory();
        pixels += double(counts.fragments);
      }
      state.counters["pixels/s"] = Counter(pixels, Counter::kIsRate);
      state.counters["pixels"] = Counter(pixels, Counter::kAvgIterations);
      break;
    }
  }
  if (stage != Stage::shade && stage != Stage::tile) state.counters["triangles/s"] = Counter(triangles, Counter::kIsRate);
  if (stage == Stage::binning || stage == Stage::raster) {
    state.counters["records"] = Counter(double(f.records));
    state.counters["bin_entries"] = Counter(double(f.bin_entries));
  }
  state.SetLabel(facet::to_string(f.isa));
}

void register_matrix() {
  const Shading modes[] = {Shading::flat, Shading::gouraud, Shading::phong, Shading::curved};
  const std::pair<int, int> sizes[] = {{600, 600}, {1920, 1080}, {3840, 2160}};
  const int divs_list[] = {15, 150, 700};
  const Stage stages[] = {Stage::geometry, Stage::binning, Stage::raster, Stage::shade, Stage::tile};
  // Registered so that benchmarks sharing a prepared frame (same divs, size, mode) run
  // one after another: each frame is prepared once.
  for (int divs : divs_list)
    for (auto [w, h] : sizes)
      for (Shading mode : modes)
        for (Stage stage : stages) {
          char name[160];
          std::snprintf(name, sizeof name, "stage/%s/spheres/%s/%dx%d/divs=%d/threads=1", to_string(stage),
                        facet::to_string(mode), w, h, divs);
          const Config c{mode, w, h, divs};
          benchmark::RegisterBenchmark(name, [stage, c](benchmark::State& s) { bench_stage(s, stage, c); })
              ->Unit(benchmark::kMillisecond);
          // Phong's per-pixel shading at the other named qualities (the standard one is above), and
          // fastest's pair with the divide for z (what Recip::estimate buys).
          if ((stage != Stage::shade && stage != Stage::tile) || mode != Shading::phong) continue;
          const ShadingQuality fastest_divide{SpecularPow::fast, InvSqrt::estimate};
          for (ShadingQuality q : {kQualityExact, kQualityFast, fastest_divide, kQualityFastest, kQualityCoarse}) {
            const std::string named = std::string(name) + "/quality=" + facet::to_string(q);
            benchmark::RegisterBenchmark(named.c_str(), [stage, c, q](benchmark::State& s) {
              bench_stage(s, stage, c, q);
            })->Unit(benchmark::kMillisecond);
          }
          if (stage != Stage::shade) continue;
          // The keyed variants against the general kernel, per lighting, at the keyed levels.
          if (divs == 700) continue;
          for (Lighting l : {Lighting::book, Lighting::directional, Lighting::matte, Lighting::ambient})
            for (ShadingQuality q : {kQualityStandard, kQualityFastest})
              for (bool keyed : {true, false}) {
                Config lc = c;
                lc.lighting = l;
                const std::string named = std::string(name) + "/lights=" + to_string(l) +
                                          "/quality=" + facet::to_string(q) + (keyed ? "/kernel=keyed" : "/kernel=general");
                benchmark::RegisterBenchmark(named.c_str(), [lc, q, keyed](benchmark::State& s) {
                  bench_stage(s, Stage::shade, lc, q, keyed);
                })->Unit(benchmark::kMillisecond);
              }
        }
}

}  // namespace

int main(int argc, char** argv) {
  // --isa=NAME, taken out before Google Benchmark parses the rest.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (!a.starts_with("--isa=")) {
      argv[kept++] = argv[i];
      continue;
    }
    const std::string_view name = a.substr(6);
    for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon})
      if (name == facet::to_string(isa)) g_isa = isa;
    if (g_isa == Isa::automatic || !isa_supported(g_isa)) {
      std::fprintf(stderr, "bench_stages: --isa=%.*s is not a row this build has and this CPU runs\n", int(name.size()),
                   name.data());
      return 2;
    }
  }
  argc = kept;
  register_matrix();
  return facet::bench::run_benchmarks(argc, argv, kDefaultFilter);
}
