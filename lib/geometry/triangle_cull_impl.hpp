// The SIMD triangle cull, written once over an xsimd architecture (see triangle_cull.hpp).
// Exactly snapped_visible's decision, in int32 lanes:
//   - facing: area = a d - b c with a = X1 - X0, d = Y2 - Y0, b = X2 - X0, c = Y1 - Y0.
//     Snapped coordinates lie in [-2^22, 2^22), so |a|..|d| < 2^23 and the products reach
//     2^46: too wide for int32 lanes, so each factor is split as v = 2^12 vh + vl with
//     vl = v & 4095 in [0, 4096) and vh = v >> 12 in [-2^11, 2^11), and
//       area = 2^24 H + 2^12 M + L,  H = ah dh - bh ch,
//       M = ah dl + al dh - bh cl - bl ch,  L = al dl - bl cl,
//     every term below 2^25 in magnitude. Carrying L and then M down to [0, 4096)
//     (arithmetic shifts are floor divisions) leaves area > 0 <=> H > 0 or (H == 0 and
//     M or L nonzero): exact, no rounding anywhere.
//   - pixel centers: the same ceil/floor of (min - 128) / 256 and (max - 128) / 256 as
//     snapped_visible, clamped to the view, all within int32.
//   - small boxes: the same centers tested against the edges (covers_a_center), exact in
//     int32 because small boxes bound every term.
// The dropped triangles are counted by cause, as snapped_cull_cause names them (facing;
// then no pixel center in the view: between centers when the unscissored box holds none,
// else off screen; then small and covering none): one popcount per cause and vector.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "geometry/geometry_stage.hpp"
#include "geometry/triangle_cull.hpp"
#include "simd/isa_namespace.hpp"
#include "simd/ops.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

template <class Arch>
struct TriangleCullImpl {
  using Ops = simd::XsimdOps<Arch>;
  using I = typename Ops::I;
  using M = typename I::batch_bool_type;
  static constexpr int L = Ops::lanes;

  static unsigned lane_bits(M m) { return Ops::lane_bits(m); }
  static std::uint32_t compact(std::uint32_t* out, I index, M m) { return Ops::compact(out, index, m); }

  // a d - b c > 0, exactly, for |a|, |b|, |c|, |d| < 2^23; `zero`: a d - b c == 0.
  static M area_positive(I a, I d, I b, I c, M& zero) {
    const I low(4095);
    const I ah = a >> 12, dh = d >> 12, bh = b >> 12, ch = c >> 12;
    const I al = a & low, dl = d & low, bl = b & low, cl = c & low;
    I hi = ah * dh - bh * ch;
    I mid = ah * dl + al * dh - bh * cl - bl * ch;
    I lo = al * dl - bl * cl;
    mid = mid + (lo >> 12);
    lo = lo & low;
    hi = hi + (mid >> 12);
    mid = mid & low;
    zero = (hi == I(0)) & ((mid | lo) == I(0));
    return (hi > I(0)) | ((hi == I(0)) & ((mid | lo) != I(0)));
  }

