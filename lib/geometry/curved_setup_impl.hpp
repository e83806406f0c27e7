// Curved frames' set-up in SIMD (see curved_setup.hpp): geometry/curved_lanes.hpp over
// xsimd's double batches of one architecture. Include only after defining FACET_ISA.
#pragma once

#include "geometry/curved_lanes.hpp"
#include "geometry/curved_setup.hpp"
#include "simd/isa_namespace.hpp"
#include "simd/ops.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

// ScalarLanes' operations on a batch of doubles (xsimd's are IEEE-exact, like std's).
template <class Arch>
struct XsimdDoubleLanes {
  using D = xsimd::batch<double, Arch>;
  using M = typename D::batch_bool_type;
  static D sqrt(D x) { return xsimd::sqrt(x); }
  static D abs(D x) { return xsimd::abs(x); }
  static D floor(D x) { return xsimd::floor(x); }
  static D ceil(D x) { return xsimd::ceil(x); }
  static D select(M m, D a, D b) { return xsimd::select(m, a, b); }
  static D load(const double* x) { return D::load_aligned(x); }
  static void store(D v, double* x) { v.store_aligned(x); }
};

template <class Arch>
struct CurvedSetupImpl {
  static constexpr int kLanes = int(xsimd::batch<double, Arch>::size);
  static_assert(CurvedGroup::kWidestLanes % kLanes == 0 && CurvedGroup::kSize % CurvedGroup::kWidestLanes == 0);

  static void run(CurvedGroup& group, int count, int width, int height) {
    for (int i = 0; i < count; i += kLanes) CurvedLanes<XsimdDoubleLanes<Arch>>::compute(group, i, width, height);
  }
};

}  // namespace FACET_ISA
}  // namespace facet::pipeline
