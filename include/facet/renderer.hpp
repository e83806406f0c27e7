// facet: the fast renderer.
//
// Pipeline: geometry (transform, cull instances and back faces, clip at the near plane,
// project, snap to fixed point, triangle setup) -> binning into screen tiles -> tile
// stage on the renderer's thread pool, oneTBB by default (RendererSettings::tasking)
// (integer half-space coverage with a top-left fill rule, 1/z depth and shading in SIMD
// lanes) -> resolve into the caller's view.
//
// Memory: every buffer is sized by create() or reserve(); render() makes no heap
// allocation after the first frame. A frame whose triangles overflow the bin budget is
// flushed in parts (same pixels, bounded memory). Output is bit-identical for any thread
// count, any bin budget and on every run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "facet/allocator.hpp"
#include "facet/framebuffer.hpp"
#include "facet/isa.hpp"
#include "facet/quality.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/scene.hpp"
#include "facet/scene_view.hpp"
#include "facet/shading.hpp"
#include "facet/tasking.hpp"

namespace facet {

// Work the fast renderer skips because it cannot change a pixel. Every skip is on by
// default; turning one off gives bit-identical color, depth and ids (tests/test_skips.cpp)
// and only costs time, so that each skip's saving can be measured as a ratio in one run
// (bench/bench_skips.cpp, `facet render --no-skip NAME`). FrameStats counts what each
// one skipped.
struct SkipSettings {
  // Instances whose bounding sphere lies outside the view frustum are not transformed at
  // all (FrameStats::instances_culled).
  bool instance_cull = true;
  // A prepared scene's runs of 32 triangles (facet::TriangleCluster) whose bounds prove
  // that every triangle faces away, or that none holds a pixel center of the view, by a
  // margin no rounding or snapping undoes, are not transformed at all
  // (FrameStats::culled_back_cluster, culled_outside_cluster). Not in curved frames, where
  // a triangle facing away may still show its sphere patch.
  bool cluster_cull = true;
  // Triangles whose pixel box holds at most 3x3 pixel centers and that cover none of them
  // are dropped before set-up (counted in FrameStats::culled_between_centers, with the
  // triangles whose box holds no pixel center at all, which are always dropped).
  bool small_triangle_cull = true;
  // A (triangle, tile) rectangle inside all three edges takes the depth test alone, with
  // no edge arithmetic (FrameStats::tile_pairs_whole counts those covering the tile).
  bool accepted_rectangle = true;
  // Large rectangles are walked in 8x8 blocks (one vector wide with 16 lanes), each
  // rejected or accepted whole from its corners (FrameStats::blocks_accepted, _rejected).
  bool block_level = true;
  // Hierarchical depth: once a triangle has covered a whole tile, the tile keeps a lower
  // bound of the 1/z it holds, and a later triangle whose largest 1/z over the tile is at
  // most that bound is rejected before coverage (FrameStats::triangles_depth_culled).
  bool tile_depth = true;
  // A tile that a triangle covers whole in its first pass of the frame is not cleared to
  // the background first: pass 2 writes every one of its pixels (FrameStats::clears_skipped).
  bool covered_clear = true;
  // Hierarchical depth per 8x8 block (16x8 with 16 lanes) of the block level: a block that
  // a triangle covered whole keeps a lower bound of its 1/z for the tile pass, and a later
  // triangle whose largest 1/z over the block is at most that bound skips the block before
  // its edges are tested (FrameStats::blocks_depth_culled).
  bool block_depth = true;
  // A tile drops the triangles binned before the last one that covers it whole and whose
  // smallest 1/z over it is above every earlier one's largest: pass 1 starts there
  // (FrameStats::triangles_dropped).
  bool covered_drop = true;
  // A frame drawn in one pass (no flush) without a depth view keeps each tile's depth in
  // the tile task's scratch, in cache, for the tile's two passes: the renderer's frame-sized
  // depth buffer is neither cleared nor written (FrameStats::depth_in_cache).
  bool depth_in_cache = true;
};

struct RendererSettings {
  int max_width = 1920;   // largest framebuffer render() accepts (<= kMaxFramebufferSize)
  int max_height = 1080;
  int threads = 0;        // 0 = all cores; 1 = no worker threads at all; at most kMaxThreads
  // Memory for triangle setup data (per triangle: 88 B flat, 108 B Gouraud, 140 B Phong,
  // 244 B curved) and
  // bins (an eighth of it) together.
  // A frame needing more is flushed: same pixels, more tile-stage passes.
  std::size_t bin_budget_bytes = std::size_t(64) << 20;
  Isa isa = Isa::automatic;
  // The shading approximations (facet/quality.hpp): the default, kQualityStandard, is the
  // arithmetic of tests/golden/fast_path.txt; kQualityExact, kQualityFast and
  // kQualityFastest trade speed for error with the bounds that header states.
  ShadingQuality quality = kQualityStandard;
  // Kernels keyed on the frame (docs/design.md, "Kernel variants keyed on the frame"): at
  // kQualityStandard and kQualityFastest, Phong's per-pixel shading and batch lighting run
  // a variant built for the frame's light types and materials (no light loop for one point
  // light, no specular math for matte scenes, ...). The same pixels either way; false runs
  // the general kernel (tests, and measuring what the variants save).
  bool keyed_kernels = true;
  // How parallel loops run (facet/tasking.hpp). threads is the pool's size for every
  // tasking, the caller's included: Tasking::caller gets at most `threads` jobs a loop.
  Tasking tasking = Tasking::automatic;
  CallerPool caller_pool;  // Tasking::caller only
  // Where the renderer's memory comes from: the caller's aligned allocation callbacks, or
  // (unset) operator new. Everything create() and reserve() allocate goes through it,
  // memory_required() bytes in all; oneTBB's arena internals do not (threads > 1).
  AllocatorCallbacks allocator;
  // Whether render() takes color views of every PixelFormat (facet/framebuffer.hpp), not
  // only rgba8: the renderer then holds an RGBA8 frame of max_width x max_height (4 bytes a
  // pixel, counted by memory_required()) that the tile stage draws into and the resolve
  // converts from, tile by tile. 16-bit depth needs no such frame.
  bool any_pixel_format = false;
  // Each skip can be turned off (SkipSettings); they never change a pixel.
  SkipSettings skips;
  // The caller promises that the color view already holds the background (alpha 0) and
  // the id view 0 wherever this frame covers nothing, as after a previous render() of a
  // scene with the same background that covered no more pixels, or a fill by the caller:
  // tiles are then never cleared, only their depth. Pixels a frame does not cover are
  // left as they are: with a view not so cleared, they keep what it held.
  bool view_cleared = false;
  // Unchanged tiles across frames (opt-in; docs/design.md, "Unchanged tiles"): each tile's
  // input (its binned triangle records in order, the lights, the background and the
  // shading mode) is hashed, 64 bits, and a tile whose hash equals the previous frame's is
  // left untouched: its color, ids and depth keep what that frame wrote, so the frame is
  // the one a full render gives. The caller promises to pass the same views (pointers,
  // sizes, pitches, formats) and to leave their pixels untouched between frames; a change
  // of any view, of the shading mode or the background, a reserve(), or a frame that
  // flushes (FrameStats::unchanged_flushed) makes the next frame draw every tile.
  // Costs 9 bytes a tile of max_width x max_height (memory_required() counts them).
  bool keep_unchanged_tiles = false;
};

// The largest supported framebuffer side (limited by the fixed-point range).
constexpr int kMaxFramebufferSize = 8192;
// The most threads a renderer takes (RendererSettings::threads).
constexpr int kMaxThreads = 256;
// The largest bin budget: 64 GiB, whose store of flat records stays under the store's
// 2^30-record index range.
constexpr std::size_t kMaxBinBudgetBytes = std::size_t(64) << 30;

// A band: the part of a larger frame that one render() call draws (docs/design.md, "Pixel
// formats and bands"). The views are the band's size, width x height, and receive columns
// [x, x + width) and rows [y, y + height) of the frame_width x frame_height frame, with
// the pixels a render of the whole frame gives there, bit for bit (color in every format,
// depth, ids). So a display with little memory draws a frame in strips, with a renderer
// whose max_width x max_height bound the band, not the frame. The frame is at most
// kMaxFramebufferSize a side and must hold the band; x must be a multiple of
// kBandColumnStep (the tile size: tiles then start on the columns where a whole-frame
// render starts them, which 1/z's float steps along a tile row depend on); y and the band's
// size are free. Triangles outside the band are culled before binning (off screen).
struct FrameRegion {
  int frame_width = 0, frame_height = 0;
  int x = 0, y = 0;
};
constexpr int kBandColumnStep = 64;

// Per frame. Every count is the same for any thread count, tasking and run (sums of per-chunk
// and per-tile counts); with a bin budget that flushes, tile counts are per tile pass.
struct FrameStats {
  std::uint64_t instances_culled = 0;    // whole instances outside the view frustum
  std::uint64_t triangles_in = 0;        // of the instances not culled
  std::uint64_t triangles_culled = 0;    // back-facing, zero-area, off-screen, or small and between pixel centers
  // triangles_culled by cause (they add up to it):
  std::uint64_t culled_back_face = 0;        // facing away (snapped area < 0, or in camera space)
  std::uint64_t culled_zero_area = 0;        // snapped area 0, a degenerate plane, or clipped to a line
  std::uint64_t culled_off_screen = 0;       // pixel centers in its box, none in the view; or behind the near plane
  std::uint64_t culled_between_centers = 0;  // no pixel center in its box, or small and covering none of them
  std::uint64_t culled_back_cluster = 0;     // facing away, in a cluster skipped whole (SkipSettings::cluster_cull)
  std::uint64_t culled_outside_cluster = 0;  // outside the view, in a cluster skipped whole (the same)
  std::uint64_t triangles_clipped = 0;   // that crossed the near plane
  std::uint64_t triangles_binned = 0;
  // Shading::curved only (docs/design.md section 2, the fallback rule): of triangles_binned,
  // those drawn as plain Phong, by the per-triangle rule that decided. Per-pixel fallbacks
  // (a ray missing the sphere or hitting it beyond the reach) are not counted.
  std::uint64_t curved_planar = 0;  // the corner normals agree, or the sphere is their plane to L/8192
  std::uint64_t curved_misfit = 0;  // |r| < L/4 or a corner off the sphere: a crease, inconsistent normals
  // Shading::curved only: of triangles_binned, the sphere patches (docs/design.md section 2,
  // "Sphere patches"): drawn where their sphere is, with its depth; back faces included,
  // whose patch shows at a silhouette (they are not in culled_back_face).
  std::uint64_t curved_patches = 0;
  std::uint64_t tiles_rasterized = 0;    // tile passes (a tile counts once per flush)
  std::uint64_t fragments_shaded = 0;    // pixels shaded (visible after depth)
  // Tile stage, per tile pass (flushes included):
  std::uint64_t tiles_whole = 0;         // tiles some triangle covered whole
  std::uint64_t tiles_partial = 0;       // tiles with binned triangles, none covering the tile
  std::uint64_t tiles_empty = 0;         // tiles nothing was binned to all frame: only cleared
  std::uint64_t clears_skipped = 0;      // tiles not cleared: covered whole (or view_cleared)
  std::uint64_t depth_in_cache = 0;      // 1: the tiles' depth stayed in their scratch (SkipSettings::depth_in_cache)
  std::uint64_t tile_pairs_out = 0;      // (triangle, tile) pairs whose rectangle the edges reject
  std::uint64_t tile_pairs_partial = 0;  // pairs rasterized with at least one edge stepped
  std::uint64_t tile_pairs_whole = 0;    // pairs inside all three edges over their rectangle
  std::uint64_t blocks_accepted = 0;     // block level: blocks inside all edges (depth test only)
  std::uint64_t blocks_rejected = 0;     // block level: blocks outside an edge (skipped)
  std::uint64_t triangles_depth_culled = 0;     // pairs rejected by the tile's hierarchical depth
  std::uint64_t blocks_depth_culled = 0;        // block level: blocks rejected by the block's hierarchical depth
  std::uint64_t triangles_dropped = 0;          // pairs before a nearer triangle covering the tile: skipped
  std::uint64_t fragments_depth_rejected = 0;   // covered pixels failing the depth test in pass 1
  // keep_unchanged_tiles only:
  std::uint64_t tiles_unchanged = 0;       // tiles whose input equalled the previous frame's: left untouched
  std::uint32_t unchanged_no_history = 0;  // 1: every tile drawn, no previous frame to compare with
                                           //    (the first, or views, mode or background changed, or reserve())
  std::uint32_t unchanged_flushed = 0;     // 1: the frame flushed, so every tile was drawn and no history kept
  std::uint32_t flushes = 0;             // tile-stage passes beyond the first
  // Wall-clock stage split. Binning runs inside the geometry tasks (each chunk bins its own
  // triangles), so geometry_ms includes it; binning_ms is the serial part: splicing the
  // chunks' bins in order, and binning after a flush when the bin pool ran dry mid-wave.
  // A flush's tile pass counts in tile_ms only; the four add up to at most the frame's time.
  double geometry_ms = 0, binning_ms = 0, tile_ms = 0, resolve_ms = 0;
};

class Renderer {
 public:
  // Builds a renderer. Errors: invalid_argument (sizes, threads, budget too small to hold
  // one triangle per tile or above kMaxBinBudgetBytes, a quality outside its enums,
  // Tasking::caller without caller_pool.run), unsupported (a forced ISA this CPU lacks,
  // Tasking::onetbb in a build without oneTBB), out_of_memory (an allocation or a worker
  // thread failed; nothing is kept).
  // The renderer, like all its memory, comes from settings.allocator when given; deleting
  // it (std::unique_ptr does) gives it back there.
  static Status create(const RendererSettings& settings, std::unique_ptr<Renderer>& out);
  // The bytes a renderer created with `settings` holds (what memory_bytes() will report),
  // without creating one: its buffers and the renderer and pool objects, all taken by
  // create() from settings.allocator (or operator new). Not counted: what oneTBB allocates
  // inside the pool's arena and the worker threads' stacks (threads > 1 only). Errors:
  // create()'s invalid_argument; a forced ISA is not checked.
  static Status memory_required(const RendererSettings& settings, std::size_t& bytes);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  // Gives the renderer's block back to the allocator create() took it from.
  static void operator delete(void* p) noexcept;

