// The lights of a frame in camera space, as the fast path's shading reads them (baseline
// code: no ISA-specific inline functions here, see simd/isa_namespace.hpp).
#pragma once

namespace facet::simd {

// Lights in camera space, split by type so loops carry no per-light branch.
struct LightSet {
  static constexpr int kMax = 16;
  float ambient = 0;
  int points = 0, directionals = 0;
  float point_pos[kMax][3];
  float point_intensity[kMax];
  float dir_vec[kMax][3];
  float dir_intensity[kMax];
  int overflow = 0;  // lights beyond kMax (reported, not drawn)
};

// The cosine below which x^s < 2^-24: 2^(-24 / s); 0 for s = 0 (lit wherever cos > 0);
// 2 (never reached) for matte (-1). Per
// material, once per instance: illuminate() drops the specular term below it.
float specular_cut(float s);

}  // namespace facet::simd
