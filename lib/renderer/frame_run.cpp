#include "renderer/frame_run.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include "geometry/instance_cull.hpp"
#include "resolve/resolve.hpp"
#include "tile/tile_frame.hpp"
#include "tile/tile_hash.hpp"

namespace facet::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Over every instance, drawn or culled: the key holds for each of the frame's flushes.
simd::LightKey frame_light_key(const SceneParts& scene, const simd::LightSet& lights) {
  bool any_specular = false;
  for (const Instance& in : scene.instances) any_specular = any_specular || in.specular != kMatte;
  return simd::light_key_for(lights, any_specular);
}

}  // namespace

FrameRun::FrameRun(Renderer::Impl& renderer, const SceneParts& scene, const PreparedScene* prepared, Shading shading,
                   const simd::LightSet& lights, const ColorView& color, const IdView& ids, const FrameRegion& band,
                   bool history)
    : m_(renderer),
      scene_(scene),
      prepared_(prepared),
      key_(frame_light_key(scene, lights)),
      view_{band.frame_width,
            band.frame_height,
            shading,
            &lights,
            renderer.shade->light_batch[ShadeKernels::light_batch_index(key_, renderer.settings.keyed_kernels)],
            renderer.kernels->triangle_cull,
            renderer.settings.skips.small_triangle_cull,
            BandWindow{band.x, band.y, color.width, color.height},
            renderer.kernels->survivor_setup,
            renderer.kernels->curved_setup},
      tiles_(make_tile_frame(renderer.store, renderer.bins,
                             TileDepth{renderer.depth.data(), renderer.tile_epoch.data(), renderer.epoch,
                                       renderer.settings.skips.tile_depth ? renderer.tile_far.data() : nullptr},
                             color, ids, shading, lights, scene.background)),
      drawn_(color),
      tile_count_(tiles_.tiles_x * tiles_for(tiles_.height)),
      keep_unchanged_(renderer.settings.keep_unchanged_tiles),
      history_(keep_unchanged_ && history) {
  const SkipSettings& skips = renderer.settings.skips;
  tiles_.accepted_rectangle = skips.accepted_rectangle;
  tiles_.block_level = skips.block_level;
  tiles_.block_depth = skips.block_depth;
  tiles_.covered_drop = skips.covered_drop && tiles_.covered_drop;  // never in curved frames (make_tile_frame)
  tiles_.covered_clear = skips.covered_clear;
  tiles_.view_cleared = renderer.settings.view_cleared;
  stats.unchanged_no_history = keep_unchanged_ && !history_;
  tiles_.frame_x = band.x;
  tiles_.frame_y = band.y;
  tiles_.frame_width = band.frame_width;
  tiles_.frame_height = band.frame_height;
}

void FrameRun::draw_instances() {
  SceneCursor at;
  for (;;) {
    const auto t0 = Clock::now();
    const double tile_ms_before = stats.tile_ms;  // plan_wave may flush: that is tile time
    const std::uint32_t nchunks = plan_wave(at);
    if (nchunks > 0)
      m_.pool->for_each_worker(int(nchunks), [&](int c, int worker) { run_chunk(std::uint32_t(c), worker); });
    stats.geometry_ms += ms_since(t0) - (stats.tile_ms - tile_ms_before);
    if (nchunks == 0) break;
    const std::uint32_t stopped = splice_wave(nchunks);
    if (stopped < nchunks) {
      // The chunks after the one that stopped were dropped: resume where it stopped.
      const GeometryChunk& ch = m_.chunks[stopped];
      at.open = true;
      at.geometry = ch.geometry;
      at.instance = ch.instance;
      at.triangle = ch.stop;
      at.next_instance = ch.instance + 1;
    }
  }
}

