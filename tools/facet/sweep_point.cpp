#include "sweep_point.hpp"

#include <algorithm>
#include <chrono>

#include "render_report.hpp"

namespace facet::cli {

ImageView view_of(const io::Image& image, const std::vector<std::uint32_t>& ids) {
  return {image.rgba.data(), image.width, image.height, 4 * std::ptrdiff_t(image.width), ids.data(), image.width};
}

ErrorFigures measure_error(const ImageView& reference, const ImageView& image, int interior, int objects) {
  ErrorFigures e;
  e.measured = true;
  e.all = compare_images(reference, image, interior);
  for (int id = 1; id <= objects; ++id)
    e.objects.push_back(compare_images(reference, image, interior, std::uint32_t(id)));
  return e;
}

Status time_fast_point(RenderBackend& backend, const Scene& scene, Shading mode, const FramePolicy& policy,
                       Framebuffer& fb, SweepPoint& point) {
  FrameStats stats;
  if (Status s = backend.prepare(scene); !s.ok()) return s;
  if (Status s = backend.render(scene, mode, fb.color(), {}, stats); !s.ok()) return s;  // warm-up
  point.frame_ms.clear();
  double total = 0;
  while (policy.more(int(point.frame_ms.size()), total)) {
    const auto start = std::chrono::steady_clock::now();
    const Status s = backend.render(scene, mode, fb.color(), {}, stats);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!s.ok()) return s;
    point.frame_ms.push_back(ms);
    total += ms;
  }
  point.median_ms = median(point.frame_ms);
  point.min_ms = *std::min_element(point.frame_ms.begin(), point.frame_ms.end());
  // The image the error is measured on: the same pixels, with the ids this time.
  return backend.render(scene, mode, fb.color(), fb.id_view(), stats);
}

}  // namespace facet::cli
