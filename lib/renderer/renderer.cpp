// The fast renderer: frame orchestration over the pipeline stages.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <system_error>

#include "geometry/camera_space.hpp"
#include "renderer/frame_run.hpp"
#include "renderer/renderer_impl.hpp"
#include "shading/quality_text.hpp"
#include "tile/tile_frame.hpp"

namespace facet {

using namespace pipeline;

// The fixed-point bounds of lib/geometry/triangle_setup.hpp hold for views up to
// kMaxViewPixels a side (docs/design.md section 12).
static_assert(kMaxFramebufferSize <= kMaxViewPixels);

namespace {

// "(bin budget N MiB, WxH, threads T)", for the out_of_memory messages.
[[maybe_unused]] StatusMessage& describe(StatusMessage& m, const RendererSettings& s) {
  return m.appendf("(bin budget %zu MiB, %dx%d, threads %d)", s.bin_budget_bytes >> 20, s.max_width, s.max_height,
                   s.threads);
}

// Runs `build`, which allocates the renderer's memory: an allocation (or a worker thread)
// that fails becomes out_of_memory instead of an exception across the API.
// Built with -fno-exceptions (FACET_NO_EXCEPTIONS) there is nothing to catch: a failed
// allocation or thread start terminates the program (docs/design.md section 11).
template <class Build>
Status guard_allocation([[maybe_unused]] const RendererSettings& s, const Build& build) {
#if defined(__cpp_exceptions)
  try {
    return build();
  } catch (const std::bad_alloc&) {
    Status st = Status::error(StatusCode::out_of_memory, "out of memory allocating the renderer ");
    describe(st.message, s);
    return st;
  } catch (const std::system_error& e) {
    Status st = Status::error(StatusCode::out_of_memory, "cannot start the renderer's threads ");
    describe(st.message, s).append(": ").append(e.what());
    return st;
  }
#else
  return build();
#endif
}

// Whether a renderer built with `a` can keep the worker pool of one built with `b`.
bool same_pool(const RendererSettings& a, const RendererSettings& b) {
  return a.threads == b.threads && a.tasking == b.tasking && a.caller_pool.run == b.caller_pool.run &&
         a.caller_pool.user == b.caller_pool.user;
}

}  // namespace

namespace {

// The renderer object is allocated behind the Heap it came from, one cache line before it
// (Renderer::operator delete reads it back).
constexpr std::size_t kRendererPrefix = kHeapAlignment;
static_assert(sizeof(Heap) <= kRendererPrefix && alignof(Heap) <= kRendererPrefix);
static_assert(alignof(Renderer) <= kHeapAlignment);
constexpr std::size_t kRendererBytes = kRendererPrefix + sizeof(Renderer);

// The sizes of every buffer for settings `s`, computed without allocating: configure()
// allocates exactly these, memory_required() adds them up.
struct Sizing {
  int threads = 1, max_tiles = 0;
  std::size_t blocks = 0, block_bytes = 0, store_arena_bytes = 0;
  std::uint32_t max_chunks = 0;
  std::size_t staging_bytes = 0;
  std::size_t history_tiles = 0;  // keep_unchanged_tiles: max_tiles, else 0
};

Sizing sizing_for(const RendererSettings& s) {
  Sizing z;
  z.threads = WorkerPool::threads_for(s.threads, s.tasking);
  z.max_tiles = tiles_for(s.max_width) * tiles_for(s.max_height);
  // Budget split: an eighth for bin blocks (at least one block per tile plus one, so any
  // single triangle can be binned after a flush), the rest for triangle records. Records
  // are what flushes are made of: on the built-in scenes the blocks fill far less than their
  // eighth while the records fill the rest (docs/performance.md, "Flushes"); a scene that runs
  // the pool dry is flushed like one that fills the store.
  const std::size_t min_blocks = std::size_t(z.max_tiles) + 1;
  z.blocks = std::max(min_blocks, s.bin_budget_bytes / 8 / sizeof(BinBlock));
  z.block_bytes = z.blocks * sizeof(BinBlock);
  // Whole records of the cheapest layout (flat), so that every layout's arrays fit.
  z.store_arena_bytes =
      s.bin_budget_bytes > z.block_bytes ? (s.bin_budget_bytes - z.block_bytes) / record_bytes(0) * record_bytes(0) : 0;
  // Up to 16 chunks per thread in a wave (threads idle at the wave's end for about half a
  // chunk, so many chunks per wave keep that share small), 64 at most (local bins each).
  z.max_chunks = std::min<std::uint32_t>(16 * std::uint32_t(z.threads), 64);
  z.staging_bytes = s.any_pixel_format ? std::size_t(4) * std::size_t(s.max_width) * std::size_t(s.max_height) : 0;
  z.history_tiles = s.keep_unchanged_tiles ? std::size_t(z.max_tiles) : 0;
  return z;
}

// Everything memory_bytes() counts, from the sizes alone.
std::size_t bytes_for(const Sizing& z) {
  const std::size_t tiles = std::size_t(z.max_tiles), threads = std::size_t(z.threads);
  std::size_t n = kRendererBytes + sizeof(Renderer::Impl) + sizeof(WorkerPool) + WorkerPool::heap_bytes_for(z.threads);
  n += z.store_arena_bytes + z.block_bytes + 2 * tiles * sizeof(std::uint32_t);  // store, TileBins
  n += z.max_chunks * (sizeof(GeometryChunk) + sizeof(LocalBins) + 3 * tiles * sizeof(std::uint32_t));
  n += tiles * (std::size_t(kTileSize) * kTileSize * sizeof(float) + sizeof(std::uint32_t) + sizeof(float) +
                sizeof(TileCounts));
  n += threads * (sizeof(StoreCursor) + sizeof(VertexCache) + sizeof(std::uint64_t));
  n += z.staging_bytes;
  n += z.history_tiles * (sizeof(std::uint64_t) + sizeof(std::uint8_t));
  return n;
}

// Settings create() refuses, whatever the machine.
Status check_settings(const RendererSettings& s) {
  if (s.max_width < 1 || s.max_height < 1 || s.max_width > kMaxFramebufferSize || s.max_height > kMaxFramebufferSize)
    return Status::errorf(StatusCode::invalid_argument, "max_width and max_height must be in [1, %d], got %dx%d",
                          kMaxFramebufferSize, s.max_width, s.max_height);
  if (s.threads < 0 || s.threads > kMaxThreads)
    return Status::errorf(StatusCode::invalid_argument, "threads must be in [0, %d], got %d", kMaxThreads, s.threads);
  if (s.tasking > Tasking::none)
    return Status::errorf(StatusCode::invalid_argument, "tasking must be a Tasking value, got %d", int(s.tasking));
  if (!tasking_available(s.tasking))
    return Status::errorf(StatusCode::unsupported, "tasking %s: this build of facet has no %s (FACET_TASKING)",
                          to_string(s.tasking), s.tasking == Tasking::onetbb ? "oneTBB" : "threads");
  if (s.tasking == Tasking::caller && !s.caller_pool.run)
    return Status::error(StatusCode::invalid_argument, "tasking caller needs caller_pool.run");
  if (s.bin_budget_bytes > kMaxBinBudgetBytes)
    return Status::errorf(StatusCode::invalid_argument, "bin_budget_bytes must be at most %zu (64 GiB), got %zu",
                          kMaxBinBudgetBytes, s.bin_budget_bytes);
  if (int(s.quality.pow) >= kSpecularPowMethods || int(s.quality.inv_sqrt) >= kInvSqrtMethods)
    return Status::errorf(StatusCode::invalid_argument,
                          "quality: pow %d or inv_sqrt %d is not a SpecularPow / InvSqrt value", int(s.quality.pow),
                          int(s.quality.inv_sqrt));
  if (!quality_built(s.quality)) {
    Status st = Status::errorf(StatusCode::invalid_argument,
                               "quality: recip %d with rate %d has kernels only at the fastest and coarse levels "
                               "(recip exact and rate per_pixel elsewhere), got ",
                               int(s.quality.recip), int(s.quality.rate));
    append_quality_name(st.message, s.quality);
    return st;
  }
  const Sizing z = sizing_for(s);
  const std::size_t min_records = 16 + 2 * kMaxPiecesPerTriangle;
  if (s.bin_budget_bytes < z.block_bytes + min_records * kTriangleRecordBytes)
    return Status::errorf(StatusCode::invalid_argument, "bin_budget_bytes %zu is too small: %d tiles need at least %zu",
                          s.bin_budget_bytes, z.max_tiles,
                          std::size_t(z.block_bytes + min_records * kTriangleRecordBytes));
  return Status::success();
}

// The ISA a renderer with `s` runs, or why it cannot (after check_settings).
Status choose_isa(const RendererSettings& s, Isa& chosen) {
  chosen = s.isa == Isa::automatic ? best_isa() : s.isa;
  if (isa_supported(chosen)) return Status::success();
  return isa_built(chosen) ? Status::errorf(StatusCode::unsupported, "this CPU lacks %s", to_string(chosen))
                           : Status::errorf(StatusCode::unsupported, "this build of facet has no %s kernels (FACET_ISAS)",
                                            to_string(chosen));
}

// What create() and reserve() refuse before they allocate anything, so that refusing
// settings allocates nothing either (the message is held in the Status).
Status check_before_allocating(const RendererSettings& s) {
  if (Status st = check_settings(s); !st.ok()) return st;
  Isa chosen;
  return choose_isa(s, chosen);
}

}  // namespace

Status Renderer::memory_required(const RendererSettings& settings, std::size_t& bytes) {
  if (Status st = check_settings(settings); !st.ok()) return st;
  bytes = bytes_for(sizing_for(settings));
  return Status::success();
}

Status Renderer::Impl::configure(const RendererSettings& s) {
  if (Status st = check_settings(s); !st.ok()) return st;
  Isa chosen;
  if (Status st = choose_isa(s, chosen); !st.ok()) return st;
  const Sizing z = sizing_for(s);
  const int max_tiles = z.max_tiles;

  if (!pool || !same_pool(s, settings)) pool = Owned<WorkerPool>::make(heap, s.threads, s.tasking, s.caller_pool);
  settings = s;
  isa = chosen;
  kernels = &kernels_for(chosen);
  shade = &kernels->at(s.quality);

  max_chunks = z.max_chunks;
  store_cursors.assign(heap, std::size_t(pool->threads()), StoreCursor{});
  store_arena_bytes = z.store_arena_bytes;
  store_arena.assign(heap, store_arena_bytes, std::byte{0});  // zeroed: touched now, not in a frame
  store_planes = -1;
  lay_out_store(Shading::phong);
  bins.allocate(heap, z.blocks, max_tiles);
  chunks.assign(heap, max_chunks, GeometryChunk{});
  local_bins.assign(heap, max_chunks);
  for (LocalBins& lb : local_bins) lb.allocate(heap, max_tiles);
  vertex_caches.assign(heap, std::size_t(pool->threads()));
  vertex_cache_owner.assign(heap, std::size_t(pool->threads()), ~std::uint64_t(0));
  depth.assign(heap, std::size_t(max_tiles) * kTileSize * kTileSize, 0.0f);
  tile_epoch.assign(heap, std::size_t(max_tiles), 0u);
  tile_far.assign(heap, std::size_t(max_tiles), 0.0f);
  tile_counts.assign(heap, std::size_t(max_tiles), TileCounts{});
  staging.assign(heap, z.staging_bytes);  // zeroed: touched now, not in a frame
  tile_hash.assign(heap, z.history_tiles, std::uint64_t(0));
  tile_unchanged.assign(heap, z.history_tiles, std::uint8_t(0));
  history_valid = false;
  epoch = 0;
  return Status::success();
}

void Renderer::Impl::lay_out_store(Shading shading) {
  const int layout = attribute_planes(shading) + (shading == Shading::curved ? 8 : 0);
  if (layout == store_planes) return;
  store_planes = layout;
  store = lay_out_triangle_store(store_arena.data(), store_arena_bytes, attribute_planes(shading),
                                 shading == Shading::curved);
  // Chunks of 4096 triangles (fewer when the budget is small).
  chunk_triangles = std::uint32_t(std::clamp<std::size_t>(store.capacity / 8, 16, 4096));
  chunk_records_max = chunk_triangles + 2 * kMaxPiecesPerTriangle;
  // Store blocks of at least one whole chunk, about 4 per thread: a thread's last block
  // is left partly empty when the store runs out, so smaller blocks waste less of it.
  store_block = std::max(chunk_records_max, store.capacity / (4 * std::uint32_t(pool->threads())));
  store_blocks = store.capacity / store_block;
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
  // What the renderer holds, counted from the buffers themselves (memory_required() adds
  // up the same from the settings alone; tests/test_fast_allocations.cpp checks both
  // against the bytes create() takes from operator new).
  std::size_t n = kRendererBytes + sizeof(Impl) + sizeof(WorkerPool) + WorkerPool::heap_bytes_for(pool->threads());
  n += store_arena.bytes() + bins.memory_bytes() + chunks.bytes();
  for (const LocalBins& lb : local_bins) n += sizeof(LocalBins) + lb.memory_bytes();
  n += depth.bytes() + tile_epoch.bytes() + tile_far.bytes() + tile_counts.bytes();
  n += store_cursors.bytes();
  n += vertex_caches.bytes() + vertex_cache_owner.bytes();
  n += staging.bytes();
  n += tile_hash.bytes() + tile_unchanged.bytes();
  return n;
}

namespace {

// An Impl from `heap`, which it keeps for its buffers.
Owned<Renderer::Impl> make_impl(const Heap& heap) {
  Owned<Renderer::Impl> impl = Owned<Renderer::Impl>::make(heap);
  impl->heap = heap;
  return impl;
}

// Gives an Impl and its buffers back to the heap it came from.
void destroy_impl(Renderer::Impl* impl) noexcept {
  if (!impl) return;
  const Heap heap = impl->heap;
  impl->~Impl();
  heap.release(impl, sizeof(Renderer::Impl), kHeapAlignment);
}

}  // namespace

Renderer::Renderer(Impl* impl) : impl_(impl) {}
Renderer::~Renderer() { destroy_impl(impl_); }

// The renderer object sits behind the Heap it came from (kRendererPrefix bytes), so that
// delete, which passes only the pointer, can give the block back to the caller's allocator.
void Renderer::operator delete(void* p) noexcept {
  if (!p) return;
  std::byte* raw = static_cast<std::byte*>(p) - kRendererPrefix;
  Heap* stored = std::launder(reinterpret_cast<Heap*>(raw));
  const Heap heap = *stored;
  stored->~Heap();
  heap.release(raw, kRendererBytes, kHeapAlignment);
}

Status Renderer::create(const RendererSettings& settings, std::unique_ptr<Renderer>& out) {
  if (Status st = check_before_allocating(settings); !st.ok()) return st;
  return guard_allocation(settings, [&] {
    const Heap heap(settings.allocator);
    Owned<Impl> impl = make_impl(heap);
    Status st = impl->configure(settings);
    if (!st.ok()) return st;
    void* raw = heap.allocate(kRendererBytes, kHeapAlignment);  // the last allocation: nothing can fail after it
    ::new (raw) Heap(heap);
    out.reset(::new (static_cast<std::byte*>(raw) + kRendererPrefix) Renderer(impl.release()));
    return Status::success();
  });
}

Status Renderer::reserve(const RendererSettings& settings) {
  // The new state is built beside the current one and swapped in on success, so that a
  // failure, a bad argument or an allocation, leaves the renderer as it was (for the price
  // of both states' memory at once while it runs). The worker pool is handed over when
  // the thread count stays, and handed back on failure.
  if (Status st = check_before_allocating(settings); !st.ok()) return st;
  Impl& current = *impl_;
  Owned<Impl> fresh;
  const Status st = guard_allocation(settings, [&] {
    fresh = make_impl(Heap(settings.allocator));
    if (current.pool && same_pool(settings, current.settings)) {
      fresh->pool = std::move(current.pool);
      fresh->settings = current.settings;  // for configure's same_pool
    }
    return fresh->configure(settings);
  });
  if (!st.ok()) {
    if (fresh && !current.pool) current.pool = std::move(fresh->pool);
    return st;
  }
  destroy_impl(impl_);
  impl_ = fresh.release();
  return Status::success();
}

const RendererSettings& Renderer::settings() const { return impl_->settings; }
Isa Renderer::isa() const { return impl_->isa; }
int Renderer::threads() const { return impl_->pool->threads(); }
Tasking Renderer::tasking() const { return impl_->pool->tasking(); }
std::size_t Renderer::memory_bytes() const { return impl_->memory_bytes(); }

void Renderer::Impl::begin_frame(Shading shading, int width, int height) {
  if (++epoch == 0) {  // wrapped: every tile and cache looks current again, so reset them
    std::fill(tile_epoch.begin(), tile_epoch.end(), 0u);
    std::fill(vertex_cache_owner.begin(), vertex_cache_owner.end(), ~std::uint64_t(0));
    epoch = 1;
  }
  lay_out_store(shading);
  bins.reset(tiles_for(width), tiles_for(height));
  reset_store();
}

namespace {

// The band of a frame the views are (FrameRegion), against the frame's limits; the view's
// size against the renderer's is checked by render_valid for banded and whole frames alike.
// Messages are formatted into the Status, with no allocation (status.hpp).
Status check_band(const FrameRegion& b, const ColorView& color) {
  if (b.frame_width < 1 || b.frame_height < 1 || b.frame_width > kMaxFramebufferSize ||
      b.frame_height > kMaxFramebufferSize)
    return Status::errorf(StatusCode::invalid_argument, "band: frame %dx%d must be in [1, %d] a side", b.frame_width,
                          b.frame_height, kMaxFramebufferSize);
  if (b.x < 0 || b.y < 0 || color.width > b.frame_width - b.x || color.height > b.frame_height - b.y)
    return Status::errorf(StatusCode::invalid_argument,
                          "band: %dx%d at (%d, %d) (the view's size) lies outside the frame %dx%d", color.width,
                          color.height, b.x, b.y, b.frame_width, b.frame_height);
  if (b.x % kBandColumnStep != 0)
    return Status::errorf(StatusCode::invalid_argument,
                          "band: x = %d is not a multiple of kBandColumnStep = %d (tiles must start where a "
                          "whole-frame render starts them)",
                          b.x, kBandColumnStep);
  return Status::success();
}

// One frame of a scene known to be valid (validated now, or prepared), into `band` of the
// frame when given.
Status render_valid(Renderer::Impl& m, const pipeline::SceneParts& scene, const PreparedScene* prepared,
                    Shading shading, const ColorView& color, const DepthView& depth, const IdView& ids,
                    FrameStats* stats, const FrameRegion* band);

}  // namespace

Status Renderer::render(const Scene& scene, Shading shading, const ColorView& color, const DepthView& depth,
                        const IdView& ids, FrameStats* stats, const FrameRegion* band) {
  // The pipeline indexes the caller's arrays with the scene's own indices and converts
  // its floats to integers: only a scene that passed validate() is known to stay in
  // range (docs/design.md section 11). validate() allocates nothing on success.
  if (Status st = check_views(color, depth, ids); !st.ok()) return st;
  if (Status st = validate(scene); !st.ok()) return st;
  return render_valid(*impl_, pipeline::parts_of(scene), nullptr, shading, color, depth, ids, stats, band);
}

Status Renderer::render(const SceneView& scene, Shading shading, const ColorView& color, const DepthView& depth,
                        const IdView& ids, FrameStats* stats, const FrameRegion* band) {
  if (Status st = check_views(color, depth, ids); !st.ok()) return st;
  if (Status st = validate(scene); !st.ok()) return st;
  return render_valid(*impl_, pipeline::parts_of(scene), nullptr, shading, color, depth, ids, stats, band);
}

Status Renderer::render(const PreparedScene& scene, Shading shading, const ColorView& color, const DepthView& depth,
                        const IdView& ids, FrameStats* stats, const FrameRegion* band) {
  if (Status st = check_views(color, depth, ids); !st.ok()) return st;
  return render_valid(*impl_, pipeline::parts_of(scene.scene()), &scene, shading, color, depth, ids, stats, band);
}

namespace {

Status render_valid(Renderer::Impl& m, const pipeline::SceneParts& scene, const PreparedScene* prepared,
                    Shading shading, const ColorView& color, const DepthView& depth, const IdView& ids,
                    FrameStats* stats, const FrameRegion* band) {
  // The views passed check_views() in the public overload (before validation, whose errors
  // come second).
  if (band) {
    if (Status st = check_band(*band, color); !st.ok()) return st;
  }
  if (color.width > kMaxFramebufferSize || color.height > kMaxFramebufferSize)
    return Status::errorf(StatusCode::invalid_argument, "view larger than kMaxFramebufferSize %d", kMaxFramebufferSize);
  if (color.width > m.settings.max_width || color.height > m.settings.max_height)
    return Status::errorf(StatusCode::capacity_exceeded,
                          "view %dx%d exceeds the renderer's capacity max_width x max_height = %dx%d", color.width,
                          color.height, m.settings.max_width, m.settings.max_height);
  if (color.format != PixelFormat::rgba8 && !m.settings.any_pixel_format)
    return Status::errorf(StatusCode::invalid_argument,
                          "color view format %s needs a renderer created with RendererSettings::any_pixel_format",
                          to_string(color.format));
  // The tile stage writes RGBA8 pixels as 32-bit words: into the caller's view when that is
  // rgba8 with its pixels and rows 4-byte aligned, into the renderer's frame otherwise, which
  // the resolve converts or copies byte by byte.
  const bool words_aligned = reinterpret_cast<std::uintptr_t>(color.pixels) % 4 == 0 && color.pitch_bytes % 4 == 0;
  if (color.format == PixelFormat::rgba8 && !words_aligned && !m.settings.any_pixel_format)
    return Status::errorf(StatusCode::invalid_argument,
                          "color view: the fast renderer writes rgba8 pixels as 32-bit words, so its pixels and "
                          "pitch_bytes must be multiples of 4 (pitch %td), or the renderer created with "
                          "RendererSettings::any_pixel_format",
                          color.pitch_bytes);
  const ColorView drawn = color.format == PixelFormat::rgba8 && words_aligned
                              ? color
                              : ColorView{m.staging.data(), color.width, color.height, 4 * std::ptrdiff_t(color.width)};
  const simd::LightSet lights = light_set_in_camera_space(scene.lights, *scene.camera);
  if (lights.overflow)
    return Status::errorf(StatusCode::capacity_exceeded,
                          "the fast renderer takes at most %d point and %d directional lights", simd::LightSet::kMax,
                          simd::LightSet::kMax);

  // Every buffer is already allocated; only the first frame can allocate (oneTBB warms up
  // its task pools), so only it can meet an allocation failure, after pixels were written.
  // keep_unchanged_tiles: the last frame's tile hashes apply only to the same views, mode
  // and background; they stop applying while this frame runs, until it has finished.
  const FrameRegion region = band ? *band : FrameRegion{color.width, color.height, 0, 0};
  const FrameHistoryKey key{color.pixels, color.width,   color.height, color.pitch_bytes,
                            color.format, depth.inv_z,   depth.pitch_floats, depth.unorm16,
                            depth.pitch_unorm16, ids.ids, ids.pitch,   shading,
                            background_rgba(scene.background), region.frame_width, region.frame_height,
                            region.x, region.y};
  const bool keep = m.settings.keep_unchanged_tiles;
  const bool history = keep && m.history_valid && m.history == key;
  m.history_valid = false;
  const auto draw = [&] {
    m.begin_frame(shading, color.width, color.height);
    FrameRun frame(m, scene, prepared, shading, lights, drawn, ids, region, history);
    frame.draw_instances();
    frame.finish(color, depth);
    if (keep && !frame.stats.unchanged_flushed) {
      m.history = key;
      m.history_valid = true;
    }
    if (stats) *stats = frame.stats;
  };
#if defined(__cpp_exceptions)
  try {
    draw();
  } catch (const std::bad_alloc&) {
    return Status::error(StatusCode::out_of_memory, "out of memory during the renderer's first frame");
  }
#else
  draw();
#endif
  return Status::success();
}

}  // namespace

}  // namespace facet
