// facet: the instruction sets the fast renderer's kernels are built for.
#pragma once

namespace facet {

// `automatic` picks the best one this CPU has (RendererSettings::isa). sse4_2, avx2 and
// avx512 are x86-64's, neon is AArch64's (Advanced SIMD, 4 lanes).
enum class Isa { automatic, scalar, sse4_2, avx2, avx512, neon };

const char* to_string(Isa isa);  // "automatic", "scalar", "sse4.2", "avx2", "avx512", "neon"

// Whether this build of facet has the ISA's kernels: the build option FACET_ISAS picks
// them among the target architecture's (scalar and automatic: always).
bool isa_built(Isa isa);

// Whether the ISA's kernels are built and this CPU has every feature they are compiled for
// (scalar and automatic: always). The features are listed in one table that also sets the
// compiler flags of the kernels (docs/design.md section 9).
bool isa_supported(Isa isa);

}  // namespace facet
