#include "records/triangle_store.hpp"

#include <algorithm>

namespace facet::pipeline {

namespace {

// An array of n T at `p`, which then moves past it.
template <class T>
T* carve(std::byte*& p, std::size_t n) {
  T* a = reinterpret_cast<T*>(p);
  p += n * sizeof(T);
  return a;
}

}  // namespace

TriangleStore lay_out_triangle_store(std::byte* arena, std::size_t bytes, int planes, bool curved) {
  const std::size_t records = std::min<std::size_t>(bytes / record_bytes(planes, curved), std::size_t(1) << 30);
  // Raster records first (sizeof(RasterRecord) is a multiple of 8, so every later array
  // stays aligned), then the mode's arrays.
  TriangleStore out;
  out.capacity = std::uint32_t(records);
  std::byte* p = arena;
  out.raster = carve<RasterRecord>(p, records);
  out.shade.rgba = carve<std::uint32_t>(p, records);
  out.shade.id = carve<std::uint32_t>(p, records);
  if (planes > 0) {
    out.shade.plane_stride = 2 + 3 * planes;
    out.shade.planes = carve<float>(p, records * std::size_t(out.shade.plane_stride));
  }
  if (planes == ShadeStore::kPlanes) {
    out.shade.specular = carve<float>(p, records);
    out.shade.specular_cut = carve<float>(p, records);
  }
  if (curved) {
    out.shade.curved_stride = std::uint32_t(records);
    out.shade.curved = carve<float>(p, records * ShadeStore::kCurvedFields);
    out.shade.patch = carve<float>(p, records * ShadeStore::kPatchFloats);
  }
  return out;
}

}  // namespace facet::pipeline
