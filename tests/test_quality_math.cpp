// The error bounds of include/facet/quality.hpp, measured over the whole input range the
// kernels meet, for every setting and every ISA this CPU has, through the kernel table's
// probes (the approximations exactly as the kernels compile them), against double
// precision (as llvmpipe's arithmetic tests state bits of precision per function):
//   x^s: s = 0 and s log-spaced from 1e-3 up to where the specular cut 2^(-24/s) rounds to
//        1 (about 4e8; the scene format allows any s >= 0, and above it nothing is lit),
//        x in (cut, 1]: spaced evenly, log-spaced, and the 512 floats below 1;
//   1/sqrt(a): every float in [1, 4) (both exponent parities, every mantissa) and a
//        stride over all positive normal floats;
//   1/x (Recip, Phong's z from 1/z): every float in [1, 2) and a stride over [2^-125, 2^125].
// The printed figures are what the header's table states; the bounds asserted here are
// the header's.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "support/build_flavor.hpp"
#include "facet/isa.hpp"
#include "facet/quality.hpp"
#include "facet/renderer.hpp"
#include "kernels/kernels.hpp"
#include "shading/light_set.hpp"

using namespace facet;
using namespace facet::pipeline;

namespace {

using facet::test::kSanitized;  // support/build_flavor.hpp

constexpr Isa kIsas[] = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::neon};
constexpr SpecularPow kPows[] = {SpecularPow::exact, SpecularPow::polynomial, SpecularPow::fast};
constexpr InvSqrt kInvSqrts[] = {InvSqrt::exact, InvSqrt::newton, InvSqrt::estimate};

// include/facet/quality.hpp's table: absolute error of x^s, and relative error where
// x^s >= 2^-8.
double pow_abs_bound(SpecularPow m, Isa isa) {
  switch (m) {
    case SpecularPow::exact: return 6e-8;
    case SpecularPow::polynomial: return 1.5e-7;
    default: return isa == Isa::avx512 ? 5e-5 : 2e-4;
  }
}
double pow_rel_bound(SpecularPow m, Isa isa) {
  switch (m) {
    case SpecularPow::exact: return 1.2e-7;
    case SpecularPow::polynomial: return 1.5e-6;
    default: return isa == Isa::avx512 ? 4e-4 : 2.4e-3;
  }
}
// Relative error of 1/sqrt. The bare estimates' bounds are the instructions' specified
// ones (2^-14; 1.5 x 2^-12), which this CPU's may undercut.
double inv_sqrt_bound(InvSqrt m, Isa isa) {
  switch (m) {
    case InvSqrt::exact: return 1e-7;
    case InvSqrt::newton: return isa == Isa::avx512 ? 1.5e-7 : isa == Isa::scalar ? 1e-7 : 2.5e-7;
    default: return isa == Isa::avx512 ? 0x1p-14 : 1.5 * 0x1p-12;
  }
}

struct PowInputs {
  std::vector<float> x, s;
  std::vector<double> ref;
};

void add_point(PowInputs& in, float x, float s) {
  in.x.push_back(x);
  in.s.push_back(s);
  in.ref.push_back(std::pow(double(x), double(s)));
}

PowInputs pow_inputs() {
  PowInputs in;
  std::vector<float> exponents = {0.0f, 0.5f, 1.0f, 2.0f, 10.0f, 50.0f, 500.0f, 1000.0f};
  for (int k = 0;; ++k) {
    const float s = float(1e-3 * std::pow(10.0, k / 8.0));
    if (simd::specular_cut(s) >= 1.0f) break;
    exponents.push_back(s);
  }
  const int even = kSanitized ? 256 : 8192, logs = kSanitized ? 128 : 2048, below_one = kSanitized ? 64 : 512;
  for (float s : exponents) {
    const float cut = simd::specular_cut(s);
    const double lo = std::max(double(cut), 0x1p-126);
    for (int i = 1; i <= even; ++i) {
      const float x = float(double(cut) + (1.0 - double(cut)) * i / even);
      if (x > cut && x > 0) add_point(in, x, s);
    }
    for (int i = 1; i <= logs; ++i) {
      const float x = float(std::exp(std::log(lo) * (1.0 - double(i) / logs)));
      if (x > cut && x > 0) add_point(in, x, s);
    }
    float x = 1.0f;
    for (int i = 0; i < below_one && x > cut; ++i, x = std::nextafter(x, 0.0f)) add_point(in, x, s);
  }
  while (in.x.size() % 16) add_point(in, 1.0f, 1.0f);
  return in;
}

