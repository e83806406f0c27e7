// The chunk-wide cull before triangle set-up: when every corner of a chunk is already in
// its vertex-cache slot (project_chunk_vertices' fast case), decides for many triangles at
// once what snapped_visible decides for one (positive snapped area, a pixel center inside
// the view), so that the per-triangle set-up loop only walks the survivors. One build per
// ISA in the kernel table (kernels/kernels.hpp); the scalar build calls snapped_visible
// itself.
#pragma once

#include <cstdint>

#include "facet/scene.hpp"
#include "geometry/triangle_setup.hpp"  // CullCause, CullCounts

namespace facet::pipeline {

struct CameraVertex;

// Writes to keep[0, n) the indices t in [begin, end) (end - begin <= kCullBlock), in
// increasing order, of the triangles to set up: those with a corner not projected
// (X == kNotProjected: left to the clipping path) and those snapped_visible accepts;
// returns n, and adds the dropped ones to `culled` by cause. `drop_small` false keeps the
// small triangles that cover no pixel center (SkipSettings::small_triangle_cull off).
// keep must hold kCullKeep entries: the SIMD builds store whole vectors, up
// to kCullLanes entries past n. Position i of every corner must be in slot
// i & (kSlots - 1) of `slots`.
using TriangleCullFn = std::uint32_t (*)(const Triangle* tris, std::uint32_t begin, std::uint32_t end,
                                         const CameraVertex* slots, int width, int height, bool drop_small,
                                         std::uint32_t* keep, CullCounts& culled);

constexpr std::uint32_t kCullBlock = 4096;
constexpr std::uint32_t kCullLanes = 16;  // the widest build's lanes
constexpr std::uint32_t kCullKeep = kCullBlock + kCullLanes;

// One triangle at a time through snapped_visible itself: the Isa::scalar build, and the
// reference the SIMD builds are tested against.
std::uint32_t triangle_cull_scalar(const Triangle* tris, std::uint32_t begin, std::uint32_t end,
                                   const CameraVertex* slots, int width, int height, bool drop_small,
                                   std::uint32_t* keep, CullCounts& culled);

}  // namespace facet::pipeline
