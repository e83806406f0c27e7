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
  if (color.format > PixelFormat::rgb565_dither)
    return Status::error(StatusCode::invalid_argument,
                         "color view format " + std::to_string(int(color.format)) + " is not a PixelFormat value");
  const int bpp = bytes_per_pixel(color.format);
  if (color.pitch_bytes < bpp * std::ptrdiff_t(color.width))
    return Status::error(StatusCode::invalid_argument,
                         "color view pitch " + std::to_string(color.pitch_bytes) + " bytes is less than " +
                             std::to_string(bpp) + " * width = " + std::to_string(bpp * std::ptrdiff_t(color.width)) +
                             (color.format == PixelFormat::rgba8 ? "" : std::string(" (") + to_string(color.format) + ")"));
  if (depth.given()) {
    if (depth.width != color.width || depth.height != color.height)
      return Status::error(StatusCode::invalid_argument,
                           "depth view is " + size_text(depth.width, depth.height) + ", color view is " +
                               size_text(color.width, color.height));
    if (depth.inv_z && depth.pitch_floats < depth.width)
      return Status::error(StatusCode::invalid_argument,
                           "depth view pitch " + std::to_string(depth.pitch_floats) +
                               " floats is less than its width " + std::to_string(depth.width));
    if (depth.unorm16 && depth.pitch_unorm16 < depth.width)
      return Status::error(StatusCode::invalid_argument,
                           "16-bit depth view pitch " + std::to_string(depth.pitch_unorm16) +
                               " elements is less than its width " + std::to_string(depth.width));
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

Status check_rgba8_views(const ColorView& color, const DepthView& depth, const IdView& ids, const char* who) {
  if (Status st = check_views(color, depth, ids); !st.ok()) return st;
  if (color.format != PixelFormat::rgba8)
    return Status::error(StatusCode::invalid_argument,
                         std::string(who) + " writes rgba8 only, the color view is " + to_string(color.format));
  if (depth.unorm16)
    return Status::error(StatusCode::invalid_argument,
                         std::string(who) + " writes float 1/z only, the depth view has a 16-bit plane");
  return Status::success();
}

const char* to_string(PixelFormat format) {
  switch (format) {
    case PixelFormat::rgba8: return "rgba8";
    case PixelFormat::bgra8: return "bgra8";
    case PixelFormat::rgb565: return "rgb565";
    case PixelFormat::rgb565_dither: return "rgb565_dither";
  }
  return "unknown pixel format";
}

}  // namespace facet
