// The vector operations the kernels use, behind one traits type per lane layout:
// XsimdOps<Arch> for xsimd batches (SSE4.2, AVX2+FMA, AVX-512, NEON on AArch64) and
// Lane1Ops for the one-lane scalar build. Kernels are templates over Ops and written once.
#pragma once

#include "simd/isa_namespace.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

#include "simd/lane1.hpp"

#if defined(__x86_64__)
#include <xmmintrin.h>  // SSE, part of baseline x86-64: Lane1Ops's estimates
#define FACET_SIMD_X86 1
#elif defined(__aarch64__)
#include <arm_neon.h>  // Advanced SIMD, part of baseline AArch64: the estimates, both layouts
#define FACET_SIMD_NEON 1
#else
#error "facet's kernels are written for x86-64 and AArch64"
#endif

#if defined(__SSE4_2__) || defined(__AVX2__) || defined(__AVX512F__) || defined(FACET_SIMD_NEON)
#include <xsimd/xsimd.hpp>
#define FACET_SIMD_XSIMD 1
#endif

#if defined(FACET_SIMD_NEON)
// xsimd 8.1's neon64 takes float division and sqrt from its Armv7 neon kernels: a
// reciprocal estimate with two Newton steps, not IEEE (2.2e-7 relative for 1/sqrt(a),
// test_quality_math), where AArch64 has FDIV and FSQRT, correctly rounded as divps and
// sqrtps. Explicit specializations, so that every use of the batch's operator/ and of
// xsimd::sqrt in a kernel takes them (each file that includes xsimd for neon64 and
// divides must include this header: the kernels do; geometry_stage.cpp does not divide).
namespace xsimd::kernel {
template <>
inline batch<float, neon64> div<neon64>(batch<float, neon64> const& lhs, batch<float, neon64> const& rhs,
                                        requires_arch<neon>) noexcept {
  return vdivq_f32(lhs, rhs);
}
template <>
inline batch<float, neon64> sqrt<neon64>(batch<float, neon64> const& arg, requires_arch<neon>) noexcept {
  return vsqrtq_f32(arg);
}
}  // namespace xsimd::kernel
#endif

