// The fast renderer: frame orchestration over the pipeline stages.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "geometry/camera_space.hpp"
#include "renderer/renderer_impl.hpp"
#include "resolve/resolve.hpp"

namespace facet {

using namespace pipeline;

namespace {

constexpr int kMaxThreads = 256;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Status Renderer::Impl::configure(const RendererSettings& s) {
  if (s.max_width < 1 || s.max_height < 1 || s.max_width > kMaxFramebufferSize || s.max_height > kMaxFramebufferSize)
    return Status::error(StatusCode::invalid_argument,
                         "max_width and max_height must be in [1, " + std::to_string(kMaxFramebufferSize) + "], got " +
                             std::to_string(s.max_width) + "x" + std::to_string(s.max_height));
  if (s.threads < 0 || s.threads > kMaxThreads)
    return Status::error(StatusCode::invalid_argument,
                         "threads must be in [0, " + std::to_string(kMaxThreads) + "], got " + std::to_string(s.threads));
  Isa chosen = s.isa == Isa::automatic ? best_isa() : s.isa;
  if (!isa_supported(chosen))
    return Status::error(StatusCode::unsupported, std::string("this CPU lacks ") + to_string(chosen));

  const int max_tiles = tiles_for(s.max_width) * tiles_for(s.max_height);
  // Budget split: an eighth for bin blocks (at least one block per tile plus one, so any
  // single triangle can be binned after a flush), the rest for triangle records. Records
  // are what flushes are made of: the built-in scenes use at most 2.5 MiB of blocks per
  // pass (spheres divs 700 at 3840x2160, flat: 12.8k blocks of 256 B) while their records
  // fill the rest; a scene that runs the pool dry is flushed like one that fills the store.
  const std::size_t min_blocks = std::size_t(max_tiles) + 1;
  const std::size_t blocks = std::max(min_blocks, s.bin_budget_bytes / 8 / sizeof(BinBlock));
  const std::size_t block_bytes = blocks * sizeof(BinBlock);
  const std::size_t min_records = 16 + 2 * kMaxPiecesPerTriangle;
  if (s.bin_budget_bytes < block_bytes + min_records * kTriangleRecordBytes)
    return Status::error(StatusCode::invalid_argument,
                         "bin_budget_bytes " + std::to_string(s.bin_budget_bytes) + " is too small: " +
                             std::to_string(max_tiles) + " tiles need at least " +
                             std::to_string(block_bytes + min_records * kTriangleRecordBytes));

  if (!pool || s.threads != settings.threads) pool = std::make_unique<WorkerPool>(s.threads);
  settings = s;
  isa = chosen;
  kernels = &kernels_for(chosen);

  // Up to 16 chunks per thread in a wave (threads idle at the wave's end for about half a
  // chunk, so many chunks per wave keep that share small), 64 at most (local bins each).
  max_chunks = std::min<std::uint32_t>(16 * std::uint32_t(pool->threads()), 64);
  store_cursors.assign(std::size_t(pool->threads()), StoreCursor{});
  // Whole records of the cheapest layout (flat), so that every layout's arrays fit.
  store_arena_bytes = (s.bin_budget_bytes - block_bytes) / record_bytes(0) * record_bytes(0);
  store_arena = std::make_unique<std::byte[]>(store_arena_bytes);  // zeroed: touched now, not in a frame
  store_planes = -1;
  lay_out_store(ShadeStore::kPlanes);
  bins.allocate(blocks, max_tiles);
  chunks.assign(max_chunks, GeometryChunk{});
  local_bins.resize(max_chunks);
  for (LocalBins& lb : local_bins) lb.allocate(max_tiles);
  vertex_caches = std::vector<VertexCache>(std::size_t(pool->threads()));
  vertex_cache_owner.assign(std::size_t(pool->threads()), ~std::uint64_t(0));
  depth.assign(std::size_t(max_tiles) * kTileSize * kTileSize, 0.0f);
  tile_epoch.assign(std::size_t(max_tiles), 0u);
  tile_counts.assign(std::size_t(max_tiles), TileCounts{});
  epoch = 0;
  return Status::success();
}

namespace {

// An array of n T at `p`, which then moves past it.
template <class T>
T* carve(std::byte*& p, std::size_t n) {
  T* a = reinterpret_cast<T*>(p);
  p += n * sizeof(T);
  return a;
}

}  // namespace

void Renderer::Impl::lay_out_store(int planes) {
  if (planes == store_planes) return;
  store_planes = planes;
  const std::size_t records = std::min<std::size_t>(store_arena_bytes / record_bytes(planes), std::size_t(1) << 30);
  store_capacity = std::uint32_t(records);
  // Chunks of 4096 triangles (fewer when the budget is small).
  chunk_triangles = std::uint32_t(std::clamp<std::size_t>(records / 8, 16, 4096));
  chunk_records_max = chunk_triangles + 2 * kMaxPiecesPerTriangle;
  // Store blocks of at least one whole chunk, about 4 per thread: a thread's last block
  // is left partly empty when the store runs out, so smaller blocks waste less of it.
  store_block = std::max(chunk_records_max, store_capacity / (4 * std::uint32_t(pool->threads())));
  store_blocks = store_capacity / store_block;
  // The arena holds records x record_bytes(planes) bytes: the raster records first (8-byte
  // aligned: the arena is new-aligned and sizeof(RasterRecord) is a multiple of 8), then
  // the mode's arrays. The arena's bytes implicitly hold these objects (std::byte storage).
  std::byte* p = store_arena.get();
  raster = carve<RasterRecord>(p, records);
  store = ShadeStore{};
  store.rgba = carve<std::uint32_t>(p, records);
  store.id = carve<std::uint32_t>(p, records);
  if (planes > 0) {
    store.plane_stride = 2 + 3 * planes;
    store.planes = carve<float>(p, records * std::size_t(store.plane_stride));
  }
  if (planes == ShadeStore::kPlanes) {
    store.specular = carve<float>(p, records);
    store.specular_cut = carve<float>(p, records);
  }
}

void Renderer::Impl::reset_store() {
  for (StoreCursor& c : store_cursors) c = StoreCursor{};
  store_blocks_taken.store(0, std::memory_order_relaxed);
}

std::uint64_t Renderer::Impl::chunks_sure_to_fit() const {
  // A thread takes a fresh block when its own has no room for a chunk's worst case, so
  // each cursor's remainder and each untaken block hold whole chunks independently.
  std::uint64_t n = 0;
  for (const StoreCursor& c : store_cursors) n += (c.end - c.next) / chunk_records_max;
  const std::uint32_t taken = std::min(store_blocks_taken.load(std::memory_order_relaxed), store_blocks);
  return n + std::uint64_t(store_blocks - taken) * (store_block / chunk_records_max);
}

std::size_t Renderer::Impl::memory_bytes() const {
  std::size_t n = sizeof(Impl);
  n += store_arena_bytes + bins.memory_bytes() + chunks.capacity() * sizeof(GeometryChunk);
  for (const LocalBins& lb : local_bins) n += sizeof(LocalBins) + lb.memory_bytes();
  n += depth.capacity() * sizeof(float) + tile_epoch.capacity() * 4 + tile_counts.capacity() * sizeof(TileCounts);
  n += store_cursors.capacity() * sizeof(StoreCursor);
  n += vertex_caches.capacity() * sizeof(VertexCache) + vertex_cache_owner.capacity() * sizeof(std::uint64_t);
  return n;
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Status Renderer::create(const RendererSettings& settings, std::unique_ptr<Renderer>& out) {
  auto impl = std::make_unique<Impl>();
  Status st = impl->configure(settings);
  if (!st.ok()) return st;
  out.reset(new Renderer(std::move(impl)));
  return Status::success();
}

Status Renderer::reserve(const RendererSettings& settings) {
  // Validate on a copy first so a failed reserve leaves the renderer as it was.
  RendererSettings probe = settings;
  if (probe.max_width < 1 || probe.max_height < 1 || probe.max_width > kMaxFramebufferSize ||
      probe.max_height > kMaxFramebufferSize || probe.threads < 0 || probe.threads > kMaxThreads ||
      (probe.isa != Isa::automatic && !isa_supported(probe.isa))) {
    Impl scratch;
    return scratch.configure(settings);
  }
  return impl_->configure(settings);
}

const RendererSettings& Renderer::settings() const { return impl_->settings; }
Isa Renderer::isa() const { return impl_->isa; }
std::size_t Renderer::memory_bytes() const { return impl_->memory_bytes(); }

Status Renderer::render(const Scene& scene, Shading shading, const ColorView& color, const DepthView& depth_view,
                        const IdView& ids, FrameStats* stats_out) {
  Impl& m = *impl_;
  if (Status st = check_views(color, depth_view, ids); !st.ok()) return st;
  if (color.width > kMaxFramebufferSize || color.height > kMaxFramebufferSize)
    return Status::error(StatusCode::invalid_argument, "view larger than kMaxFramebufferSize " +
                                                           std::to_string(kMaxFramebufferSize));
  if (color.width > m.settings.max_width || color.height > m.settings.max_height)
    return Status::error(StatusCode::capacity_exceeded,
                         "view " + std::to_string(color.width) + "x" + std::to_string(color.height) +
                             " exceeds the renderer's capacity max_width x max_height = " +
                             std::to_string(m.settings.max_width) + "x" + std::to_string(m.settings.max_height));

  FrameStats stats;
  const int width = color.width, height = color.height;
  const int tiles_x = tiles_for(width), tiles_y = tiles_for(height), tiles = tiles_x * tiles_y;
  if (++m.epoch == 0) {
    std::fill(m.tile_epoch.begin(), m.tile_epoch.end(), 0u);
    std::fill(m.vertex_cache_owner.begin(), m.vertex_cache_owner.end(), ~std::uint64_t(0));
    m.epoch = 1;
  }
  const simd::LightSet lights = lights_in_camera_space(scene);
  if (lights.overflow)
    return Status::error(StatusCode::capacity_exceeded,
                         "the fast renderer takes at most " + std::to_string(simd::LightSet::kMax) +
                             " point and " + std::to_string(simd::LightSet::kMax) + " directional lights");
  const ViewSetup view{width, height, shading, &lights, m.kernels->light_batch, m.kernels->triangle_cull};

  m.lay_out_store(attribute_planes(shading));
  TileFrame tf{};
  tf.raster = m.raster;
  tf.store = m.store;
  tf.bins = &m.bins;
  tf.depth = m.depth.data();
  tf.tile_epoch = m.tile_epoch.data();
  tf.epoch = m.epoch;
  tf.color = color.pixels;
  tf.color_pitch = color.pitch_bytes;
  tf.ids = ids.ids;
  tf.ids_pitch = ids.pitch;
  tf.width = width;
  tf.height = height;
  tf.tiles_x = tiles_x;
  tf.shading = shading;
  tf.lights = &lights;
  tf.background = std::uint32_t(scene.background.r) | std::uint32_t(scene.background.g) << 8 |
                  std::uint32_t(scene.background.b) << 16;

  std::uint32_t passes = 0;
  auto run_tiles = [&](bool final_pass) {
    if (!final_pass && m.bins.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < tiles; ++i) m.tile_counts[i] = TileCounts{};
    m.pool->for_each(tiles, [&](int tile) {
      if (!final_pass && m.bins.tile_empty(tile)) return;
      m.kernels->tile(tf, tile, m.tile_counts[tile]);
    });
    for (int i = 0; i < tiles; ++i) {
      stats.fragments_shaded += m.tile_counts[i].fragments;
      if (!m.bins.tile_empty(i)) ++stats.tiles_rasterized;
    }
    ++passes;
    m.bins.reset(tiles_x, tiles_y);
    stats.tile_ms += ms_since(t0);
  };

  m.bins.reset(tiles_x, tiles_y);
  m.reset_store();
  for (std::size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const auto tg = std::chrono::steady_clock::now();
    const Instance& inst = scene.instances[ii];
    const Model& model = scene.models[inst.model];
    const InstanceTransform xf = instance_to_camera(scene.camera, inst);
    float center[3];
    const Vec3& bc = model.bounds_center;
    for (int r = 0; r < 3; ++r) center[r] = xf.m[r][0] * bc.x + xf.m[r][1] * bc.y + xf.m[r][2] * bc.z + xf.t[r];
    if (model.triangles.empty() || sphere_outside_frustum(center, model.bounds_radius * inst.scale, width, height)) {
      ++stats.instances_culled;
      continue;
    }
    const std::uint32_t ntri = std::uint32_t(model.triangles.size());
    stats.triangles_in += ntri;

    const InstanceGeometry g{&model, xf, std::uint32_t(ii + 1), inst.specular, simd::specular_cut(inst.specular)};
    stats.geometry_ms += ms_since(tg);

    // Triangle phase in waves of chunks. Each chunk writes its records where its thread's
    // current store block has room, and bins them itself; the splice below links the
    // chunks' bins in submission order, which is all the tile stage's order depends on
    // (where a record sits in the store does not matter). A chunk that cannot finish (the
    // store ran out) stops early: the wave's later chunks are then dropped, what is binned
    // is flushed, and the next wave starts from the stopped triangle with an empty store.
    const std::uint64_t owner = std::uint64_t(m.epoch) << 32 | std::uint64_t(ii);
    std::uint32_t tri = 0;
    while (tri < ntri) {
      // A wave only as large as the store is sure to hold (every chunk at its worst case),
      // so that no chunk stops early and no finished work is thrown away: when not even
      // one chunk is sure to fit, flush first.
      std::uint64_t fit = m.chunks_sure_to_fit();
      if (fit == 0) {
        run_tiles(false);
        m.reset_store();
        fit = m.chunks_sure_to_fit();
      }
      const std::uint32_t wanted = (ntri - tri + m.chunk_triangles - 1) / m.chunk_triangles;
      const std::uint32_t nchunks = std::uint32_t(std::min<std::uint64_t>({wanted, m.max_chunks, fit}));
      for (std::uint32_t c = 0; c < nchunks; ++c) {
        GeometryChunk& ch = m.chunks[c];
        ch.begin = tri + c * m.chunk_triangles;
        ch.end = std::min(ntri, ch.begin + m.chunk_triangles);
      }
      const auto tgeo = std::chrono::steady_clock::now();
      m.pool->for_each_worker(int(nchunks), [&](int c, int worker) {
        GeometryChunk& ch = m.chunks[c];
        VertexCache& cache = m.vertex_caches[worker];
        if (m.vertex_cache_owner[worker] != owner) {
          cache.clear();
          m.vertex_cache_owner[worker] = owner;
        }
        StoreCursor& cursor = m.store_cursors[worker];
        if (cursor.end - cursor.next < m.chunk_records_max) {
          // A fresh block holds a whole chunk; without one, the chunk gets what is left.
          const std::uint32_t block = m.store_blocks_taken.fetch_add(1, std::memory_order_relaxed);
          if (block < m.store_blocks) cursor = StoreCursor{block * m.store_block, (block + 1) * m.store_block};
        }
        // Counters on the stack, not in the shared chunk array, while the chunk runs.
        TriangleSink sink{m.raster, m.store, cursor.next, cursor.end - cursor.next, 0};
        ChunkCounts counts;
        LocalBinStop bin_stop;
        ch.stop = setup_triangles(view, g, ch.begin, ch.end, cache, sink, counts);
        cursor.next += sink.count;
        // Binned by the thread that just wrote the records, while they are in its cache.
        ch.binned = m.bins.bin_local(m.local_bins[c], m.raster, sink.first, sink.count, bin_stop);
        ch.sink = sink;
        ch.counts = counts;
        ch.bin_stop = bin_stop;
      });
      stats.geometry_ms += ms_since(tgeo);
      // Splice the chunks' bins in submission order. When a chunk found the bin pool dry,
      // the rest of the wave is binned serially after a flush: the chunk's remaining
      // records, then every later chunk's (their local bins pointed into the flushed pool).
      // Such a flush keeps the store: its records are still to be rasterized.
      const auto tb = std::chrono::steady_clock::now();
      double flush_ms = 0;
      auto flush = [&] {
        const double before = stats.tile_ms;
        run_tiles(false);
        flush_ms += stats.tile_ms - before;
      };
      auto bin_serially = [&](std::uint32_t first, std::uint32_t end, std::uint32_t resume) {
        for (std::uint32_t index = first; index < end; ++index, resume = 0)
          while ((resume = m.bins.bin(m.raster[index], index, resume)) != TileBins::kNone) flush();
      };
      bool dry = false, stopped = false;
      std::uint32_t c = 0;
      for (; c < nchunks; ++c) {
        GeometryChunk& ch = m.chunks[c];
        stats.triangles_culled += ch.counts.culled;
        stats.triangles_clipped += ch.counts.clipped;
        stats.triangles_binned += ch.sink.count;
        const std::uint32_t sink_end = ch.sink.first + ch.sink.count;
        if (dry) {
          bin_serially(ch.sink.first, sink_end, 0);
        } else {
          m.bins.stitch(m.local_bins[c]);
          if (!ch.binned) {
            dry = true;
            flush();
            bin_serially(ch.sink.first + ch.bin_stop.records, sink_end, ch.bin_stop.resume);
          }
        }
        tri = ch.stop;
        if (ch.stop < ch.end) {  // out of store (clipping made more records than planned)
          stopped = true;
          ++c;
          break;
        }
      }
      // Local bins not spliced (after a dry pool: binned serially instead; after a stop:
      // dropped with their chunks) are emptied, unlinked, for the next wave.
      for (std::uint32_t later = dry ? 0 : c; later < nchunks; ++later) TileBins::discard(m.local_bins[later]);
      if (stopped) {
        flush();
        m.reset_store();
      }
      stats.binning_ms += ms_since(tb) - flush_ms;
    }
  }
  run_tiles(true);
  stats.flushes = passes - 1;

  if (depth_view.inv_z) {
    const auto tr = std::chrono::steady_clock::now();
    m.pool->for_each(tiles, [&](int tile) { resolve_depth_tile(m.depth.data(), kTileSize, tiles_x, tile, depth_view); });
    stats.resolve_ms += ms_since(tr);
  }
  if (stats_out) *stats_out = stats;
  return Status::success();
}

}  // namespace facet
