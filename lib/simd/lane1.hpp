// A one-lane "batch" with the operations the kernels use (tile kernel, batch lighting), so
// the same kernel source as the SIMD builds with one lane (the SIMD vs scalar ratio
// then measures vectorization alone). Integer arithmetic wraps like SIMD lanes do.
#pragma once

#include "simd/isa_namespace.hpp"

#include <cmath>
#include <cstdint>

namespace facet::simd {
inline namespace FACET_ISA {

struct Lane1Bool {
  bool v;
  Lane1Bool() = default;
  // As xsimd's batch_bool(bool); clang 14 lacks C++20's parenthesized aggregate init.
  Lane1Bool(bool x) : v(x) {}
};
inline Lane1Bool operator&(Lane1Bool a, Lane1Bool b) { return {a.v && b.v}; }
inline Lane1Bool operator|(Lane1Bool a, Lane1Bool b) { return {a.v || b.v}; }
inline Lane1Bool operator^(Lane1Bool a, Lane1Bool b) { return {a.v != b.v}; }
inline Lane1Bool operator~(Lane1Bool a) { return {!a.v}; }

struct Lane1Float {
  static constexpr std::size_t size = 1;
  float v;
  Lane1Float() = default;
  Lane1Float(float x) : v(x) {}
};
inline Lane1Float operator+(Lane1Float a, Lane1Float b) { return a.v + b.v; }
inline Lane1Float operator-(Lane1Float a, Lane1Float b) { return a.v - b.v; }
inline Lane1Float operator*(Lane1Float a, Lane1Float b) { return a.v * b.v; }
inline Lane1Float operator/(Lane1Float a, Lane1Float b) { return a.v / b.v; }
inline Lane1Bool operator>(Lane1Float a, Lane1Float b) { return {a.v > b.v}; }
inline Lane1Bool operator>=(Lane1Float a, Lane1Float b) { return {a.v >= b.v}; }
inline Lane1Bool operator==(Lane1Float a, Lane1Float b) { return {a.v == b.v}; }
inline Lane1Bool operator!=(Lane1Float a, Lane1Float b) { return {a.v != b.v}; }

struct Lane1Int {
  static constexpr std::size_t size = 1;
  std::int32_t v;
  Lane1Int() = default;
  Lane1Int(std::int32_t x) : v(x) {}
};
inline std::int32_t wrap(std::uint32_t x) { return static_cast<std::int32_t>(x); }
inline Lane1Int operator+(Lane1Int a, Lane1Int b) { return wrap(std::uint32_t(a.v) + std::uint32_t(b.v)); }
inline Lane1Int operator-(Lane1Int a, Lane1Int b) { return wrap(std::uint32_t(a.v) - std::uint32_t(b.v)); }
inline Lane1Int operator*(Lane1Int a, Lane1Int b) { return wrap(std::uint32_t(a.v) * std::uint32_t(b.v)); }
inline Lane1Int operator&(Lane1Int a, Lane1Int b) { return a.v & b.v; }
inline Lane1Int operator|(Lane1Int a, Lane1Int b) { return a.v | b.v; }
inline Lane1Int operator<<(Lane1Int a, int s) { return wrap(std::uint32_t(a.v) << s); }
inline Lane1Int operator>>(Lane1Int a, int s) { return a.v >> s; }  // arithmetic, as srai
inline Lane1Bool operator>=(Lane1Int a, Lane1Int b) { return {a.v >= b.v}; }
inline Lane1Bool operator>(Lane1Int a, Lane1Int b) { return {a.v > b.v}; }
inline Lane1Bool operator!=(Lane1Int a, Lane1Int b) { return {a.v != b.v}; }
inline Lane1Bool operator==(Lane1Int a, Lane1Int b) { return {a.v == b.v}; }

}  // namespace FACET_ISA
}  // namespace facet::simd
