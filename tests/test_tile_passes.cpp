// The tile stage's two passes run one by one (TilePasses: rasterize into a TileScratch,
// then shade) give the same tile depth, color and ids, bit for bit, as the renderer's
// TileKernel (both passes in one call), on the built-in scenes, three modes and every ISA
// this CPU supports. The triangles come from the geometry stage and one binning of the
// whole frame (no flush), as bench_stages prepares them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "binning/tile_bins.hpp"
#include "facet/renderer.hpp"
#include "shading/batch_lighting.hpp"
#include "geometry/camera_space.hpp"
#include "geometry/geometry_stage.hpp"
#include "geometry/instance_cull.hpp"
#include "support/scene_cache.hpp"
#include "kernels/kernels.hpp"
#include "tile/tile_frame.hpp"
#include "tile/tile_stage.hpp"

using namespace facet;
using namespace facet::pipeline;

namespace {

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

const char* isa_name(Isa isa) { return to_string(isa); }

// Every stored triangle of one frame of `scene`, binned once.
struct BinnedFrame {
  std::vector<std::byte> arena;
  TriangleStore store;
  TileBins bins;
  simd::LightSet lights{};
  int tiles_x = 0, tiles_y = 0;
  std::uint32_t records = 0;

  BinnedFrame(const Scene& scene, Shading mode, int width, int height, Isa isa) {
    lights = light_set_in_camera_space(scene);
    const ViewSetup view{width, height, mode, &lights, kernels_for(isa).at(kQualityStandard).light_batch[0]};
    std::size_t capacity = 1024;
    for (const Instance& inst : scene.instances) capacity += scene.models[inst.model].triangles.size() + 64;
    const int planes = attribute_planes(mode);
    arena.assign(capacity * record_bytes(planes), std::byte{0});
    store = lay_out_triangle_store(arena.data(), arena.size(), planes);
    auto cache = std::make_unique<VertexCache>();
    for (std::size_t ii = 0; ii < scene.instances.size(); ++ii) {
      const std::optional<InstanceGeometry> visible = visible_instance(scene, ii, width, height);
      if (!visible) continue;
      const InstanceGeometry& g = *visible;
      cache->clear();
      const std::uint32_t ntri = std::uint32_t(g.mesh.triangle_count);
      for (std::uint32_t begin = 0; begin < ntri;) {
        TriangleSink sink{store.raster, store.shade, records, store.capacity - records, 0};
        ChunkCounts counts;
        const std::uint32_t stop = setup_triangles(view, g, begin, std::min(ntri, begin + 4096), *cache, sink, counts);
        records += sink.count;
        REQUIRE(stop > begin);
        begin = stop;
      }
    }
    tiles_x = tiles_for(width);
    tiles_y = tiles_for(height);
    std::size_t entries = 0;
    for (std::uint32_t i = 0; i < records; ++i) {
      const RasterRecord& r = store.raster[i];
      entries += std::size_t(r.x1 / kTileSize - r.x0 / kTileSize + 1) * std::size_t(r.y1 / kTileSize - r.y0 / kTileSize + 1);
    }
    bins.allocate(entries / BinBlock::kEntries + std::size_t(tiles_x * tiles_y) + 1, tiles_x * tiles_y);
    bins.reset(tiles_x, tiles_y);
    std::uint32_t unbinned = 0;  // the pool is sized for every entry: none may be left over
    for (std::uint32_t i = 0; i < records; ++i) unbinned += bins.bin(store.raster[i], i, 0) != TileBins::kNone;
    REQUIRE(unbinned == 0);
  }
};

// One target of the tile stage: tile depth, color and ids, pre-filled with a pattern.
struct Target {
  std::vector<float> depth;
  std::vector<std::uint32_t> epoch;
  std::vector<std::uint8_t> color;
  std::vector<std::uint32_t> ids;
  TileFrame tf{};
  std::uint64_t fragments = 0;

  Target(const BinnedFrame& f, const Scene& scene, Shading mode, int width, int height) {
    const int tiles = f.tiles_x * f.tiles_y;
    depth.assign(std::size_t(tiles) * kTileSize * kTileSize, -7.0f);
    epoch.assign(std::size_t(tiles), 0u);
    color.assign(std::size_t(width) * height * 4, 0x5A);
    ids.assign(std::size_t(width) * height, 0xDEADBEEFu);
    tf = make_tile_frame(f.store, f.bins, TileDepth{depth.data(), epoch.data(), 1},
                         ColorView{color.data(), width, height, std::ptrdiff_t(width) * 4},
                         IdView{ids.data(), width, height, width}, mode, f.lights, scene.background);
  }
};

}  // namespace

TEST_CASE("rasterize then shade equals the tile kernel, bit for bit, on every supported ISA") {
  struct Cell {
    const char* scene;
    int divs, width, height;
  };
  const Cell cells[] = {{"spheres", 15, 600, 600}, {"spheres", 150, 1000, 700}, {"shading", 15, 640, 480},
                        {"close-light", 60, 333, 257}};
  for (Isa isa : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon}) {
    if (!isa_supported(isa)) continue;
    const TileKernel kernel = kernels_for(isa).at(kQualityStandard).tile[0];
    const TilePasses passes = kernels_for(isa).passes(kQualityStandard);
    for (const Cell& c : cells) {
      const Scene& scene = facet::test::builtin_scene(c.scene, c.divs);
      for (Shading mode : kModes) {
        INFO("isa ", isa_name(isa), ", ", c.scene, " divs ", c.divs, " ", c.width, "x", c.height, ", mode ",
             to_string(mode));
        const BinnedFrame f(scene, mode, c.width, c.height, isa);
        REQUIRE(f.records > 0);
        Target one(f, scene, mode, c.width, c.height), two(f, scene, mode, c.width, c.height);
        auto scratch = std::make_unique<TileScratch>();
        for (int tile = 0; tile < f.tiles_x * f.tiles_y; ++tile) {
          TileCounts a, b;
          kernel(one.tf, tile, a);
          passes.rasterize(two.tf, tile, *scratch);
          passes.shade(two.tf, tile, *scratch, b);
          one.fragments += a.fragments;
          two.fragments += b.fragments;
        }
        CHECK(one.fragments > 0);  // identical blank frames would prove nothing
        CHECK(one.fragments == two.fragments);
        CHECK(std::memcmp(one.depth.data(), two.depth.data(), one.depth.size() * sizeof(float)) == 0);
        CHECK(one.color == two.color);
        CHECK(one.ids == two.ids);
        std::size_t background = 0;
        for (std::uint32_t id : one.ids) background += id == 0;
        CHECK(background > 0);  // the clear ran (pattern replaced)
      }
    }
  }
}
