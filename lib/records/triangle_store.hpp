// The triangle store in one block of memory: raster records, then the shade arrays the
// frame's mode reads (ShadeStore), carved from bytes the caller owns. The renderer lays
// its arena out once per frame for the frame's mode; benchmarks and tests use the same
// layout over their own buffers.
#pragma once

#include <cstddef>
#include <cstdint>

#include "records/triangle_records.hpp"

namespace facet::pipeline {

struct TriangleStore {
  RasterRecord* raster = nullptr;
  ShadeStore shade;
  std::uint32_t capacity = 0;  // records
};

// Lays a store for `planes` attribute planes (attribute_planes(mode)), with the fitted
// spheres when `curved`, out in `arena`, `bytes` long and 8-byte aligned:
// min(bytes / record_bytes(planes, curved), 2^30) records. No allocation; the arena's
// bytes implicitly hold the arrays (std::byte storage).
TriangleStore lay_out_triangle_store(std::byte* arena, std::size_t bytes, int planes, bool curved = false);

}  // namespace facet::pipeline