// Relative error of 1/x: the divide is correctly rounded (2^-24); the estimate's bound is
// the instruction's specified one (vrcp14ps 2^-14; rcpps 1.5 x 2^-12).
double recip_bound(Recip m, Isa isa) {
  if (m == Recip::exact) return 0x1p-24;
  return isa == Isa::avx512 ? 0x1p-14 : 1.5 * 0x1p-12;
}

std::vector<float> recip_inputs() {
  std::vector<float> a;
  const std::uint32_t step = kSanitized ? 61 : 1;
  for (std::uint32_t bits = 0x3f800000u; bits < 0x40000000u; bits += step) {  // [1, 2): every mantissa
    float v;
    std::memcpy(&v, &bits, 4);
    a.push_back(v);
  }
  // [2^-125, 2^125]: beyond, rcpps's result leaves the normal range (1/z of a depth buffer
  // never gets there: z is at least the near plane's and at most far's).
  for (std::uint32_t bits = 0x01000000u; bits <= 0x7e000000u; bits += 65537u) {
    float v;
    std::memcpy(&v, &bits, 4);
    a.push_back(v);
  }
  while (a.size() % 16) a.push_back(1.0f);
  return a;
}

std::vector<float> inv_sqrt_inputs() {
  std::vector<float> a;
  std::uint32_t step = kSanitized ? 61 : 1;
  for (std::uint32_t bits = 0x3f800000u; bits < 0x40800000u; bits += step) {  // [1, 4)
    float v;
    std::memcpy(&v, &bits, 4);
    a.push_back(v);
  }
  for (std::uint32_t bits = 0x00800000u; bits < 0x7f800000u; bits += 65537u) {  // all normal floats
    float v;
    std::memcpy(&v, &bits, 4);
    a.push_back(v);
  }
  while (a.size() % 16) a.push_back(1.0f);
  return a;
}

}  // namespace

TEST_CASE("x^s at every SpecularPow setting is within the bound the header states, every ISA") {
  const PowInputs in = pow_inputs();
  MESSAGE(in.x.size(), " (x, s) points");
  std::vector<float> out(in.x.size());
  for (Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    for (SpecularPow m : kPows) {
      const ShadingQuality q{m, InvSqrt::newton};
      kernels_for(isa).at(q).pow(in.x.data(), in.s.data(), out.data(), int(in.x.size()));
      double max_abs = 0, max_rel = 0;
      std::size_t worst = 0;
      bool s0_exact = true;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const double err = std::fabs(double(out[i]) - in.ref[i]);
        if (!(err <= max_abs)) max_abs = err, worst = i;
        if (in.ref[i] >= 0x1p-8) max_rel = std::max(max_rel, err / in.ref[i]);
        if (in.s[i] == 0.0f && out[i] != 1.0f) s0_exact = false;
      }
      MESSAGE(std::string(to_string(isa)), " pow ", std::string(to_string(m)), ": max |error| ", max_abs, " (",
              max_abs * 255, " levels; at x = ", in.x[worst], ", s = ", in.s[worst], "), max relative ", max_rel);
      INFO(std::string(to_string(isa)), " pow ", std::string(to_string(m)));
      CHECK(max_abs <= pow_abs_bound(m, isa));
      CHECK(max_rel <= pow_rel_bound(m, isa));
      CHECK_MESSAGE(s0_exact, "x^0 must be exactly 1 (docs/design.md section 2)");
    }
  }
}

TEST_CASE("1/sqrt at every InvSqrt setting is within the bound the header states, every ISA") {
  const std::vector<float> a = inv_sqrt_inputs();
  std::vector<float> out(a.size());
  for (Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    for (InvSqrt m : kInvSqrts) {
      const ShadingQuality q{SpecularPow::polynomial, m};
      kernels_for(isa).at(q).inv_sqrt(a.data(), out.data(), int(a.size()));
      double max_rel = 0;
      std::size_t worst = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double ref = 1.0 / std::sqrt(double(a[i]));
        const double rel = std::fabs(double(out[i]) - ref) / ref;
        if (!(rel <= max_rel)) max_rel = rel, worst = i;
      }
      MESSAGE(std::string(to_string(isa)), " inv_sqrt ", std::string(to_string(m)), ": max relative error ", max_rel,
              " (", max_rel * 255, " levels on a diffuse term; at a = ", a[worst], ")");
      INFO(std::string(to_string(isa)), " inv_sqrt ", std::string(to_string(m)));
      CHECK(max_rel <= inv_sqrt_bound(m, isa));
    }
  }
}

