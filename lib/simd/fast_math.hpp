// Cheap vector log2 / exp2 / pow for the specular term x^s, x in (0, 1], s <= ~1000.
//
// Error budget: x^s = exp2(s log2 x), so an absolute error e in log2 x becomes a relative
// error of about s ln2 e in the result; with s = 500 and the specular term worth up to
// 0.6 * 255 = 153 levels, e must stay below ~1e-6 for a tenth of a level. log2 uses the
// atanh series in t = (m - 1)/(m + 1) with the mantissa m in [sqrt(1/2), sqrt(2)),
// |t| <= 0.172, to t^7: truncation 2/ln2 t^9/9 < 4e-8, and near x = 1 (the highlight,
// where it matters) the error is relative to log2 x itself. exp2 splits off the nearest
// integer and uses the Taylor series of 2^f, |f| <= 1/2, to f^7: truncation < 1e-8.
// Measured against std::pow in double over 2e6 x in (0, 1] (Lane1Ops and AVX-512 FMA
// builds alike): |log2 error| <= 9.4e-7 (at x near 0, where log2 x ~ -21: 5e-8
// relative), |x^s error| <= 1.2e-7 absolute for s = 1, 10, 50, 500 and 1000 (relative
// 1.3e-5 at s = 500), i.e. < 1e-4 of a level for a 0.6 light: far below rounding.
#pragma once

#include "simd/isa_namespace.hpp"

#include <cmath>
#include <cstdint>

#include "facet/quality.hpp"

