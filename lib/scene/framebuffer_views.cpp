// The one check of caller-owned views that every renderer (reference, ray tracer, fast)
// runs before it writes a pixel.
#include "facet/framebuffer.hpp"

namespace facet {

Status check_views(const ColorView& color, const DepthView& depth, const IdView& ids) {
  constexpr StatusCode bad = StatusCode::invalid_argument;
  if (!color.pixels) return Status::error(bad, "color view has no pixels");
  if (color.width <= 0 || color.height <= 0)
    return Status::errorf(bad, "color view size must be positive, got %dx%d", color.width, color.height);
  if (color.format > PixelFormat::rgb565_dither)
    return Status::errorf(bad, "color view format %d is not a PixelFormat value", int(color.format));
  const int bpp = bytes_per_pixel(color.format);
  if (color.pitch_bytes < bpp * std::ptrdiff_t(color.width)) {
    Status st = Status::errorf(bad, "color view pitch %td bytes is less than %d * width = %td", color.pitch_bytes, bpp,
                               bpp * std::ptrdiff_t(color.width));
    if (color.format != PixelFormat::rgba8) st.message.appendf(" (%s)", to_string(color.format));
    return st;
  }
  if (depth.given()) {
    if (depth.width != color.width || depth.height != color.height)
      return Status::errorf(bad, "depth view is %dx%d, color view is %dx%d", depth.width, depth.height, color.width,
                            color.height);
    if (depth.inv_z && depth.pitch_floats < depth.width)
      return Status::errorf(bad, "depth view pitch %td floats is less than its width %d", depth.pitch_floats,
                            depth.width);
    if (depth.unorm16 && depth.pitch_unorm16 < depth.width)
      return Status::errorf(bad, "16-bit depth view pitch %td elements is less than its width %d", depth.pitch_unorm16,
                            depth.width);
  }
  if (ids.ids) {
    if (ids.width != color.width || ids.height != color.height)
      return Status::errorf(bad, "id view is %dx%d, color view is %dx%d", ids.width, ids.height, color.width,
                            color.height);
    if (ids.pitch < ids.width)
      return Status::errorf(bad, "id view pitch %td elements is less than its width %d", ids.pitch, ids.width);
  }
  return Status::success();
}

Status check_rgba8_views(const ColorView& color, const DepthView& depth, const IdView& ids, const char* who) {
  if (Status st = check_views(color, depth, ids); !st.ok()) return st;
  if (color.format != PixelFormat::rgba8)
    return Status::errorf(StatusCode::invalid_argument, "%s writes rgba8 only, the color view is %s", who,
                          to_string(color.format));
  if (depth.unorm16)
    return Status::errorf(StatusCode::invalid_argument, "%s writes float 1/z only, the depth view has a 16-bit plane",
                          who);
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
