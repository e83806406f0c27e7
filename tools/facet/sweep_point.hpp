// `facet sweep`: what one point of the sweep is and how it is measured (docs/performance.md,
// "Run time against error"). A point is a renderer (facet's fast path at one shading
// quality, or the llvmpipe peer) at one shading mode, divs and size: its median ms per frame, and its error
// against the analytic ray tracer and against the reference rasterizer, for the whole
// image and per object.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/compare.hpp"
#include "facet/shading.hpp"
#include "image_files.hpp"
#include "render_backends.hpp"

namespace facet::cli {

// An image with its object ids (instance index + 1, 0 background), as compare takes it.
ImageView view_of(const io::Image& image, const std::vector<std::uint32_t>& ids);

// compare_images of B against A over the interior, for all objects and for each of the
// ids 1..objects.
struct ErrorFigures {
  bool measured = false;  // false: this reference was not run for the point
  ImageMetrics all;
  std::vector<ImageMetrics> objects;  // [id - 1]
};
ErrorFigures measure_error(const ImageView& reference, const ImageView& image, int interior, int objects);

struct SweepPoint {
  std::string renderer;  // "facet" or "llvmpipe"
  std::string scene;
  Shading shading = Shading::phong;
  int divs = 0;
  std::string rings = "y";  // sphere mesh: y (the book's rings), angle or icosphere
  int floor_divs = 1;       // the floor as an N x N grid
  std::string quality;      // facet's shading quality (facet/quality.hpp); empty for llvmpipe
  int width = 0, height = 0;
  std::uint64_t triangles = 0;   // in the scene, all instances
  std::vector<double> frame_ms;  // the timed frames, after one warm-up
  double median_ms = 0, min_ms = 0;
  // vs_standard: against facet's image at the standard quality, same cell and mode
  // (measured when the sweep's qualities include standard; for standard itself, 0).
  ErrorFigures vs_raytrace, vs_reference, vs_standard;
};

// How many frames a point is timed over: `frames` > 0 exactly that many; otherwise at
// least kMinFrames and until `min_total_ms` are spent (at most kMaxFrames), so that fast
// points get enough frames for a stable median and slow ones do not take long.
struct FramePolicy {
  static constexpr int kMinFrames = 5;
  static constexpr int kMaxFrames = 1000;
  int frames = 0;
  double min_total_ms = 250;
  bool more(int done, double total_ms) const {
    if (frames > 0) return done < frames;
    return done < kMinFrames || (total_ms < min_total_ms && done < kMaxFrames);
  }
};

// Times the fast renderer on `scene` after one warm-up frame (the render call alone, as
// `facet render --frames`), then renders once more with object ids into `fb` for the error.
Status time_fast_point(RenderBackend& backend, const Scene& scene, Shading mode, const FramePolicy& policy,
                       Framebuffer& fb, SweepPoint& point);

}  // namespace facet::cli