namespace facet::simd {
inline namespace FACET_ISA {

#if defined(FACET_SIMD_NEON)
// AArch64's estimates have 8 bits (FRSQRTE, FRECPE: Arm ARM, "FPRSqrtEstimate"), not
// x86's 12: one Newton step of the instruction pair made for it (FRSQRTS computes
// (3 - a b) / 2, FRECPS 2 - a b) brings them to about 2^-16 relative, better than
// rsqrtps / rcpps, so a quality setting with a bare estimate keeps x86's error bound.
inline float32x4_t neon_rsqrt_estimate(float32x4_t a) {
  const float32x4_t y = vrsqrteq_f32(a);
  return vmulq_f32(y, vrsqrtsq_f32(vmulq_f32(a, y), y));
}
inline float32x4_t neon_rcp_estimate(float32x4_t a) {
  const float32x4_t y = vrecpeq_f32(a);
  return vmulq_f32(y, vrecpsq_f32(a, y));
}
#endif

#if defined(FACET_SIMD_XSIMD)
template <class Arch>
struct XsimdOps {
  using F = xsimd::batch<float, Arch>;
  using I = xsimd::batch<std::int32_t, Arch>;
  static constexpr int lanes = int(F::size);

  static F load(const float* p) { return F::load_unaligned(p); }
  static I load(const std::int32_t* p) { return I::load_unaligned(p); }
  static I load(const std::uint32_t* p) { return I::load_unaligned(reinterpret_cast<const std::int32_t*>(p)); }
  static void store(float* p, F v) { v.store_unaligned(p); }
  static void store(std::int32_t* p, I v) { v.store_unaligned(p); }
  static void store(std::uint32_t* p, I v) { v.store_unaligned(reinterpret_cast<std::int32_t*>(p)); }
  // xsimd 8.1 gathers lane by lane on every ISA; use the hardware gather where there is one.
  static F gather(const float* p, I idx) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_i32gather_ps(idx, p, 4);
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm256_i32gather_ps(p, idx, 4);
#endif
#if defined(FACET_SIMD_X86)
    if constexpr (lanes == 4) {
      return _mm_setr_ps(p[_mm_cvtsi128_si32(idx)], p[_mm_extract_epi32(idx, 1)], p[_mm_extract_epi32(idx, 2)],
                         p[_mm_extract_epi32(idx, 3)]);
    } else
#endif
    return F::gather(p, idx);
  }
  static I gather(const std::uint32_t* p, I idx) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_i32gather_epi32(idx, p, 4);
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm256_i32gather_epi32(reinterpret_cast<const int*>(p), idx, 4);
#endif
#if defined(FACET_SIMD_X86)
    if constexpr (lanes == 4) {
      const auto* q = reinterpret_cast<const int*>(p);
      return _mm_setr_epi32(q[_mm_cvtsi128_si32(idx)], q[_mm_extract_epi32(idx, 1)], q[_mm_extract_epi32(idx, 2)],
                            q[_mm_extract_epi32(idx, 3)]);
    } else
#endif
    return I::gather(reinterpret_cast<const std::int32_t*>(p), idx);
  }
  static std::int32_t first(I v) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm_cvtsi128_si32(_mm512_castsi512_si128(v));
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm_cvtsi128_si32(_mm256_castsi256_si128(v));
    else
#endif
#if defined(FACET_SIMD_NEON)
    return vgetq_lane_s32(v, 0);
#else
    return _mm_cvtsi128_si32(v);
#endif
  }
  template <class M, class V>
  static V select(M m, V a, V b) { return xsimd::select(m, a, b); }
  // A float comparison's lanes as an int32 lane mask (the same bits: all ones or zeros).
  static typename I::batch_bool_type int_mask(typename F::batch_bool_type m) {
    using IM = typename I::batch_bool_type;
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return IM(__mmask16(m));
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return IM(_mm256_castps_si256(m));
    else
#endif
#if defined(FACET_SIMD_NEON)
    return IM(uint32x4_t(m));
#else
    return IM(_mm_castps_si128(m));
#endif
  }
  // a * b + c, rounded once wherever the ISA has FMA (AVX2, AVX-512), twice otherwise.
  // The project builds with -ffp-contract=off, so this is the only way a kernel fuses.
  // xsimd 8.1 has no AVX-512 fma kernel (its generic one is a * b + c), so AVX-512 calls
  // the instruction; NEON too (FMLA; xsimd's neon fma needs __ARM_FEATURE_FMA, and its
  // fnma is the generic, unfused one), which AArch64 always has: fused, as on AVX2.
  static F fma(F a, F b, F c) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_fmadd_ps(a, b, c);
    else
#endif
#if defined(FACET_SIMD_NEON)
    return vfmaq_f32(c, a, b);
#else
    return xsimd::fma(a, b, c);
#endif
  }
  // c - a * b, rounded as fma is. Not fma(0 - a, b, c): with -ffp-contract=off, 0 - a is
  // an instruction of its own (it is not -a for a = +0), one more step on the chain.
  static F fnma(F a, F b, F c) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_fnmadd_ps(a, b, c);
    else
#endif
#if defined(FACET_SIMD_NEON)
    return vfmsq_f32(c, a, b);  // FMLS: c - a * b, one rounding
#else
    return xsimd::fnma(a, b, c);
#endif
  }
  static F sqrt(F a) { return xsimd::sqrt(a); }
  // The bare hardware estimates of 1/sqrt(a) and 1/a: relative error <= 2^-14 on AVX-512
  // (vrsqrt14ps, vrcp14ps), <= 1.5 x 2^-12 otherwise (rsqrtps, rcpps; Intel SDM).
  static F rsqrt_estimate(F a) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_rsqrt14_ps(a);
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm256_rsqrt_ps(a);
    else
#endif
#if defined(FACET_SIMD_NEON)
    return neon_rsqrt_estimate(a);
#else
    return _mm_rsqrt_ps(a);
#endif
  }
  static F rcp_estimate(F a) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_rcp14_ps(a);
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm256_rcp_ps(a);
    else
#endif
#if defined(FACET_SIMD_NEON)
    return neon_rcp_estimate(a);
#else
    return _mm_rcp_ps(a);
