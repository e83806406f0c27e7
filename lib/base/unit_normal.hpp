// Corner normals made unit, one definition for every place that needs the fast path's bits:
// the geometry stage (per frame, for a plain Scene) and the prepared scene (once per scene).
#pragma once

#include <algorithm>
#include <cmath>

namespace facet::pipeline {

// Corner normals are made unit before use (docs/design.md section 2), as the references
// make theirs, so that the flat mean and Phong's interpolation weight every corner equally
// whatever length the model stored. Done on the model normal, before the instance's
// rotation (which keeps lengths, section 11), so that a tiny normal cannot underflow to
// zero in the transform. A normal whose squared length is within 2^-20 of 1 is kept as it
// is: its length is then within 2^-21 of 1, a weight error far below float interpolation
// error, and the unit normals of the generators and the OBJ loader keep their bits.
// Otherwise it is divided by its largest |component| m first, so that the squared length
// is in [1, 3]: no overflow for components near FLT_MAX, no underflow for denormal
// normals (validation refuses only exact zeros); then by that length. Branch-free and
// written once, so a vectorized loop over it and a scalar call give the same bits
// (division and sqrt are correctly rounded in every lane, and contraction is off:
// docs/design.md section 10).
[[gnu::always_inline]] inline void make_unit(float& x, float& y, float& z) {
  const float len2 = x * x + y * y + z * z;
  const float m = std::max(std::fabs(x), std::max(std::fabs(y), std::fabs(z)));
  const float a = x / m, b = y / m, c = z / m;
  const float inv = 1.0f / std::sqrt(a * a + b * b + c * c);
  const bool unit = std::fabs(len2 - 1.0f) <= 0x1p-20f;
  x = unit ? x : a * inv;
  y = unit ? y : b * inv;
  z = unit ? z : c * inv;
}

}  // namespace facet::pipeline
