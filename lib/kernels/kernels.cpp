#include "kernels/kernels.hpp"

namespace facet::pipeline {

Isa best_isa() {
  for (Isa isa : {Isa::avx512, Isa::avx2, Isa::sse4_2, Isa::neon})
    if (isa_supported(isa)) return isa;
  return Isa::scalar;
}

// Only the rows built (FACET_ISAS, FACET_BUILT_<ISA>) are named: the others are not linked.
const IsaKernels& kernels_for(Isa isa) {
  switch (isa == Isa::automatic ? best_isa() : isa) {
#if defined(FACET_BUILT_SSE4_2)
    case Isa::sse4_2: return kSse42Kernels;
#endif
#if defined(FACET_BUILT_AVX2)
    case Isa::avx2: return kAvx2Kernels;
#endif
#if defined(FACET_BUILT_AVX512)
    case Isa::avx512: return kAvx512Kernels;
#endif
#if defined(FACET_BUILT_NEON)
    case Isa::neon: return kNeonKernels;
#endif
    default: return kScalarKernels;
  }
}

}  // namespace facet::pipeline