#endif
  }
  // 1/sqrt(a): the hardware estimate and one Newton step, ~22 bits or better (xsimd 8.1's
  // rsqrt does not compile for AVX-512).
  static F rsqrt(F a) {
    const F y = rsqrt_estimate(a);
    // y (1.5 - 0.5 a y^2), with 1.5 - (0.5 a y) y one fnma where the ISA has FMA.
    return y * fnma(F(0.5f) * a * y, y, F(1.5f));
  }
#if defined(FACET_SIMD_NEON)
  // As x86's minps / maxps, which the kernels were written against: a < b ? a : b, so a
  // NaN in either gives b (FMIN / FMAX would give the NaN).
  static F min(F a, F b) { return vbslq_f32(vcltq_f32(a, b), a, b); }
  static F max(F a, F b) { return vbslq_f32(vcgtq_f32(a, b), a, b); }
  static F floor(F a) { return vrndmq_f32(a); }  // FRINTM (xsimd 8.1's neon floor is generic)
  static F round(F a) { return vrndiq_f32(a); }  // FRINTI: the current mode, as nearbyint
  static F to_float(I a) { return vcvtq_f32_s32(a); }
  // As cvttps2dq: truncates, and NaN or a value outside int32 gives INT32_MIN, where FCVTZS
  // saturates and gives 0 for NaN (Lane1Ops::to_int says why the kernels need it).
  static I to_int(F a) {
    const uint32x4_t in_range =
        vandq_u32(vcgeq_f32(a, vdupq_n_f32(-2147483648.0f)), vcltq_f32(a, vdupq_n_f32(2147483648.0f)));
    return vbslq_s32(in_range, vcvtq_s32_f32(a), vdupq_n_s32(std::numeric_limits<std::int32_t>::min()));
  }
#else
  static F min(F a, F b) { return xsimd::min(a, b); }
  static F max(F a, F b) { return xsimd::max(a, b); }
  static F floor(F a) { return xsimd::floor(a); }
  static F round(F a) { return xsimd::nearbyint(a); }
  static F to_float(I a) { return xsimd::to_float(a); }
  static I to_int(F a) { return xsimd::to_int(a); }  // truncates
#endif
  // Lane l of the result is lane idx[l] of v, idx in [0, lanes) (pass 2's coarse samples
  // spread over a row's pixels; xsimd 8.1 has no run-time permute, so these name the
  // instructions; SSE4.2 and NEON move the lanes' bytes).
  static F permute(F v, I idx) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return _mm512_permutexvar_ps(idx, v);
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return _mm256_permutevar8x32_ps(v, idx);
    else
#endif
#if defined(FACET_SIMD_NEON)
    {
      const uint32x4_t bytes = vmlaq_n_u32(vdupq_n_u32(0x03020100u), vreinterpretq_u32_s32(idx), 0x04040404u);
      return vreinterpretq_f32_u8(vqtbl1q_u8(vreinterpretq_u8_f32(v), vreinterpretq_u8_u32(bytes)));
    }
#else
    {
      const __m128i bytes = _mm_add_epi32(_mm_mullo_epi32(idx, _mm_set1_epi32(0x04040404)), _mm_set1_epi32(0x03020100));
      return _mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(v), bytes));
    }
#endif
  }
  static I permute(I v, I idx) { return as_int(permute(as_float(v), idx)); }
  // Every fourth lane of the concatenation a b c d: a0 a4 ... b0 b4 ... (pass 2's coarse
  // samples, every fourth pixel of a row).
  static F every_fourth(F a, F b, F c, F d) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) {
      const __m512i pick = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 0, 4, 8, 12, 16, 20, 24, 28);
      const __m512 ab = _mm512_permutex2var_ps(a, pick, b), cd = _mm512_permutex2var_ps(c, pick, d);
      return _mm512_permutex2var_ps(ab, _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23), cd);
    } else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) {
      const __m256 ab = _mm256_shuffle_ps(a, b, 0), cd = _mm256_shuffle_ps(c, d, 0);  // a0 a0 b0 b0 | a4 a4 b4 b4
      return _mm256_blend_ps(_mm256_permutevar8x32_ps(ab, _mm256_setr_epi32(0, 4, 2, 6, 0, 4, 2, 6)),
                             _mm256_permutevar8x32_ps(cd, _mm256_setr_epi32(0, 4, 2, 6, 0, 4, 2, 6)), 0xF0);
    } else
