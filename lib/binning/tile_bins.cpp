#include "binning/tile_bins.hpp"

namespace facet::pipeline {

void TileBins::allocate(std::size_t blocks, int max_tiles) {
  pool_.assign(blocks, BinBlock{});
  head_.assign(std::size_t(max_tiles), kNone);
  tail_.assign(std::size_t(max_tiles), kNone);
  used_ = 0;
}

void TileBins::reset(int tiles_x, int tiles_y) {
  tiles_x_ = tiles_x;
  tiles_y_ = tiles_y;
  const int n = tiles_x * tiles_y;
  for (int i = 0; i < n; ++i) head_[i] = tail_[i] = kNone;
  used_ = 0;
}

std::uint32_t TileBins::bin(const RasterRecord& r, std::uint32_t index, std::uint32_t resume) {
  const int tx0 = r.x0 / kTileSize, tx1 = r.x1 / kTileSize;
  const int ty0 = r.y0 / kTileSize, ty1 = r.y1 / kTileSize;
  const int w = tx1 - tx0 + 1;
  const std::uint32_t total = std::uint32_t(w * (ty1 - ty0 + 1));
  for (std::uint32_t k = resume; k < total; ++k) {
    const int tile = (ty0 + int(k) / w) * tiles_x_ + tx0 + int(k) % w;
    std::uint32_t b = tail_[tile];
    if (b == kNone || pool_[b].count == BinBlock::kEntries) {
      if (used_ == pool_.size()) return k;
      const std::uint32_t nb = used_++;
      pool_[nb].count = 0;
      pool_[nb].next = kNone;
      if (b == kNone) head_[tile] = nb;
      else pool_[b].next = nb;
      tail_[tile] = nb;
      b = nb;
    }
    pool_[b].entry[pool_[b].count++] = index;
  }
  return kNone;
}

}  // namespace facet::pipeline