  // covers_a_center (geometry/triangle_setup.hpp) over the box's first kSmallBoxCenters^2 pixel
  // centers. In lanes that are small boxes every term is below 2^21 in magnitude (|a|, |b|
  // and each center's offset from a corner are below kSmallBoxExtent = 2^10), so int32 is
  // exact; other lanes compute wrapped garbage that the caller discards.
  static M covers_a_center(const I X[3], const I Y[3], I px0, I py0, I px1, I py1) {
    static constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};
    const I half(kSubpixelScale / 2);
    const I x0 = (px0 << kSubpixelBits) + half, y0 = (py0 << kSubpixelBits) + half;
    I e0[3], step_x[3], step_y[3];
    for (int k = 0; k < 3; ++k) {
      const int i = kFrom[k], j = kTo[k];
      const I a = Y[i] - Y[j], b = X[j] - X[i];
      const I bias = xsimd::select((a > I(0)) | ((a == I(0)) & (b > I(0))), I(0), I(1));
      e0[k] = a * (x0 - X[i]) + b * (y0 - Y[i]) - bias;
      step_x[k] = a << kSubpixelBits;
      step_y[k] = b << kSubpixelBits;
    }
    const I last_dx = px1 - px0, last_dy = py1 - py0;
    M any(false);
    for (int dy = 0; dy < kSmallBoxCenters; ++dy) {
      I e[3] = {e0[0], e0[1], e0[2]};
      const M row = I(dy) <= last_dy;
      for (int dx = 0; dx < kSmallBoxCenters; ++dx) {
        any = any | (row & (I(dx) <= last_dx) & ((e[0] | e[1] | e[2]) >= I(0)));
        for (int k = 0; k < 3; ++k) e[k] = e[k] + step_x[k];
      }
      for (int k = 0; k < 3; ++k) e0[k] = e0[k] + step_y[k];
    }
    return any;
  }

  // Corner coordinates of up to kStage triangles in structure-of-arrays form, filled by
  // plain loads: on the CPUs measured, gathering them lane by lane (vpgatherdd) cost
  // more than the whole cull of a triangle without them.
  static constexpr std::uint32_t kStage = 256;
  static_assert(kStage % L == 0);

  static std::uint32_t run(const Triangle* tris, std::uint32_t begin, std::uint32_t end, const CameraVertex* slots,
                           int width, int height, bool drop_small, std::uint32_t* keep, CullCounts& culled) {
    constexpr std::uint32_t kMask = VertexCache::kSlots - 1;
    const I lane = Ops::lane_index();
    const I not_projected(CameraVertex::kNotProjected);
    const I zero(0), last_x(width - 1), last_y(height - 1);
    alignas(64) std::int32_t sx[3][kStage], sy[3][kStage];
    std::uint32_t kept = 0;
    std::uint32_t back = 0, zero_area = 0, off = 0, between = 0;
    for (std::uint32_t stage = begin; stage < end; stage += kStage) {
      const std::uint32_t n = std::min(kStage, end - stage);
      for (std::uint32_t i = 0; i < n; ++i) {
        const Triangle& tri = tris[stage + i];
        for (int k = 0; k < 3; ++k) {
          const CameraVertex& v = slots[tri.position[k] & kMask];
          sx[k][i] = v.X;
          sy[k][i] = v.Y;
        }
      }
      for (std::uint32_t i = n; i % L != 0; ++i)  // the last vector's lanes past n
        for (int k = 0; k < 3; ++k) sx[k][i] = sy[k][i] = 0;
      for (std::uint32_t i = 0; i < n; i += L) {
        const I index = I(std::int32_t(stage + i)) + lane;
        const M valid = index < I(std::int32_t(end));
        I X[3], Y[3];
        for (int k = 0; k < 3; ++k) {
          X[k] = I::load_aligned(sx[k] + i);  // lanes past n: zeros, dropped by `valid`
          Y[k] = I::load_aligned(sy[k] + i);
        }
        const M unprojected = (X[0] == not_projected) | (X[1] == not_projected) | (X[2] == not_projected);
        // Wrapping differences in unprojected lanes are discarded: those lanes are kept.
        M flat;
        const M front = area_positive(X[1] - X[0], Y[2] - Y[0], X[2] - X[0], Y[1] - Y[0], flat);
        const I min_x = xsimd::min(X[0], xsimd::min(X[1], X[2])), max_x = xsimd::max(X[0], xsimd::max(X[1], X[2]));
        const I min_y = xsimd::min(Y[0], xsimd::min(Y[1], Y[2])), max_y = xsimd::max(Y[0], xsimd::max(Y[1], Y[2]));
        const I rx0 = (min_x + I(127)) >> kSubpixelBits, rx1 = (max_x - I(128)) >> kSubpixelBits;
        const I ry0 = (min_y + I(127)) >> kSubpixelBits, ry1 = (max_y - I(128)) >> kSubpixelBits;
        const I px0 = xsimd::max(zero, rx0), px1 = xsimd::min(last_x, rx1);
        const I py0 = xsimd::max(zero, ry0), py1 = xsimd::min(last_y, ry1);
        const M no_center = (rx0 > rx1) | (ry0 > ry1);  // between centers, wherever the box lies
        const M in_view = (px0 <= px1) & (py0 <= py1);
        M covers = in_view;
        const M small = ((px1 - px0) < I(kSmallBoxCenters)) & ((py1 - py0) < I(kSmallBoxCenters)) &
                        ((max_x - min_x) < I(std::int32_t(kSmallBoxExtent))) &
                        ((max_y - min_y) < I(std::int32_t(kSmallBoxExtent)));
        if (drop_small && xsimd::any(small & covers & front & ~unprojected))
          covers = covers & (~small | covers_a_center(X, Y, px0, py0, px1, py1));
        const M counted = valid & ~unprojected;
        back += std::uint32_t(__builtin_popcount(lane_bits(counted & ~front & ~flat)));
        zero_area += std::uint32_t(__builtin_popcount(lane_bits(counted & flat)));
        off += std::uint32_t(__builtin_popcount(lane_bits(counted & front & ~in_view & ~no_center)));
        between += std::uint32_t(
            __builtin_popcount(lane_bits(counted & front & ((~in_view & no_center) | (in_view & ~covers)))));
        kept += compact(keep + kept, index, valid & (unprojected | (front & covers)));
      }
    }
    culled.back_face += back, culled.zero_area += zero_area, culled.off_screen += off;
    culled.between_centers += between;
    return kept;
  }
};

}  // namespace FACET_ISA
}  // namespace facet::pipeline
