// Geometry stage: per instance, over chunks of triangles: transform and project (cached
// per position), back-face cull, snap and reject triangles that cover no pixel center,
// near clip, lighting (flat: per triangle; Gouraud: per distinct corner), set-up. Each
// chunk writes its own slice of the triangle store, so chunks run in parallel and the
// stitched output keeps submission order.
#pragma once

#include <climits>
#include <cstdint>

#include "facet/scene.hpp"
#include "facet/scene_view.hpp"
#include "facet/shading.hpp"
#include "shading/batch_lighting.hpp"
#include "geometry/camera_space.hpp"
#include "geometry/cluster_cull.hpp"
#include "geometry/curved_setup.hpp"
#include "geometry/survivor_setup.hpp"
#include "geometry/triangle_cull.hpp"
#include "geometry/triangle_setup.hpp"

namespace facet::pipeline {

struct ViewSetup {
  int width, height;
  Shading shading;
  const simd::LightSet* lights;
  LightBatchFn light_batch;  // flat lighting, many triangles at a time
  // Culls a chunk's triangles many at a time before set-up (nullptr: the scalar build).
  TriangleCullFn triangle_cull = nullptr;
  // SkipSettings::small_triangle_cull: drop small triangles that cover no pixel center.
  bool drop_small = true;
  // The band of the width x height frame being drawn: projection, snapping and culls are
  // the whole frame's, and records are moved into the band (to_band) or culled off screen.
  BandWindow band{};
  // Sets up the cull's survivors a vector at a time (nullptr: one at a time, the scalar
  // build); used for Gouraud and Phong frames drawn whole.
  SurvivorSetupFn survivor_setup = nullptr;
  // Curved frames' fits and patches a group at a time (the scalar build: a lane at a time).
  CurvedSetupFn curved_setup = &curved_setup_scalar;
};

// A model position in camera space, and when in front of the near plane and inside the
// guard band also projected (continuous screen coordinates, 1/z) and snapped to the
// sub-pixel grid; otherwise X == kNotProjected.
struct CameraVertex {
  static constexpr std::int32_t kNotProjected = INT32_MIN;
  float p[3];
  float sx, sy, iz;
  std::int32_t X, Y;
};

// The instance being set up. Its mesh is read through base pointers and byte strides
// (a Model's own vectors at stride 12, or a caller's MeshView), one path for both.
struct InstanceGeometry {
  MeshView mesh;
  // The mesh's triangles when they are laid out as Triangle (every Model's): read in place;
  // nullptr: read a chunk at a time into VertexCache::staged (load_triangle).
  const Triangle* triangles;
  // The corner normals to read, at `normal_stride` bytes, indexed like the mesh's: its
  // own, made unit per use (make_unit), or, when `normals_unit`, the same normals already
  // made unit once per scene (PreparedScene), which are the bits make_unit gives.
  const void* normals;
  std::size_t normal_stride;
  bool normals_unit;
  InstanceTransform transform;
  std::uint32_t id;  // instance index + 1
  float specular;
  float specular_cut;  // simd::specular_cut(specular)
  // Its model's clusters with this frame's part of their test (clusters.clusters null:
  // none is skipped).
  ClusterCull clusters{};
};

// Fixed-size per-chunk caches, so each position is transformed and projected, and each
// distinct (position, normal) corner lit (Gouraud), once per chunk rather than once per
// triangle using it, without scratch memory proportional to the model. Direct-mapped by
// position index: a chunk of consecutive triangles of a mesh like the sphere touches a
// few thousand consecutive positions, which map to distinct slots.
struct VertexCache {
  static constexpr std::uint32_t kSlots = 4096;  // power of two
  std::uint32_t vertex_tag[kSlots];
  CameraVertex vertex[kSlots];
  std::uint32_t light_position[kSlots], light_normal[kSlots];
  float light[kSlots];
  // Camera-space normal i in slot i, valid for the chunk being set up when its corners are
  // cached and pair position i with normal i (flat and Phong read it per corner);
  // normal_tag: the index project_block last transformed the normal of, per slot.
  float normal[kSlots][3];
  std::uint32_t normal_tag[kSlots];
  // A chunk's triangles when the mesh's are not a Triangle array (InstanceGeometry::triangles
  // null): chunks of at most kStaged triangles are read into it first.
  static constexpr std::uint32_t kStaged = 4096;
  Triangle staged[kStaged];
  void clear();
};

struct ChunkCounts {
  std::uint64_t culled = 0, clipped = 0;
  std::uint64_t curved_planar = 0, curved_misfit = 0;  // records of a curved frame drawn as Phong, by rule
  std::uint64_t curved_patches = 0;                    // records of a curved frame that are sphere patches
  CullCounts cause;  // culled, by cause: cause.total() == culled
};

// Sets up triangles [begin, end) of the instance into `sink` until fewer than
// 2 * kMaxPiecesPerTriangle records are free; returns the first triangle not processed.
std::uint32_t setup_triangles(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin,
                              std::uint32_t end, VertexCache& cache, TriangleSink& sink, ChunkCounts& counts);

}  // namespace facet::pipeline