std::uint32_t FrameRun::plan_wave(SceneCursor& at) {
  // A wave only as large as the store is sure to hold (every chunk at its worst case), so
  // that no chunk stops early and no finished work is thrown away: when not even one
  // chunk is sure to fit, flush first. Chunks run across instances: a scene of small
  // instances (the book's, 450 triangles a sphere at divs 15) would otherwise run one
  // instance a wave, each a single chunk on one thread.
  std::uint64_t fit = m_.chunks_sure_to_fit();
  if (fit == 0) {
    run_tiles(false);
    m_.reset_store();
    fit = m_.chunks_sure_to_fit();
  }
  const std::uint32_t limit = std::uint32_t(std::min<std::uint64_t>(m_.max_chunks, fit));
  std::uint32_t n = 0;
  while (n < limit) {
    if (!at.open) {
      if (at.next_instance == scene_.instances.size()) break;
      const std::size_t index = at.next_instance++;
      const std::size_t model = scene_.instances[index].model;
      const Vec3* unit_normals = prepared_ ? prepared_->unit_normals(model) : nullptr;
      const TriangleCluster* clusters = prepared_ ? prepared_->clusters(model) : nullptr;
      std::optional<InstanceGeometry> g = visible_instance(
          scene_, index, view_.width, view_.height, unit_normals, m_.settings.skips.instance_cull, clusters,
          prepared_ ? prepared_->cluster_summary(model) : PreparedScene::ClusterSummary{0, 0},
          m_.settings.skips.cluster_cull && view_.shading != Shading::curved);
      const bool first_look = index >= at.counted;
      if (first_look) at.counted = index + 1;
      if (!g) {
        if (first_look) ++stats.instances_culled;
        continue;
      }
      if (first_look) stats.triangles_in += g->mesh.triangle_count;
      at.open = true;
      at.geometry = *g;
      at.instance = index;
      at.triangle = 0;
    }
    const std::uint32_t ntri = std::uint32_t(at.geometry.mesh.triangle_count);
    GeometryChunk& ch = m_.chunks[n++];
    ch.geometry = at.geometry;
    ch.instance = at.instance;
    ch.begin = at.triangle;
    // Curved frames fit a sphere and bound a patch for every triangle (about 45 ns each in
    // lanes, 3 times Phong's set-up): chunks of a sixteenth, so that a small scene's spheres
    // spread over threads.
    const std::uint32_t size = view_.shading == Shading::curved ? std::max(16u, m_.chunk_triangles / 16) : m_.chunk_triangles;
    ch.end = std::min(ntri, ch.begin + size);
    at.triangle = ch.end;
    if (at.triangle == ntri) at.open = false;
  }
  return n;
}

void FrameRun::run_chunk(std::uint32_t c, int worker) {
  GeometryChunk& ch = m_.chunks[c];
  const InstanceGeometry& g = ch.geometry;
  // What a pool thread's vertex cache holds: cleared when the thread moves to another
  // instance or frame.
  const std::uint64_t cache_owner = std::uint64_t(m_.epoch) << 32 | std::uint64_t(ch.instance);
  VertexCache& cache = m_.vertex_caches[std::size_t(worker)];
  if (m_.vertex_cache_owner[std::size_t(worker)] != cache_owner) {
    cache.clear();
    m_.vertex_cache_owner[std::size_t(worker)] = cache_owner;
  }
  StoreCursor& cursor = m_.store_cursors[std::size_t(worker)];
  if (cursor.end - cursor.next < m_.chunk_records_max) {
    // A fresh block holds a whole chunk; without one, the chunk gets what is left.
    const std::uint32_t block = m_.store_blocks_taken.fetch_add(1, std::memory_order_relaxed);
    if (block < m_.store_blocks) cursor = StoreCursor{block * m_.store_block, (block + 1) * m_.store_block};
  }
  // Counters on the stack, not in the shared chunk array, while the chunk runs.
  TriangleSink sink{m_.store.raster, m_.store.shade, cursor.next, cursor.end - cursor.next, 0};
  ChunkCounts counts;
  LocalBinStop bin_stop;
  ch.stop = setup_triangles(view_, g, ch.begin, ch.end, cache, sink, counts);
  cursor.next += sink.count;
  // Binned by the thread that just wrote the records, while they are in its cache.
  ch.binned = m_.bins.bin_local(m_.local_bins[c], m_.store.raster, sink.first, sink.count, bin_stop);
  ch.sink = sink;
  ch.counts = counts;
  ch.bin_stop = bin_stop;
}

