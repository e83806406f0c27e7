#include "shading/light_set.hpp"

#include <cmath>

namespace facet::simd {

// Only -1 means matte (docs/design.md section 2). s = 0 is a real exponent: (R.V)^0 = 1
// wherever R.V > 0, so its cut is 0, the limit of 2^(-24/s) as s -> 0+.
float specular_cut(float s) {
  if (s == -1.0f || !(s >= 0)) return 2.0f;
  return s == 0 ? 0.0f : std::exp2(-24.0f / s);
}

}  // namespace facet::simd
