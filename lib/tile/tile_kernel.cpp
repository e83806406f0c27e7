#include "tile/tile_stage.hpp"

namespace facet::pipeline {

TileKernel tile_kernel(Isa isa) {
  switch (isa) {
    case Isa::sse4_2: return tile_kernel_sse4_2();
    case Isa::avx2: return tile_kernel_avx2();
    case Isa::avx512: return tile_kernel_avx512();
    default: return tile_kernel_scalar();
  }
}

TilePasses tile_passes(Isa isa) {
  switch (isa) {
    case Isa::sse4_2: return tile_passes_sse4_2();
    case Isa::avx2: return tile_passes_avx2();
    case Isa::avx512: return tile_passes_avx512();
    default: return tile_passes_scalar();
  }
}

}  // namespace facet::pipeline
