#include "shading/light_set.hpp"

#include <cmath>

namespace facet::simd {

float specular_cut(float s) { return s == -1.0f || !(s > 0) ? 2.0f : std::exp2(-24.0f / s); }

}  // namespace facet::simd
