#include "tile/tile_frame.hpp"

#include "base/limits.hpp"

namespace facet::pipeline {

TileFrame make_tile_frame(const TriangleStore& store, const TileBins& bins, const TileDepth& depth,
                          const ColorView& color, const IdView& ids, Shading shading, const simd::LightSet& lights,
                          const Color8& background) {
  TileFrame tf{};
  tf.raster = store.raster;
  tf.store = store.shade;
  tf.bins = &bins;
  tf.depth = depth.depth;
  tf.tile_epoch = depth.tile_epoch;
  tf.epoch = depth.epoch;
  tf.color = color.pixels;
  tf.color_pitch = color.pitch_bytes;
  tf.ids = ids.ids;
  tf.ids_pitch = ids.pitch;
  tf.width = color.width;
  tf.height = color.height;
  tf.tiles_x = tiles_for(color.width);
  tf.frame_x = tf.frame_y = 0;
  tf.frame_width = color.width;
  tf.frame_height = color.height;
  tf.shading = shading;
  tf.lights = &lights;
  tf.background = background_rgba(background);
  tf.tile_far = depth.tile_far;
  tf.accepted_rectangle = tf.block_level = tf.block_depth = tf.covered_clear = true;
  // Not in curved frames: a sphere patch lies nearer than its record's plane, which the
  // drop's depth comparison reads (tile/tile_kernel_impl.hpp, covered_start).
  tf.covered_drop = shading != Shading::curved;
  tf.view_cleared = false;
  return tf;
}

}  // namespace facet::pipeline
