// A 64-bit hash of everything that decides a tile's pixels in one tile pass, for
// RendererSettings::keep_unchanged_tiles: a tile whose hash equals the previous frame's
// keeps its pixels, ids and depth untouched (docs/design.md, "Unchanged tiles").
#pragma once

#include <cstdint>

#include "shading/light_key.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

// What every tile of a frame shares: the shading mode, the background, the light set
// (the entries in use: the rest of its arrays is never read) and the frame's light key,
// which picks the kernel variant.
std::uint64_t tile_frame_seed(const TileFrame& frame, const simd::LightKey& key);

// The tile's bin in submission order: per record its raster record's bytes and the shade
// data the frame's mode reads (attribute planes, color, id, specular exponent and cut),
// then the record count; seeded with tile_frame_seed. Record indices are not hashed: where
// a record sits in the store is not part of the tile's input.
std::uint64_t tile_input_hash(const TileFrame& frame, int tile, std::uint64_t seed);

}  // namespace facet::pipeline
