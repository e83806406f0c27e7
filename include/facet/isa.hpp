// facet: the instruction sets the fast renderer's kernels are built for.
#pragma once

namespace facet {

// `automatic` picks the best one this CPU has (RendererSettings::isa).
enum class Isa { automatic, scalar, sse4_2, avx2, avx512 };

const char* to_string(Isa isa);  // "automatic", "scalar", "sse4.2", "avx2", "avx512"

// Whether this CPU has every feature the ISA's kernels are compiled for (scalar and
// automatic: always). The features are listed in one table that also sets the compiler
// flags of the kernels (docs/design.md section 9).
bool isa_supported(Isa isa);

}  // namespace facet
