#include "compare/interior_mask.hpp"

#include <algorithm>
#include <cstddef>

namespace facet::compare_detail {

std::uint32_t object_label(const ImageView& image, int x, int y) {
  if (image.ids) return image.ids[std::ptrdiff_t(y) * image.id_pitch + x];
  return image.pixels[std::ptrdiff_t(y) * image.pitch_bytes + 4 * std::ptrdiff_t(x) + 3] != 0 ? 1u : 0u;
}

namespace {

// Dilates a line of `count` flags spaced `stride` apart by `k` in place: afterwards a
// flag is set when one was set within k positions. Two sweeps tracking the distance to
// the nearest set flag on each side; `scratch` holds count ints.
void dilate_line(std::uint8_t* line, std::ptrdiff_t stride, int count, int k, std::vector<int>& scratch) {
  constexpr int kFar = 1 << 30;
  int since = kFar;
  for (int i = 0; i < count; ++i) {
    since = line[i * stride] ? 0 : std::min(since + 1, kFar);
    scratch[std::size_t(i)] = since;
  }
  since = kFar;
  for (int i = count - 1; i >= 0; --i) {
    since = line[i * stride] ? 0 : std::min(since + 1, kFar);
    line[i * stride] = std::min(since, scratch[std::size_t(i)]) <= k ? 1 : 0;
  }
}

}  // namespace

std::vector<std::uint8_t> near_boundary_mask(const ImageView& image, int k) {
  const int w = image.width, h = image.height;
  std::vector<std::uint8_t> mask(std::size_t(w) * std::size_t(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = object_label(image, x, y);
      const bool boundary = (x > 0 && object_label(image, x - 1, y) != id) ||
                            (x + 1 < w && object_label(image, x + 1, y) != id) ||
                            (y > 0 && object_label(image, x, y - 1) != id) ||
                            (y + 1 < h && object_label(image, x, y + 1) != id);
      mask[std::size_t(y) * std::size_t(w) + std::size_t(x)] = boundary ? 1 : 0;
    }
  // A Chebyshev ball is a square, so dilating rows then columns gives exactly it.
  const int radius = k - 1;
  std::vector<int> scratch(std::size_t(std::max(w, h)));
  for (int y = 0; y < h; ++y) dilate_line(mask.data() + std::ptrdiff_t(y) * w, 1, w, radius, scratch);
  for (int x = 0; x < w; ++x) dilate_line(mask.data() + x, w, h, radius, scratch);
  return mask;
}

}  // namespace facet::compare_detail