std::uint32_t FrameRun::splice_wave(std::uint32_t nchunks) {
  // Where a record sits in the store does not matter, only the order of each tile's bin:
  // splicing the chunks' bins in chunk order gives the order of binning every record
  // serially. After a dry pool the rest of the wave is binned serially after a flush (the
  // chunk's remaining records, then every later chunk's, whose local bins pointed into
  // the flushed pool); such a flush keeps the store: its records are still to be drawn.
  const auto t0 = Clock::now();
  const double tile_ms_before = stats.tile_ms;
  bool dry = false;
  std::uint32_t stopped = nchunks, c = 0;
  for (; c < nchunks; ++c) {
    GeometryChunk& ch = m_.chunks[c];
    stats.triangles_culled += ch.counts.culled;
    stats.culled_back_face += ch.counts.cause.back_face;
    stats.culled_zero_area += ch.counts.cause.zero_area;
    stats.culled_off_screen += ch.counts.cause.off_screen;
    stats.culled_between_centers += ch.counts.cause.between_centers;
    stats.culled_back_cluster += ch.counts.cause.back_cluster;
    stats.culled_outside_cluster += ch.counts.cause.outside_cluster;
    stats.triangles_clipped += ch.counts.clipped;
    stats.triangles_binned += ch.sink.count;
    stats.curved_planar += ch.counts.curved_planar;
    stats.curved_misfit += ch.counts.curved_misfit;
    stats.curved_patches += ch.counts.curved_patches;
    const std::uint32_t sink_end = ch.sink.first + ch.sink.count;
    if (dry) {
      bin_serially(ch.sink.first, sink_end, 0);
    } else {
      m_.bins.stitch(m_.local_bins[c]);
      if (!ch.binned) {
        dry = true;
        run_tiles(false);
        bin_serially(ch.sink.first + ch.bin_stop.records, sink_end, ch.bin_stop.resume);
      }
    }
    if (ch.stop < ch.end) {  // out of store (clipping made more records than planned)
      stopped = c++;
      break;
    }
  }
  // Local bins not spliced (after a dry pool: binned serially instead; after a stop:
  // dropped with their chunks) are emptied, unlinked, for the next wave.
  for (std::uint32_t later = dry ? 0 : c; later < nchunks; ++later) TileBins::discard(m_.local_bins[later]);
  if (stopped < nchunks) {
    run_tiles(false);
    m_.reset_store();
  }
  stats.binning_ms += ms_since(t0) - (stats.tile_ms - tile_ms_before);
  return stopped;
}

void FrameRun::bin_serially(std::uint32_t first, std::uint32_t end, std::uint32_t resume) {
  for (std::uint32_t index = first; index < end; ++index, resume = 0)
    while ((resume = m_.bins.bin(m_.store.raster[index], index, resume)) != TileBins::kNone) run_tiles(false);
}

