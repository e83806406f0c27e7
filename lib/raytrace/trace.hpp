// TraceRay of the book (chapters 3 and 4): the color seen along a ray, with the shared
// illumination equation, optional shadows and optional recursive reflections.
#pragma once

#include <glm/glm.hpp>

#include "raytrace/intersect.hpp"

namespace facet::raytrace_detail {

struct TraceSettings {
  bool shadows = false;
  int reflection_depth = 0;  // 0 = no reflections
};

// Self-intersection offset for shadow and reflection rays (the book's epsilon).
constexpr double kSecondaryTMin = 0.001;

// Color along `ray`, unclamped, in 0..255 units per channel: the hit's color times its
// illumination, blended with the reflected color as the book does,
// local * (1 - r) + reflected * r; the background where nothing is hit. Camera rays see
// front faces only (`sides`), as the rasterizers cull back faces; reflection rays see both
// sides, as the book's do (a reflection ray that starts inside another sphere, e.g. where
// the book's spheres dip into the floor sphere, meets its inside: with front faces only,
// 157 pixels of the book's 600x600 Figure 4-8 come out differently).
// Cost: O(scene) per ray, times (1 + lights) with shadows, times the depth with reflections.
glm::dvec3 trace_ray(const RayScene& scene, const TraceSettings& settings, const Ray& ray, Sides sides,
                     int depth);

// The same for a ray whose closest hit (or miss: nullopt) is already known.
glm::dvec3 shade_hit(const RayScene& scene, const TraceSettings& settings, const Ray& ray,
                     const std::optional<Hit>& hit, int depth);

}  // namespace facet::raytrace_detail
