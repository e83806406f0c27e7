// The one check of caller-owned views that every renderer (reference, ray tracer, fast)
// runs before it writes a pixel.
#include <string>

#include "facet/framebuffer.hpp"

namespace facet {

namespace {
std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }
}  // namespace

Status check_views(const ColorView& color, const DepthView& depth, const IdView& ids) {
  if (!color.pixels) return Status::error(StatusCode::invalid_argument, "color view has no pixels");
  if (color.width <= 0 || color.height <= 0)
    return Status::error(StatusCode::invalid_argument,
                         "color view size must be positive, got " + size_text(color.width, color.height));
  if (color.pitch_bytes < 4 * std::ptrdiff_t(color.width))
    return Status::error(StatusCode::invalid_argument,
                         "color view pitch " + std::to_string(color.pitch_bytes) +
                             " bytes is less than 4 * width = " + std::to_string(4 * std::ptrdiff_t(color.width)));
  if (depth.inv_z) {
    if (depth.width != color.width || depth.height != color.height)
      return Status::error(StatusCode::invalid_argument,
                           "depth view is " + size_text(depth.width, depth.height) + ", color view is " +
                               size_text(color.width, color.height));
    if (depth.pitch_floats < depth.width)
      return Status::error(StatusCode::invalid_argument,
                           "depth view pitch " + std::to_string(depth.pitch_floats) +
                               " floats is less than its width " + std::to_string(depth.width));
  }
  if (ids.ids) {
    if (ids.width != color.width || ids.height != color.height)
      return Status::error(StatusCode::invalid_argument,
                           "id view is " + size_text(ids.width, ids.height) + ", color view is " +
                               size_text(color.width, color.height));
    if (ids.pitch < ids.width)
      return Status::error(StatusCode::invalid_argument,
                           "id view pitch " + std::to_string(ids.pitch) + " elements is less than its width " +
                               std::to_string(ids.width));
  }
  return Status::success();
}

}  // namespace facet
