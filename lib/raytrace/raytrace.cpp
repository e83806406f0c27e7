// The image loop of the ray tracer: one camera ray per sample through the viewport point
// (x', y', 1) of docs/design.md section 1, rows in parallel.
#include "facet/raytrace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string>

#include "raytrace/trace.hpp"
#include "base/worker_pool.hpp"

namespace facet {
namespace {

using raytrace_detail::Ray;
using raytrace_detail::RayScene;

constexpr int kMaxSamplesPerAxis = 64;
constexpr int kMaxReflectionDepth = 64;

Status validate_options(const RaytraceOptions& o) {
  if (o.samples_per_axis < 1 || o.samples_per_axis > kMaxSamplesPerAxis)
    return Status::errorf(StatusCode::invalid_argument, "raytrace: samples_per_axis must be in [1, %d], got %d",
                          kMaxSamplesPerAxis, o.samples_per_axis);
  if (o.reflection_depth < 0 || o.reflection_depth > kMaxReflectionDepth)
    return Status::errorf(StatusCode::invalid_argument, "raytrace: reflection_depth must be in [0, %d], got %d",
                          kMaxReflectionDepth, o.reflection_depth);
  if (o.threads < 0)
    return Status::errorf(StatusCode::invalid_argument, "raytrace: threads must be >= 0, got %d", o.threads);
  return Status::success();
}

std::uint8_t to_level(double c) { return std::uint8_t(std::min(255.0, std::floor(c + 0.5))); }

class ImageTracer {
 public:
  ImageTracer(const RayScene& scene, const RaytraceOptions& o, int width, int height)
      : scene_(scene),
        settings_{o.shadows, o.reflections ? o.reflection_depth : 0},
        n_(o.samples_per_axis),
        width_(width),
        height_(height) {}

  void row(int py, const ColorView& color, const DepthView& depth, const IdView& ids) const {
    std::uint8_t* out = color.row(py);
    for (int px = 0; px < width_; ++px, out += 4) {
      // The pixel center's ray decides coverage, depth and id.
      const Ray center = camera_ray(px + 0.5, py + 0.5);
      const auto hit = closest_hit(scene_, center, raytrace_detail::Sides::front);
      glm::dvec3 c;
      if (n_ == 1) {
        c = glm::min(shade_hit(scene_, settings_, center, hit, settings_.reflection_depth),
                     glm::dvec3(255.0));
      } else {
        c = glm::dvec3(0.0);
        // n x n stratified grid: sample (i, j) at the center of its sub-cell. Each sample is
        // clamped to 255 before averaging, as a display would show it.
        for (int j = 0; j < n_; ++j)
          for (int i = 0; i < n_; ++i) {
            const Ray ray = camera_ray(px + (i + 0.5) / n_, py + (j + 0.5) / n_);
            const glm::dvec3 sample =
                trace_ray(scene_, settings_, ray, raytrace_detail::Sides::front, settings_.reflection_depth);
            c += glm::min(sample, glm::dvec3(255.0));
          }
        c /= double(n_ * n_);
      }
      out[0] = to_level(c.r);
      out[1] = to_level(c.g);
      out[2] = to_level(c.b);
      out[3] = hit ? 255 : 0;
      // The ray's direction has z = 1, so camera-space z at the hit is t.
      if (depth.inv_z) depth.row(py)[px] = hit ? float(1.0 / hit->t) : 0.0f;
      if (ids.ids) ids.row(py)[px] = hit ? hit->instance + 1 : 0;
    }
  }

 private:
  // Canvas point (sx, sy), in pixels from the top-left corner, to the ray through the
  // viewport point (x', y', 1); t >= 1 starts it on the near plane z = 1.
  Ray camera_ray(double sx, double sy) const {
    const double x = (sx / width_ - 0.5) * width_ / height_;
    const double y = 0.5 - sy / height_;
    return {glm::dvec3(0.0), glm::dvec3(x, y, 1.0), 1.0, std::numeric_limits<double>::infinity()};
  }

  const RayScene& scene_;
  raytrace_detail::TraceSettings settings_;
  int n_, width_, height_;
};

}  // namespace

Status raytrace(const Scene& scene, const RaytraceOptions& options, const ColorView& color,
                const DepthView& depth, const IdView& ids) {
  if (Status st = check_rgba8_views(color, depth, ids, "the ray tracer"); !st.ok()) return st;
  if (Status st = validate_options(options); !st.ok()) return st;
  if (Status st = validate(scene); !st.ok()) return st;
  try {
    const RayScene ray_scene = raytrace_detail::build_ray_scene(scene);
    const ImageTracer tracer(ray_scene, options, color.width, color.height);
    // Rows in parallel on a oneTBB arena of `threads` (the renderer's pool, which also runs
    // cleanly under ThreadSanitizer); rows are independent, so the image is the same for
    // any thread count.
    pipeline::WorkerPool pool(options.threads);
    pool.for_each(color.height, [&](int py) { tracer.row(py, color, depth, ids); });
  } catch (const std::bad_alloc&) {  // the scene's triangles in world space
    return Status::error(StatusCode::out_of_memory, "raytrace: out of memory");
  }
  return Status::success();
}

}  // namespace facet
