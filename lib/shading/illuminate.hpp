// The book's illumination equation (docs/design.md section 2) in float lanes, written once for
// every lane layout. The geometry stage runs it with one lane for flat (per triangle) and
// Gouraud (per distinct corner); the tile kernel runs it per pixel for Phong.
#pragma once

#include <cmath>
#include <cstdint>

#include "facet/quality.hpp"
#include "shading/light_key.hpp"
#include "shading/light_set.hpp"
#include "simd/fast_math.hpp"
#include "simd/isa_namespace.hpp"
#include "simd/ops.hpp"

namespace facet::simd {
inline namespace FACET_ISA {

// I at point p with unit normal n, viewer vector v = -p, specular exponent s.
// `specular_batch` false skips the specular math for a whole batch (all lanes matte).
// `cut` = specular_cut(s): where cos(R, V) <= cut, (cos)^s < 2^-24 and the term is taken
// as 0 (an error below 1e-5 of a level), so batches far from every highlight skip the
// power entirely; matte materials have cut = 2 and are never lit.
// With v = -p and unit N: <R, V> = 2 <N, L> <N, V> - <L, V> = <L, P> - 2 <N, L> <N, P>
// (one fnma, no negations), |R| = |L|.
// Q picks the approximations (include/facet/quality.hpp); kQualityStandard is the default.
// K is the frame's light key (shading/light_key.hpp): a count it fixes at 0 or 1 replaces
// the loop over that light type (p is not read when it fixes no point light and no
// specular term), and K.specular false drops the specular math at compile time. The
// arithmetic, and its order, is the general kernel's: the same bits for every key that
// describes `lights`.
template <class Ops, ShadingQuality Q, LightKey K = kGeneralLightKey>
[[gnu::always_inline]] inline typename Ops::F illuminate(const LightSet& lights, const typename Ops::F p[3],
                                                         const typename Ops::F n[3], typename Ops::F s,
                                                         typename Ops::F cut, bool specular_batch) {
  using F = typename Ops::F;
  const bool specular = K.specular && specular_batch;
  F intensity(lights.ambient);
  F inv_v(1.0f), n_dot_p(0.0f);
  if (specular) {
    inv_v = inv_sqrt<Ops, Q.inv_sqrt>(dot3<Ops>(p, p));
    n_dot_p = dot3<Ops>(n, p);
  }
  auto add_light = [&](const F l[3], F inv_l, float light_intensity) {
    const F n_dot_l = dot3<Ops>(n, l);
    const F li(light_intensity);
    intensity = intensity + Ops::select(n_dot_l > F(0.0f), li * n_dot_l * inv_l, F(0.0f));
    if (specular) {
      const F r_dot_v = Ops::fnma(n_dot_l + n_dot_l, n_dot_p, dot3<Ops>(l, p));
      const F cos_rv_raw = r_dot_v * inv_l * inv_v;
      const auto lit = (r_dot_v > F(0.0f)) & (cos_rv_raw > cut);
      if (Ops::any(lit)) {
        const F cos_rv = Ops::select(lit, cos_rv_raw, F(1.0f));
        intensity = intensity + Ops::select(lit, li * specular_pow<Ops, Q.pow>(cos_rv, s), F(0.0f));
      }
    }
  };
  const int points = K.points == kAnyLights ? lights.points : K.points;
  const int directionals = K.directionals == kAnyLights ? lights.directionals : K.directionals;
  for (int i = 0; i < points; ++i) {
    const F l[3] = {F(lights.point_pos[i][0]) - p[0], F(lights.point_pos[i][1]) - p[1],
                    F(lights.point_pos[i][2]) - p[2]};
    add_light(l, inv_sqrt<Ops, Q.inv_sqrt>(dot3<Ops>(l, l)), lights.point_intensity[i]);
  }
  for (int i = 0; i < directionals; ++i) {
    const float* d = lights.dir_vec[i];
    const F l[3] = {F(d[0]), F(d[1]), F(d[2])};
    const float len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    add_light(l, F(len2 > 0 ? 1.0f / std::sqrt(len2) : 0.0f), lights.dir_intensity[i]);
  }
  return intensity;
}

}  // namespace FACET_ISA
}  // namespace facet::simd
