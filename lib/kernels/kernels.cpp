#include "kernels/kernels.hpp"

namespace facet::pipeline {

Isa best_isa() {
  for (Isa isa : {Isa::avx512, Isa::avx2, Isa::sse4_2})
    if (isa_supported(isa)) return isa;
  return Isa::scalar;
}

const IsaKernels& kernels_for(Isa isa) {
  switch (isa == Isa::automatic ? best_isa() : isa) {
    case Isa::sse4_2: return kSse42Kernels;
    case Isa::avx2: return kAvx2Kernels;
    case Isa::avx512: return kAvx512Kernels;
    default: return kScalarKernels;
  }
}

}  // namespace facet::pipeline