#endif
#if defined(FACET_SIMD_NEON)
    return vuzp1q_f32(vuzp1q_f32(a, b), vuzp1q_f32(c, d));
#else
    return _mm_movelh_ps(_mm_unpacklo_ps(a, b), _mm_unpacklo_ps(c, d));
#endif
  }
  static I every_fourth(I a, I b, I c, I d) {
    return as_int(every_fourth(as_float(a), as_float(b), as_float(c), as_float(d)));
  }
  static I as_int(F a) { return xsimd::bitwise_cast<I>(a); }
  static F as_float(I a) { return xsimd::bitwise_cast<F>(a); }
  template <class M>
  static bool any(M m) { return xsimd::any(m); }
  template <class M>
  static int count(M m) {
#if defined(FACET_SIMD_NEON)
    return -vaddvq_s32(vreinterpretq_s32_u32(m));  // a set lane is all ones: -1
#else
    return __builtin_popcount(lane_bits(m));
#endif
  }
  // Bit l set where lane l of an int mask is.
  static unsigned lane_bits(typename I::batch_bool_type m) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) return unsigned(__mmask16(m));
    else
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8) return unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(m)));
    else
#endif
#if defined(FACET_SIMD_NEON)
    {
      // No movemask on NEON: a set lane is all ones, so AND with its bit and add across.
      const std::uint32_t lane_bit[4] = {1, 2, 4, 8};
      return unsigned(vaddvq_u32(vandq_u32(m, vld1q_u32(lane_bit))));
    }
#else
    return unsigned(_mm_movemask_ps(_mm_castsi128_ps(m)));
#endif
  }
  // Writes the lanes of v where m is set to out[0, count) and returns count, without a
  // branch per kept lane (which mispredicts where lanes are kept at random); writes up to
  // `lanes` entries, so out needs that much room past the kept ones. T: a 32-bit integer.
  template <class T>
  static std::uint32_t compact(T* out, I v, typename I::batch_bool_type m) {
    static_assert(sizeof(T) == 4);
#if defined(__AVX512F__)
    if constexpr (lanes == 16) {
      // Compress in a register, then store the whole vector (a compressing store to
      // memory is microcoded and slow on some CPUs).
      const __mmask16 k = m;
      _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(k, v));
      return std::uint32_t(__builtin_popcount(unsigned(k)));
    }
#endif
    alignas(64) std::int32_t kept[lanes];
    v.store_aligned(kept);
    const unsigned bits = lane_bits(m);
    std::uint32_t n = 0;
    for (int i = 0; i < lanes; ++i) {
      out[n] = T(kept[i]);
      n += (bits >> i) & 1u;
    }
    return n;
  }
  template <class M>
  static bool all(M m) { return xsimd::all(m); }
  // v's lanes where m holds into p, the other lanes' memory left as it is. AVX-512 stores
  // under the mask and never reads p: pass 2's stores into the caller's view, whose lines
  // are often not in cache, otherwise waited on that load (the blend after it took 27% of
  // the samples of Gouraud's pass 2 at 3840x2160; without the load, Gouraud and flat
  // frames ran 1.02-1.06x). The others store whole vectors when every lane is set.
  static void store_where(std::uint32_t* p, typename I::batch_bool_type m, I v) {
#if defined(__AVX512F__)
    if constexpr (lanes == 16) {
      _mm512_mask_storeu_epi32(p, __mmask16(m), v);
      return;
    }
#endif
    if (xsimd::all(m)) store(p, v);
    else store(p, select(m, v, load(p)));
  }
  static I lane_index() {
    alignas(64) std::int32_t v[lanes];
    for (int i = 0; i < lanes; ++i) v[i] = i;
    return I::load_aligned(v);
  }
};
#endif

// <a, b> for 3-vectors of lanes, a0 b0 + a1 b1 + a2 b2, with the last two terms fused
// (Ops::fma): the form the illumination equation and the normalizations use everywhere.
template <class Ops>
[[gnu::always_inline]] inline typename Ops::F dot3(const typename Ops::F a[3], const typename Ops::F b[3]) {
  return Ops::fma(a[2], b[2], Ops::fma(a[1], b[1], a[0] * b[0]));
}