  // Re-sizes the buffers between frames (allocates, from settings.allocator: the old
  // buffers go back to the allocator they came from). Same errors as create(); on error the
  // renderer is left as it was. While it runs, the old and the new buffers coexist.
  Status reserve(const RendererSettings& settings);

  // Renders `scene` into `color` (and 1/z into `depth`, instance index + 1 into `ids`,
  // when given; same size as color). Any scene may be passed: it is validated first, as
  // validate() does (invalid_scene, naming the model, triangle, instance or light), so
  // nothing out of range or non-finite reaches the pipeline. Other errors:
  // capacity_exceeded when the view is larger than max_width x max_height or the scene
  // has more than 16 point or 16 directional lights; invalid_argument for a malformed
  // view, or one not rgba8 without settings().any_pixel_format. Nothing is written on error, except out_of_memory, which only the first frame
  // can meet (oneTBB's warm-up). Cost: O(triangles + covered pixels) / threads, plus the
  // validation, O(positions + normals + triangles) on the calling thread; no heap
  // allocation after the renderer's first frame.
  // `band`, when given, makes the views one band of a larger frame (FrameRegion); a band
  // outside its frame, a frame side outside [1, kMaxFramebufferSize] or an x off
  // kBandColumnStep is invalid_argument, a band larger than max_width x max_height
  // capacity_exceeded. Cost then: the whole frame's geometry, the band's pixels.
  Status render(const Scene& scene, Shading shading, const ColorView& color,
                const DepthView& depth = {}, const IdView& ids = {}, FrameStats* stats = nullptr,
                const FrameRegion* band = nullptr);
  // The same pixels for a scene borrowed from the caller's arrays (facet/scene_view.hpp),
  // read in place during the call: validated first as validate(const SceneView&) does,
  // normals made unit per frame, the same errors, bands and costs otherwise. Meshes whose
  // triangles are not laid out as Triangle are read a chunk (4096 triangles) at a time
  // into a per-thread buffer of the renderer's.
  Status render(const SceneView& scene, Shading shading, const ColorView& color,
                const DepthView& depth = {}, const IdView& ids = {}, FrameStats* stats = nullptr,
                const FrameRegion* band = nullptr);
  // The same pixels for a scene validated once (PreparedScene::prepare): no per-frame
  // validation, and normals made unit once per scene instead of per frame.
  Status render(const PreparedScene& scene, Shading shading, const ColorView& color,
                const DepthView& depth = {}, const IdView& ids = {}, FrameStats* stats = nullptr,
                const FrameRegion* band = nullptr);

  const RendererSettings& settings() const;
  Isa isa() const;                    // the kernels in use
  // Threads the pool runs: settings().threads (0: the cores this process may use), with
  // oneTBB at most what it allows the process (tbb::global_control::max_allowed_parallelism).
  int threads() const;
  // The tasking in use: automatic resolved to onetbb or std_threads (std_threads also
  // stands in for onetbb under ThreadSanitizer, which cannot see oneTBB's synchronization).
  Tasking tasking() const;
  std::size_t memory_bytes() const;   // everything the renderer holds

  struct Impl;

 private:
  explicit Renderer(Impl* impl);
  Impl* impl_;  // from the renderer's allocator, destroyed by ~Renderer
};

}  // namespace facet
