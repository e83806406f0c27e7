// The frame's lighting key: which light types a frame has and whether any material is
// specular, chosen once per frame (never per pixel) to pick a kernel variant built for
// exactly that case (docs/design.md, "Kernel variants keyed on the frame"). Baseline code:
// no ISA-specific inline functions here (simd/isa_namespace.hpp).
#pragma once

#include <cstdint>

#include "shading/light_set.hpp"

namespace facet::simd {

// Counts of point and directional lights as a variant knows them: exactly 0, exactly 1, or
// kAnyLights (a loop over the LightSet's runtime count).
inline constexpr std::int8_t kAnyLights = -1;

struct LightKey {
  std::int8_t points = kAnyLights;
  std::int8_t directionals = kAnyLights;
  // false: no material of the frame has a specular term (every exponent kMatte), so no
  // variant computes R, V or the power.
  bool specular = true;
  friend constexpr bool operator==(const LightKey&, const LightKey&) = default;
};

// The general kernel's key: any number of lights of both types, specular materials
// possible. Every frame can take it; the other keys are its special cases, giving the
// same bits (tests/test_frame_kernels.cpp).
inline constexpr LightKey kGeneralLightKey{};

// The keys that have a variant of their own, each with its index in a kernel table's
// array; index 0 is the general kernel. Points {0, 1, any} x directionals {0, any} x
// specular {no, yes}, with no light but ambient collapsed to one key (nothing is directed,
// so no material's specular term is ever evaluated): 11 keys.
inline constexpr int kLightKeys = 11;
inline constexpr LightKey kLightKeyTable[kLightKeys] = {
    kGeneralLightKey,
    {0, 0, false},
    {0, kAnyLights, false},
    {0, kAnyLights, true},
    {1, 0, false},
    {1, 0, true},
    {1, kAnyLights, false},
    {1, kAnyLights, true},
    {kAnyLights, 0, false},
    {kAnyLights, 0, true},
    {kAnyLights, kAnyLights, false},
};

// The key of a frame with these lights and (any_specular) at least one material whose
// exponent is not kMatte. Its index in kLightKeyTable is light_key_index().
constexpr LightKey light_key_for(const LightSet& lights, bool any_specular) {
  LightKey k;
  k.points = lights.points == 0 ? 0 : lights.points == 1 ? 1 : kAnyLights;
  k.directionals = lights.directionals == 0 ? 0 : kAnyLights;
  k.specular = any_specular && lights.points + lights.directionals > 0;
  return k;
}

// k's index in kLightKeyTable; 0 (the general kernel) for a key without a variant.
constexpr int light_key_index(const LightKey& k) {
  for (int i = 0; i < kLightKeys; ++i)
    if (kLightKeyTable[i] == k) return i;
  return 0;
}

}  // namespace facet::simd