TEST_CASE("1/x at every built Recip setting is within the bound the header states, every ISA") {
  const std::vector<float> a = recip_inputs();
  std::vector<float> out(a.size());
  for (Isa isa : kIsas) {
    if (!isa_supported(isa)) continue;
    for (const ShadingQuality q : {kQualityStandard, kQualityFast, kQualityFastest}) {
      kernels_for(isa).at(q).recip(a.data(), out.data(), int(a.size()));
      double max_rel = 0;
      std::size_t worst = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double ref = 1.0 / double(a[i]);
        const double rel = std::fabs(double(out[i]) - ref) / ref;
        if (!(rel <= max_rel)) max_rel = rel, worst = i;
      }
      MESSAGE(std::string(to_string(isa)), " ", to_string(q), " recip ", std::string(to_string(q.recip)),
              ": max relative error ", max_rel, " (at x = ", a[worst], ")");
      INFO(std::string(to_string(isa)), " ", to_string(q));
      CHECK(max_rel <= recip_bound(q.recip, isa));
    }
  }
}

// The renderer refuses a setting without kernels, naming `word` in its message.
static void check_refused(const ShadingQuality& bad, const char* word) {
  RendererSettings settings;
  settings.max_width = settings.max_height = 64;
  settings.quality = bad;
  std::size_t bytes = 0;
  const Status st = Renderer::memory_required(settings, bytes);
  INFO(st.message);
  CHECK(st.code == StatusCode::invalid_argument);
  CHECK(st.message.find(word) != std::string::npos);
}

TEST_CASE("only the fastest and coarse levels have the reciprocal estimate; any other setting with it is refused") {
  CHECK(kQualityFastest.recip == Recip::estimate);
  CHECK(kQualityStandard.recip == Recip::exact);
  CHECK(quality_built(kQualityFastest));
  CHECK(!quality_built(ShadingQuality{SpecularPow::polynomial, InvSqrt::newton, Recip::estimate}));
  CHECK(!quality_built(ShadingQuality{SpecularPow::fast, InvSqrt::estimate, Recip(7)}));
  for (const ShadingQuality bad : {ShadingQuality{SpecularPow::polynomial, InvSqrt::newton, Recip::estimate},
                                   ShadingQuality{SpecularPow::fast, InvSqrt::estimate, Recip(7)}})
    check_refused(bad, "recip");
}

TEST_CASE("only the coarse level has the coarse rate; any other setting with it is refused") {
  CHECK(kQualityCoarse.rate == ShadingRate::coarse);
  // Fastest's arithmetic, at the coarse rate.
  CHECK(ShadingQuality{kQualityCoarse.pow, kQualityCoarse.inv_sqrt, kQualityCoarse.recip} == kQualityFastest);
  CHECK(quality_built(kQualityCoarse));
  for (const ShadingQuality bad : {ShadingQuality{SpecularPow::polynomial, InvSqrt::newton, Recip::exact, ShadingRate::coarse},
                                   ShadingQuality{SpecularPow::fast, InvSqrt::estimate, Recip::estimate, ShadingRate(5)}}) {
    CHECK(!quality_built(bad));
    check_refused(bad, "rate");
  }
}

TEST_CASE("quality names round-trip and bad names are refused") {
  for (SpecularPow p : kPows) {
    for (InvSqrt r : kInvSqrts) {
      const ShadingQuality q{p, r};
      const auto back = parse_quality(to_string(q));
      REQUIRE(back.has_value());
      CHECK(*back == q);
    }
  }
  CHECK(to_string(kQualityStandard) == "standard");
  CHECK(to_string(ShadingQuality{}) == "standard");
  CHECK(to_string(ShadingQuality{SpecularPow::polynomial, InvSqrt::estimate}) == "polynomial/estimate");
  CHECK(*parse_quality("fast/exact") == ShadingQuality{SpecularPow::fast, InvSqrt::exact});
  // The fastest level is the fast/estimate pair with the reciprocal estimate for z; the
  // pair's own name keeps the divide.
  CHECK(*parse_quality("fastest") == kQualityFastest);
  CHECK(*parse_quality("coarse") == kQualityCoarse);
  CHECK(to_string(kQualityCoarse) == "coarse");
  CHECK(to_string(ShadingQuality{SpecularPow::fast, InvSqrt::newton, Recip::exact, ShadingRate::coarse}) ==
        "fast/newton/coarse");
  CHECK(to_string(ShadingQuality{SpecularPow::fast, InvSqrt::estimate}) == "fast/estimate");
  CHECK(*parse_quality("fast/estimate") == ShadingQuality{SpecularPow::fast, InvSqrt::estimate, Recip::exact});
  CHECK(to_string(ShadingQuality{SpecularPow::polynomial, InvSqrt::newton, Recip::estimate}) ==
        "polynomial/newton/estimate");
  for (const char* bad : {"", "Fast", "fast/", "/newton", "fast/newton/x", "polynomial", "exact/exact/", "best"})
    CHECK_MESSAGE(!parse_quality(bad).has_value(), bad);
}
