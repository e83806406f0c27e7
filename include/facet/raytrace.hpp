// facet: the analytic ray tracer (the book's Part I), the algorithm's ground truth.
//
// Sphere instances (Instance::analytic_sphere) are intersected as true spheres; other
// instances as triangles with interpolated corner normals. The illumination equation is
// the same as the rasterizers'; shadows and reflections (book chapter 4) are options,
// off by default. Rays start at the camera with t >= 1 along (x', y', 1), which is the
// rasterizer's near plane z = 1.
//
// Part of facet_reference (CMake target facet::reference), not of the core library facet.
#pragma once

#include "facet/framebuffer.hpp"
#include "facet/scene.hpp"

namespace facet {

struct RaytraceOptions {
  bool shadows = false;
  bool reflections = false;
  int reflection_depth = 3;   // the book's recursion limit r
  int samples_per_axis = 1;   // n x n stratified samples per pixel, averaged; 1 = center
  int threads = 0;            // 0 = all cores
};

// Traces `scene` into `color` (the view's size sets the canvas). `depth` and `ids` as in
// render_reference (from the primary hit of the pixel center). Errors: invalid_argument,
// invalid_scene. Cost: O(pixels * samples * (spheres + triangles of hit-tested meshes)).
Status raytrace(const Scene& scene, const RaytraceOptions& options, const ColorView& color,
                const DepthView& depth = {}, const IdView& ids = {});

}  // namespace facet