struct Lane1Ops {
  using F = Lane1Float;
  using I = Lane1Int;
  static constexpr int lanes = 1;

  static F load(const float* p) { return *p; }
  static I load(const std::int32_t* p) { return *p; }
  static I load(const std::uint32_t* p) { return std::int32_t(*p); }
  static void store(float* p, F v) { *p = v.v; }
  static void store(std::int32_t* p, I v) { *p = v.v; }
  static void store(std::uint32_t* p, I v) { *p = std::uint32_t(v.v); }
  static void store_where(std::uint32_t* p, Lane1Bool m, I v) {
    if (m.v) *p = std::uint32_t(v.v);
  }
  static F gather(const float* p, I idx) { return p[idx.v]; }
  static I gather(const std::uint32_t* p, I idx) { return std::int32_t(p[idx.v]); }
  static Lane1Bool int_mask(Lane1Bool m) { return m; }
  static F select(Lane1Bool m, F a, F b) { return m.v ? a : b; }
  static I select(Lane1Bool m, I a, I b) { return m.v ? a : b; }
  static F fma(F a, F b, F c) { return a.v * b.v + c.v; }  // baseline x86-64: no FMA (unfused on AArch64 too)
  static F fnma(F a, F b, F c) { return c.v - a.v * b.v; }
  static F sqrt(F a) { return std::sqrt(a.v); }
  static F rsqrt(F a) { return 1.0f / std::sqrt(a.v); }
#if defined(FACET_SIMD_NEON)
  // The NEON row's estimates, lane 0 of them (neon_rsqrt_estimate: about 2^-16 relative).
  static F rsqrt_estimate(F a) { return vgetq_lane_f32(neon_rsqrt_estimate(vdupq_n_f32(a.v)), 0); }
  static F rcp_estimate(F a) { return vgetq_lane_f32(neon_rcp_estimate(vdupq_n_f32(a.v)), 0); }
#else
  // SSE's scalar estimates (baseline x86-64), as the 4-lane build's: 1.5 x 2^-12 relative.
  static F rsqrt_estimate(F a) { return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(a.v))); }
  static F rcp_estimate(F a) { return _mm_cvtss_f32(_mm_rcp_ss(_mm_set_ss(a.v))); }
#endif
  // One lane: idx is 0.
  static F permute(F v, I) { return v; }
  static I permute(I v, I) { return v; }
  static F every_fourth(F a, F, F, F) { return a; }
  static I every_fourth(I a, I, I, I) { return a; }
  static F min(F a, F b) { return a.v < b.v ? a : b; }
  static F max(F a, F b) { return a.v > b.v ? a : b; }
  static F floor(F a) { return std::floor(a.v); }
  static F round(F a) { return std::nearbyint(a.v); }
  static F to_float(I a) { return float(a.v); }
  // As cvttps2dq, the SIMD layouts' conversion: truncates, and NaN or a value outside int32
  // gives INT32_MIN (Intel SDM vol. 1, 4.8.3.7, "integer indefinite") where a cast is
  // undefined (fast_exp2 meets 2^1e14 for a specular exponent of 1e14).
  static I to_int(F a) {
    return a.v >= -2147483648.0f && a.v < 2147483648.0f ? std::int32_t(a.v) : std::numeric_limits<std::int32_t>::min();
  }
  static I as_int(F a) {
    std::int32_t r;
    std::memcpy(&r, &a.v, 4);
    return r;
  }
  static F as_float(I a) {
    float r;
    std::memcpy(&r, &a.v, 4);
    return r;
  }
  static bool any(Lane1Bool m) { return m.v; }
  static bool all(Lane1Bool m) { return m.v; }
  static std::int32_t first(I v) { return v.v; }
  static int count(Lane1Bool m) { return m.v ? 1 : 0; }
  template <class T>
  static std::uint32_t compact(T* out, I v, Lane1Bool m) {
    out[0] = T(v.v);
    return m.v ? 1u : 0u;
  }
  static I lane_index() { return 0; }
};

}  // namespace FACET_ISA
}  // namespace facet::simd
