// facet: the fast renderer's shading quality (docs/design.md section 2, "Quality levels").
//
// The fast path's shading approximates functions in float lanes; each is a knob (x^s and
// 1/sqrt with three settings, Phong's 1/iz with two), and four named levels pick common
// settings; a fifth, `coarse`, also lights fewer pixels (ShadingRate::coarse, below). The
// renderer picks the kernels of its setting once, at create() or reserve() (compile-time
// template parameters, one build per setting and ISA): no branch per pixel. Quality
// changes only lighting (Phong per pixel; flat and Gouraud per triangle or corner), never
// coverage, depth or ids.
//
// Error bounds, measured over the whole input range by tests/test_quality_math.cpp (which
// asserts them for every ISA this CPU has): x in (cut, 1] with cut = 2^(-24/s) (below it
// the term is 0 at every level), s from 0 up to where cut rounds to 1 (s ~ 4e8; above,
// nothing is lit), against double std::pow and 1/std::sqrt. "Levels" are 8-bit levels
// per unit of light intensity on a channel of 255 (a 0.6 light: 0.6 x that).
//
//   x^s (specular power)         absolute error   levels     relative error where x^s >= 2^-8
//   SpecularPow::exact           6e-8             1.5e-5     1.2e-7 (1 ulp)
//   SpecularPow::polynomial      1.5e-7           3.8e-5     1.5e-6
//   SpecularPow::fast  AVX-512   5e-5             0.013      4e-4
//                      others    2e-4             0.051      2.4e-3
//
//   1/sqrt(a), relative error    scalar    SSE4.2 / AVX2   AVX-512   levels on a diffuse term
//   InvSqrt::exact               1e-7      1e-7            1e-7      2.6e-5
//   InvSqrt::newton              1e-7      2.5e-7          1.5e-7    6.4e-5
//   InvSqrt::estimate            3.7e-4    3.7e-4          6.1e-5    0.093 (AVX-512: 0.016)
//
//   1/x, relative error, x in [2^-125, 2^125]   scalar / SSE4.2 / AVX2   AVX-512
//   Recip::exact                                6e-8 (2^-24)             6e-8
//   Recip::estimate                             3.7e-4 (1.5 x 2^-12)     6.1e-5 (2^-14)
//
// Recip::estimate's relative error r scales P = (x', y', 1) z by 1 + r per pixel, so V's
// direction and a directional light's terms do not move; a point light's L = S - P moves by
// r |P|. On the built-in scenes it adds 0.001 to 0.002 levels RMSE to the image
// (performance.md, "Quality levels").
//
// (Measured on an AMD EPYC with AVX-512, with a margin: exact x^s 3.0e-8, polynomial
// 1.27e-7, fast 4.3e-5 (AVX-512) and 1.16e-4 (rcpps, 2.6e-4 relative on this CPU; the
// bound allows for the specified 3.7e-4); 1/sqrt newton 0.9 / 2.2 / 2.0 / 1.3e-7 for
// scalar / SSE4.2 / AVX2 / AVX-512; the estimates' rows are their specified bounds,
// 1.5 x 2^-12 and 2^-14, measured 2.6e-4 and 6.0e-5; 1/x: the divide 6.0e-8, the
// estimates 3.2e-4 (rcpps) and 5.4e-5 (vrcp14ps).) The fast power's error is
// absolute, not relative to x^s: a relative error r in log2 x moves x^s = e^-u by
// u e^-u r <= r/e, whatever s.
//
// An error e relative in 1/sqrt moves a diffuse term by e and cos(R, V) by up to ~5e
// (|L|, |V| and the normal's length), which the power multiplies by s: on `spheres`
// (s = 500) `estimate` moves highlight pixels by up to 3 levels, 0.04 levels RMSE over the
// image (docs/performance.md, "Quality levels", gives every level's image error). The
// scalar ISA's `newton` is 1/std::sqrt (its `estimate` is SSE's rsqrtss, baseline
// x86-64). Flat and Gouraud normals are made unit with IEEE sqrt and divide at every level
// (once per triangle or corner), and a directional light's 1/|L| is computed once per
// light in float.
//
// ShadingRate::coarse (kQualityCoarse: fastest's arithmetic) lights Phong and curved pixels
// at a grid of samples only, every 4th column and row of each tile and the tile's last
// column and row (1/14 of a full tile's pixels), and gives a pixel between them the
// bilinear blend of its two or four samples where they lie on the pixel's own instance
// and their lights are within 8/255 of each other; any other pixel (an instance's outline,
// a sample without a winner, a steep highlight) is lit on its own. Its error is an
// image's, not a function's: no bound holds on one pixel (a feature narrower than four
// pixels can lie between two samples that agree), so it is stated as measured, against
// the standard level's image over the interior (docs/performance.md, "The coarse level"):
// 0.07 to 0.14 levels RMSE on the built-in scenes (fastest alone: 0.04 to 0.12), largest
// 26 levels, under 0.004% of pixels off by more than 8; tests/test_coarse_shading.cpp
// checks the rules pixel by pixel.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace facet {

