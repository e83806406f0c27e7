// Kernel code is compiled once per ISA, each time with that ISA's -m flags, into one
// program. Its inline functions and template instantiations are emitted as weak symbols,
// and the linker keeps one copy of each name: were the AVX-512 build's copy of an inline
// helper and the baseline one the same symbol, a baseline caller could end up running
// AVX-512 instructions. So every kernel header (this folder, shading/illuminate.hpp, the
// *_impl.hpp kernels) declares its contents in `inline namespace FACET_ISA`, which each
// lib/kernels/kernels_<isa>.cpp defines (isa_scalar, isa_sse4_2, isa_avx2, isa_avx512)
// before any include: code still says simd::XsimdOps, but the mangled names differ per
// ISA. tools/check_isa_symbols.sh (a ctest) checks the object files for weak symbols
// that escaped it. Baseline code includes shading/light_set.hpp and the stage headers,
// never these.
#pragma once

#ifndef FACET_ISA
#error "kernel headers are included only by lib/kernels/kernels_<isa>.cpp, which defines FACET_ISA first"
#endif
