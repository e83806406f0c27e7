// Geometry stage: per instance, a vertex phase (camera-space positions, normals and, for
// Gouraud, the illumination of each distinct corner) and a triangle phase (back-face
// cull, near clip, projection, flat lighting, set-up) over chunks of triangles. Each
// chunk writes its own slice of the triangle store, so chunks run in parallel and the
// stitched output keeps submission order.
#pragma once

#include <cstdint>

#include "facet/scene.hpp"
#include "facet/shading.hpp"
#include "geometry/camera_space.hpp"
#include "geometry/triangle_emit.hpp"

namespace facet::pipeline {

// The distinct (position, normal) corners of a model, so Gouraud lights each once.
struct ModelCorners {
  const std::uint32_t* corner_of = nullptr;  // 3 per triangle: index into the lists below
  const std::uint32_t* position = nullptr;   // per distinct corner
  const std::uint32_t* normal = nullptr;
  std::uint32_t count = 0;
};

// One instance after the vertex phase (arrays owned by the renderer's scratch).
struct InstanceGeometry {
  const Model* model;
  std::uint32_t id;     // instance index + 1
  float specular;
  const float* position;      // camera space, 3 floats per model position
  const float* normal;        // camera space, 3 floats per model normal
  const float* corner_light;  // Gouraud: I per distinct corner
  ModelCorners corners;
};

struct ViewSetup {
  int width, height;
  Shading shading;
  const simd::LightSet* lights;
};

void transform_positions(const InstanceTransform& xf, const Model& m, std::uint32_t begin, std::uint32_t end,
                         float* out);
void transform_normals(const InstanceTransform& xf, const Model& m, std::uint32_t begin, std::uint32_t end,
                       float* out);
void light_corners(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin, std::uint32_t end,
                   float specular, float* out);

struct ChunkCounts {
  std::uint64_t culled = 0, clipped = 0;
};

// Sets up triangles [begin, end) of the instance into `sink` until fewer than
// 2 * kMaxPiecesPerTriangle records are free; returns the first triangle not processed.
std::uint32_t setup_triangles(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin,
                              std::uint32_t end, TriangleSink& sink, ChunkCounts& counts);

}  // namespace facet::pipeline