namespace facet::simd {
inline namespace FACET_ISA {

template <class Ops>
[[gnu::always_inline]] inline typename Ops::F fast_log2(typename Ops::F x) {
  using F = typename Ops::F;
  using I = typename Ops::I;
  const I bits = Ops::as_int(x);
  I e = ((bits >> 23) & I(255)) - I(127);
  F m = Ops::as_float((bits & I(0x007fffff)) | I(0x3f800000));  // [1, 2)
  // Fold [sqrt2, 2) down to [sqrt2/2, 1): m /= 2, e += 1.
  const auto big = m > F(1.41421356f);
  m = Ops::select(big, m * F(0.5f), m);
  const F ef = Ops::to_float(e) + Ops::select(big, F(1.0f), F(0.0f));
  const F t = (m - F(1.0f)) / (m + F(1.0f));
  const F t2 = t * t;
  // 2/ln2 * (t + t^3/3 + t^5/5 + t^7/7)
  F p = Ops::fma(t2, F(2.0f / 7.0f * 1.44269504f), F(2.0f / 5.0f * 1.44269504f));
  p = Ops::fma(p, t2, F(2.0f / 3.0f * 1.44269504f));
  p = Ops::fma(p, t2, F(2.0f * 1.44269504f));
  return Ops::fma(p, t, ef);
}

template <class Ops>
[[gnu::always_inline]] inline typename Ops::F fast_exp2(typename Ops::F y) {
  using F = typename Ops::F;
  using I = typename Ops::I;
  y = Ops::max(y, F(-126.0f));
  const F k = Ops::round(y);
  const F f = (y - k) * F(0.693147181f);  // 2^(y-k) = e^f, |f| <= 0.3466
  // Estrin's scheme (shorter dependency chain than Horner; the shading loop is latency-bound).
  const F f2 = f * f, f4 = f2 * f2;
  const F p01 = Ops::fma(f, F(1.0f), F(1.0f)), p23 = Ops::fma(f, F(1.0f / 6.0f), F(0.5f));
  const F p45 = Ops::fma(f, F(1.0f / 120.0f), F(1.0f / 24.0f)), p67 = Ops::fma(f, F(1.0f / 5040.0f), F(1.0f / 720.0f));
  const F p = Ops::fma(f4, Ops::fma(f2, p67, p45), Ops::fma(f2, p23, p01));
  const I scale = (Ops::to_int(k) + I(127)) << 23;
  return p * Ops::as_float(scale);
}

// x^s for x > 0 (callers mask out x <= 0).
template <class Ops>
[[gnu::always_inline]] inline typename Ops::F fast_pow(typename Ops::F x, typename Ops::F s) {
  return fast_exp2<Ops>(s * fast_log2<Ops>(x));
}

// SpecularPow::fast (include/facet/quality.hpp). log2: the same fold and series to t^5,
// t = (m - 1) * rcp_estimate(m + 1) instead of a divide. The estimate's relative error r
// (2^-14 on AVX-512, 1.5 x 2^-12 otherwise) makes log2 x off by about r of itself (t and
// the series scale together; for x < sqrt(1/2) the mantissa's share is below |log2 x|),
// and a relative error r in s log2 x moves x^s = e^-u (u = -s ln x) by u e^-u r <= r/e
// absolutely, whatever s: the highlight's exponent does not amplify it. The series' own
// truncation is 2/ln2 t^7/7 <= 2e-6 (|t| <= 0.172), relative t^6 3/7 <= 1.1e-5. exp2:
// Taylor to f^4 on |f| <= ln2/2, truncation f^5/120 <= 4.2e-5 relative.
template <class Ops>
[[gnu::always_inline]] inline typename Ops::F cheap_log2(typename Ops::F x) {
  using F = typename Ops::F;
  using I = typename Ops::I;
  const I bits = Ops::as_int(x);
  I e = ((bits >> 23) & I(255)) - I(127);
  F m = Ops::as_float((bits & I(0x007fffff)) | I(0x3f800000));  // [1, 2)
  const auto big = m > F(1.41421356f);
  m = Ops::select(big, m * F(0.5f), m);
  const F ef = Ops::to_float(e) + Ops::select(big, F(1.0f), F(0.0f));
  const F t = (m - F(1.0f)) * Ops::rcp_estimate(m + F(1.0f));
  const F t2 = t * t;
  // 2/ln2 * (t + t^3/3 + t^5/5)
  F p = Ops::fma(t2, F(2.0f / 5.0f * 1.44269504f), F(2.0f / 3.0f * 1.44269504f));
  p = Ops::fma(p, t2, F(2.0f * 1.44269504f));
  return Ops::fma(p, t, ef);
}

template <class Ops>
[[gnu::always_inline]] inline typename Ops::F cheap_exp2(typename Ops::F y) {
  using F = typename Ops::F;
  using I = typename Ops::I;
  y = Ops::max(y, F(-126.0f));
  const F k = Ops::round(y);
  const F f = (y - k) * F(0.693147181f);
  const F f2 = f * f;
  const F p01 = Ops::fma(f, F(1.0f), F(1.0f)), p23 = Ops::fma(f, F(1.0f / 6.0f), F(0.5f));
  const F p = Ops::fma(f2, Ops::fma(f2, F(1.0f / 24.0f), p23), p01);
  const I scale = (Ops::to_int(k) + I(127)) << 23;
  return p * Ops::as_float(scale);
}

// SpecularPow::exact: std::pow per lane (glibc's powf, within 1 ulp).
template <class Ops>
[[gnu::always_inline]] inline typename Ops::F exact_pow(typename Ops::F x, typename Ops::F s) {
  alignas(64) float xv[Ops::lanes], sv[Ops::lanes];
  Ops::store(xv, x);
  Ops::store(sv, s);
  for (int i = 0; i < Ops::lanes; ++i) xv[i] = std::pow(xv[i], sv[i]);
  return Ops::load(xv);
}

// x^s by method M, for x > 0 (the specular term's power).
template <class Ops, SpecularPow M>
[[gnu::always_inline]] inline typename Ops::F specular_pow(typename Ops::F x, typename Ops::F s) {
  if constexpr (M == SpecularPow::exact) return exact_pow<Ops>(x, s);
  else if constexpr (M == SpecularPow::polynomial) return fast_pow<Ops>(x, s);
  else return cheap_exp2<Ops>(s * cheap_log2<Ops>(x));
}

// 1/sqrt(a) by method M.
template <class Ops, InvSqrt M>
[[gnu::always_inline]] inline typename Ops::F inv_sqrt(typename Ops::F a) {
  if constexpr (M == InvSqrt::exact) return typename Ops::F(1.0f) / Ops::sqrt(a);
  else if constexpr (M == InvSqrt::newton) return Ops::rsqrt(a);
  else return Ops::rsqrt_estimate(a);
}

// 1/a by method M (Phong's z from 1/z).
template <class Ops, Recip M>
[[gnu::always_inline]] inline typename Ops::F recip(typename Ops::F a) {
  if constexpr (M == Recip::exact) return typename Ops::F(1.0f) / a;
  else return Ops::rcp_estimate(a);
}

}  // namespace FACET_ISA
}  // namespace facet::simd
