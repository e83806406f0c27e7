// One Renderer::render call, as a sequence of named steps over the renderer's buffers:
// waves of geometry chunks over the instances in submission order (each chunk sets up and
// bins its own triangles on a pool thread; a wave takes chunks from as many instances as
// it holds), then the splice of the chunks' bins in submission order; tile passes when the
// store or the bin pool is full (flushes) and once at the end; the depth resolve.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/scene_parts.hpp"
#include "facet/framebuffer.hpp"
#include "facet/prepared_scene.hpp"
#include "facet/renderer.hpp"
#include "geometry/geometry_stage.hpp"
#include "renderer/renderer_impl.hpp"
#include "shading/light_key.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

class FrameRun {
 public:
  // The renderer's buffers must be ready for the frame (Renderer::Impl::begin_frame).
  // `prepared`: the scene's prepared form (its unit normals are read), or nullptr. `band`:
  // where the views lie in the frame (the whole frame: {color.width, color.height, 0, 0}).
  // `history`: with RendererSettings::keep_unchanged_tiles, whether the renderer's tile
  // hashes are the previous frame's, drawn into the same views and band (Renderer::Impl::history).
  FrameRun(Renderer::Impl& renderer, const SceneParts& scene, const PreparedScene* prepared, Shading shading,
           const simd::LightSet& lights, const ColorView& color, const IdView& ids, const FrameRegion& band,
           bool history);

  // Every instance in submission order: culls instances whole, and sets up, bins and
  // (when full) flushes the triangles of the others.
  void draw_instances();
  // The last tile pass, then the resolve: depth into `depth` when given, and the RGBA8
  // frame converted into `color` when that is not the view the tiles were drawn into.
  void finish(const ColorView& color, const DepthView& depth);

  FrameStats stats;

 private:
  // Where the geometry stage is in the scene: the next instance to look at, the instance
  // being cut into chunks with its first triangle not in a chunk yet, and how many
  // instances have their cull and triangles counted (after a stop, instances are planned
  // again: counted once).
  struct SceneCursor {
    std::size_t next_instance = 0;
    bool open = false;  // `geometry` is an instance with triangles left from `triangle`
    InstanceGeometry geometry{};
    std::size_t instance = 0;
    std::uint32_t triangle = 0;
    std::size_t counted = 0;
  };
  // Plans the next wave from `at`: up to as many chunks as the store is sure to hold
  // (flushing first when it holds none), taken in order from the visible instances.
  // Returns the number of chunks, 0 when the scene is done.
  std::uint32_t plan_wave(SceneCursor& at);
  // Chunk `c` of the wave on pool thread `worker`: set-up into the thread's store block,
  // then binning into the chunk's local bins.
  void run_chunk(std::uint32_t c, int worker);
  // Links the wave's chunk bins onto the tiles' bins in submission order (binning serially
  // after a flush when the pool ran dry); returns the chunk that stopped early (out of
  // store), or nchunks when every chunk finished.
  std::uint32_t splice_wave(std::uint32_t nchunks);
  // Bins records [first, end) one by one, the first from its tile `resume`, flushing
  // whenever the pool runs dry.
  void bin_serially(std::uint32_t first, std::uint32_t end, std::uint32_t resume);
  // A tile pass over the binned triangles (every tile when `final_pass`, so that tiles
  // nothing covered are cleared too), then empty bins. With keep_unchanged_tiles, the
  // final pass of a frame that did not flush hashes each tile's input first and leaves
  // the tiles whose hash the previous frame had alone.
  // `depth_view`: the final pass's caller wants the depth (then it goes to the renderer's
  // depth buffer for the resolve).
  void run_tiles(bool final_pass, bool depth_view = false);

  Renderer::Impl& m_;
  const SceneParts& scene_;
  const PreparedScene* prepared_;
  // The frame's light key (shading/light_key.hpp), chosen once: its lights and whether any
  // instance's material is specular. Picks the keyed kernel variants (kernels/kernels.hpp)
  // unless RendererSettings::keyed_kernels is false.
  simd::LightKey key_;
  ViewSetup view_;  // the whole frame, and the band in it
  TileFrame tiles_;
  ColorView drawn_;  // where the tile stage writes RGBA8
  int tile_count_;
  std::uint32_t passes_ = 0;
  bool keep_unchanged_, history_;
};

}  // namespace facet::pipeline