// x^s for the specular term.
enum class SpecularPow : std::uint8_t {
  exact,       // std::pow per lane (glibc powf: within 1 ulp)
  polynomial,  // exp2(s log2 x): atanh series to t^7 with a divide, degree-7 exp2 (default)
  fast,        // the same with t^5, a reciprocal estimate instead of the divide, degree-4 exp2
};

// 1/sqrt(a) for 1/|V|, 1/|L| (point lights) and Phong's per-pixel normal.
enum class InvSqrt : std::uint8_t {
  exact,     // IEEE sqrt, then divide
  newton,    // hardware estimate and one Newton step (default; scalar ISA: exact)
  estimate,  // the hardware estimate alone (12 bits; AVX-512: 14 bits)
};

// 1/iz, Phong's z recovered from the interpolated 1/z (P = (x', y', 1) z, docs/design.md
// section 1). Pass 2 of Phong pixels only: Gouraud's I/iz, flat and per-corner lighting
// keep the divide.
enum class Recip : std::uint8_t {
  exact,     // IEEE divide (default)
  estimate,  // the hardware reciprocal estimate alone (12 bits; AVX-512: 14 bits); only
             // kQualityFastest and kQualityCoarse have kernels with it (docs/design.md
             // section 2)
};

// Where Phong's illumination is evaluated (pass 2 of Phong and curved pixels).
enum class ShadingRate : std::uint8_t {
  per_pixel,  // at every pixel (default)
  coarse,     // at every fourth pixel of every fourth row (and each tile's last), the
              // blend of those samples between them where the image is smooth
              // (docs/design.md section 2); only kQualityCoarse has kernels with it
};

struct ShadingQuality {
  SpecularPow pow = SpecularPow::polynomial;
  InvSqrt inv_sqrt = InvSqrt::newton;
  Recip recip = Recip::exact;
  ShadingRate rate = ShadingRate::per_pixel;
  friend constexpr bool operator==(const ShadingQuality&, const ShadingQuality&) = default;
};

inline constexpr int kSpecularPowMethods = 3;
inline constexpr int kInvSqrtMethods = 3;
inline constexpr int kRecipMethods = 2;

// The named levels. `standard` is the default, bit for bit the arithmetic of
// tests/golden/fast_path.txt. `coarse` is the fastest: fastest's arithmetic at the coarse
// rate.
inline constexpr ShadingQuality kQualityExact{SpecularPow::exact, InvSqrt::exact};
inline constexpr ShadingQuality kQualityStandard{SpecularPow::polynomial, InvSqrt::newton};
inline constexpr ShadingQuality kQualityFast{SpecularPow::fast, InvSqrt::newton};
inline constexpr ShadingQuality kQualityFastest{SpecularPow::fast, InvSqrt::estimate, Recip::estimate};
inline constexpr ShadingQuality kQualityCoarse{SpecularPow::fast, InvSqrt::estimate, Recip::estimate,
                                               ShadingRate::coarse};

const char* to_string(SpecularPow p);  // "exact", "polynomial", "fast"
const char* to_string(InvSqrt r);      // "exact", "newton", "estimate"
const char* to_string(Recip r);        // "exact", "estimate"
const char* to_string(ShadingRate r);  // "per_pixel", "coarse"

// Whether the kernels are built for `q`: every (pow, inv_sqrt) pair with Recip::exact, and
// kQualityFastest. The renderer refuses any other setting (invalid_argument).
constexpr bool quality_built(const ShadingQuality& q) {
  return int(q.pow) < kSpecularPowMethods && int(q.inv_sqrt) < kInvSqrtMethods &&
         ((q.recip == Recip::exact && q.rate == ShadingRate::per_pixel) || q == kQualityFastest ||
          q == kQualityCoarse);
}

// A level's name ("exact", "standard", "fast", "fastest", "coarse"), or "POW/INVSQRT" for any other
// pair (e.g. "polynomial/estimate"; "fast/estimate" is the fastest level with the divide),
// with "/RECIP" appended when recip is not exact and "/RATE" when the rate is not per_pixel.
std::string to_string(const ShadingQuality& q);

// Inverse of to_string(ShadingQuality): a level name or "POW/INVSQRT" (recip exact);
// nullopt otherwise.
std::optional<ShadingQuality> parse_quality(std::string_view name);

}  // namespace facet
