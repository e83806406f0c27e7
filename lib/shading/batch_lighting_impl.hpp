// The batch lighting loop, written once over a lane layout (see batch_lighting.hpp).
#pragma once

#include "facet/quality.hpp"
#include "facet/scene.hpp"
#include "shading/batch_lighting.hpp"
#include "shading/illuminate.hpp"
#include "shading/light_key.hpp"
#include "simd/isa_namespace.hpp"
#include "simd/ops.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

// Q: the shading quality (facet/quality.hpp) of illuminate(); the normals are made unit
// with IEEE sqrt and divide at every quality. K: the frame's light key (shading/light_key.hpp).
template <class Ops, ShadingQuality Q, simd::LightKey K = simd::kGeneralLightKey>
struct BatchLightingImpl {
  static void run(const simd::LightSet& lights, float specular, float cut, LightBatch& b) {
    using F = typename Ops::F;
    constexpr int L = Ops::lanes;
    static_assert(LightBatch::kMax % L == 0);
    // Unused lanes get a harmless point and normal (results discarded).
    for (int i = b.count; i < (b.count + L - 1) / L * L; ++i) {
      b.p[0][i] = b.p[1][i] = 0.0f;
      b.p[2][i] = 1.0f;
      b.n[0][i] = b.n[1][i] = 0.0f;
      b.n[2][i] = -1.0f;
    }
    for (int i = 0; i < b.count; i += L) {
      const F p[3] = {Ops::load(b.p[0] + i), Ops::load(b.p[1] + i), Ops::load(b.p[2] + i)};
      F n[3] = {Ops::load(b.n[0] + i), Ops::load(b.n[1] + i), Ops::load(b.n[2] + i)};
      // Normalized with IEEE sqrt and divide (per triangle or corner, not per pixel: no
      // estimate needed); a zero normal stays zero.
      const F len = Ops::sqrt(simd::dot3<Ops>(n, n));
      const F inv = Ops::select(len > F(0.0f), F(1.0f) / len, F(0.0f));
      for (auto& c : n) c = c * inv;
      const F intensity = simd::illuminate<Ops, Q, K>(lights, p, n, F(specular), F(cut), specular != kMatte);
      Ops::store(b.out + i, intensity);
    }
  }
};

}  // namespace FACET_ISA
}  // namespace facet::pipeline