void FrameRun::run_tiles(bool final_pass, bool depth_view) {
  if (!final_pass && m_.bins.empty()) return;
  const auto t0 = Clock::now();
  // Unchanged tiles: only a frame drawn in one pass hashes its tiles. A flush splits a
  // tile's input over passes, and the first pass cannot know what later ones will bring,
  // so such a frame draws everything and keeps no history.
  if (keep_unchanged_ && !final_pass) stats.unchanged_flushed = 1;
  const bool hash_tiles = keep_unchanged_ && final_pass && passes_ == 0;
  for (int i = 0; i < tile_count_; ++i) {
    m_.tile_counts[std::size_t(i)] = TileCounts{};
    // Nothing binned to it all frame: the final pass only clears it (counted below when
    // hashing: an unchanged tile is not even cleared).
    if (final_pass && !hash_tiles && m_.bins.tile_empty(i) && tiles_.tile_epoch[i] != tiles_.epoch) ++stats.tiles_empty;
  }
  // A curved pass whose every record fell back to plain Phong (FrameStats::curved_planar
  // and curved_misfit count them; so far in the frame, which holds the pass's records) is a
  // Phong pass: it runs as one, in Phong's kernel for the frame's light key, which gives
  // the curved kernel's pixels there without its sphere code (docs/design.md section 2).
  // Meshes from the wild fall back almost everywhere (docs/performance.md, "Curved shading").
  TileFrame as_phong = tiles_;
  // The only pass of the frame, and no resolve reads the depth: no tile's depth outlives
  // its two passes.
  as_phong.depth_in_scratch = m_.settings.skips.depth_in_cache && final_pass && passes_ == 0 && !depth_view;
  stats.depth_in_cache = as_phong.depth_in_scratch;
  if (tiles_.shading == Shading::curved && stats.curved_planar + stats.curved_misfit == stats.triangles_binned)
    as_phong.shading = Shading::phong;
  const TileKernel tile_kernel =
      m_.shade->tile[ShadeKernels::tile_index(as_phong.shading, key_, m_.settings.keyed_kernels)];
  const std::uint64_t seed = hash_tiles ? tile_frame_seed(tiles_, key_) : 0;
  m_.pool->for_each(tile_count_, [&](int tile) {
    if (!final_pass && m_.bins.tile_empty(tile)) return;
    if (hash_tiles) {
      // The same input into the same views gives the same pixels, ids and depth, which
      // the previous frame left there (each tile's depth has its own slot in m_.depth).
      const std::uint64_t h = tile_input_hash(tiles_, tile, seed);
      const bool same = history_ && m_.tile_hash[std::size_t(tile)] == h;
      m_.tile_hash[std::size_t(tile)] = h;
      m_.tile_unchanged[std::size_t(tile)] = same;
      if (same) return;
    }
    tile_kernel(as_phong, tile, m_.tile_counts[std::size_t(tile)]);
  });
  // Summed in tile order from per-tile counts: the same for any thread count.
  for (int i = 0; i < tile_count_; ++i) {
    const TileCounts& tc = m_.tile_counts[std::size_t(i)];
    stats.fragments_shaded += tc.fragments;
    stats.tile_pairs_out += tc.pairs_out;
    stats.tile_pairs_partial += tc.pairs_partial;
    stats.tile_pairs_whole += tc.pairs_whole;
    stats.blocks_accepted += tc.blocks_accepted;
    stats.blocks_rejected += tc.blocks_rejected;
    stats.triangles_depth_culled += tc.depth_culled;
    stats.blocks_depth_culled += tc.blocks_depth_culled;
    stats.triangles_dropped += tc.dropped;
    stats.fragments_depth_rejected += tc.depth_rejected;
    stats.clears_skipped += tc.clear_skipped;
    if (hash_tiles) {
      // In a frame without flushes no earlier pass touched a tile.
      if (m_.tile_unchanged[std::size_t(i)]) {
        ++stats.tiles_unchanged;
        continue;
      }
      if (m_.bins.tile_empty(i)) ++stats.tiles_empty;
    }
    if (m_.bins.tile_empty(i)) continue;
    ++stats.tiles_rasterized;
    ++(tc.covered_whole ? stats.tiles_whole : stats.tiles_partial);
  }
  ++passes_;
  m_.bins.reset(tiles_.tiles_x, tiles_for(tiles_.height));
  stats.tile_ms += ms_since(t0);
}

void FrameRun::finish(const ColorView& color, const DepthView& depth) {
  run_tiles(true, depth.given());
  stats.flushes = passes_ - 1;
  const ResolveSource src{m_.depth.data(), drawn_.pixels, drawn_.pitch_bytes, kTileSize, tiles_.tiles_x, tiles_.frame_x,
                            tiles_.frame_y};
  if (!resolve_needed(src, color, depth)) return;
  const auto t0 = Clock::now();
  m_.pool->for_each(tile_count_, [&](int tile) { resolve_tile(src, tile, color, depth); });
  stats.resolve_ms += ms_since(t0);
}

}  // namespace facet::pipeline
