// Image error metrics of docs/design.md section 5.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "compare/interior_mask.hpp"
#include "facet/compare.hpp"

namespace facet {
namespace {

bool usable(const ImageView& v) {
  return v.pixels && v.width > 0 && v.height > 0 && v.pitch_bytes >= 4 * std::ptrdiff_t(v.width) &&
         (!v.ids || v.id_pitch >= v.width);
}

}  // namespace

ImageMetrics compare_images(const ImageView& a, const ImageView& b, int interior_k, std::uint32_t object) {
  ImageMetrics m;
  if (!usable(a) || !usable(b) || a.width != b.width || a.height != b.height) return m;
  std::vector<std::uint8_t> excluded;
  if (interior_k > 0) excluded = compare_detail::near_boundary_mask(a, interior_k);

  double sum_squared = 0;
  std::uint64_t over_1 = 0, over_8 = 0;
  std::uint64_t histogram[256] = {};  // compared pixels by their largest channel error
  for (int y = 0; y < a.height; ++y) {
    const std::uint8_t* pa = a.pixels + std::ptrdiff_t(y) * a.pitch_bytes;
    const std::uint8_t* pb = b.pixels + std::ptrdiff_t(y) * b.pitch_bytes;
    for (int x = 0; x < a.width; ++x, pa += 4, pb += 4) {
      const std::uint32_t label_a = compare_detail::object_label(a, x, y);
      const std::uint32_t label_b = compare_detail::object_label(b, x, y);
      const bool in_a = object ? label_a == object : label_a != 0;
      const bool in_b = object ? label_b == object : label_b != 0;
      m.covered_a += in_a;
      m.covered_b += in_b;
      m.coverage_mismatch += in_a != in_b;
      if (!in_a || !in_b) continue;
      if (!excluded.empty() && excluded[std::size_t(y) * std::size_t(a.width) + std::size_t(x)]) continue;
      ++m.pixels_compared;
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int(pa[c]) - int(pb[c]));
        sum_squared += double(d) * d;
        worst = std::max(worst, d);
      }
      m.max_abs_error = std::max(m.max_abs_error, worst);
      over_1 += worst > 1;
      over_8 += worst > 8;
      ++histogram[worst];
    }
  }
  if (m.pixels_compared == 0) return m;  // nothing in common: rmse 0, psnr 0 (no figure)
  const double n = double(m.pixels_compared);
  m.rmse = std::sqrt(sum_squared / (3.0 * n));
  m.psnr_db = m.rmse == 0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(255.0 / m.rmse);
  m.share_over_1 = double(over_1) / n;
  m.share_over_8 = double(over_8) / n;
  // Nearest rank: the smallest error e with at least ceil(0.99 n) compared pixels at or below it.
  const std::uint64_t rank = (99 * m.pixels_compared + 99) / 100;
  std::uint64_t at_or_below = 0;
  for (int e = 0; e < 256; ++e)
    if ((at_or_below += histogram[e]) >= rank) {
      m.p99_abs_error = e;
      break;
    }
  return m;
}

}  // namespace facet
