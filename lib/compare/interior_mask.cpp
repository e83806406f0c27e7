#include "compare/interior_mask.hpp"

#include <algorithm>
#include <cstddef>

namespace facet::compare_detail {

std::uint32_t object_label(const ImageView& image, int x, int y) {
  if (image.ids) return image.ids[std::ptrdiff_t(y) * image.id_pitch + x];
  return image.pixels[std::ptrdiff_t(y) * image.pitch_bytes + 4 * std::ptrdiff_t(x) + 3] != 0 ? 1u : 0u;
}

namespace {

// out[i] = 1 when some in[j] is set with |i - j| <= r, for one row of n flags: a sliding
// window count, O(n) whatever r is.
void dilate_row(const std::uint8_t* in, std::uint8_t* out, int n, int r) {
  int count = 0;
  for (int i = 0; i < std::min(r, n); ++i) count += in[i];
  for (int i = 0; i < n; ++i) {
    if (i + r < n) count += in[i + r];
    if (i - r - 1 >= 0) count -= in[i - r - 1];
    out[i] = count > 0;
  }
}

// The same down the columns of a w x h image, sweeping rows so that memory is read in
// order; `count` holds w ints.
void dilate_columns(const std::uint8_t* in, std::uint8_t* out, int w, int h, int r, std::vector<int>& count) {
  std::fill(count.begin(), count.end(), 0);
  auto row = [&](int y) { return in + std::ptrdiff_t(y) * w; };
  for (int y = 0; y < std::min(r, h); ++y)
    for (int x = 0; x < w; ++x) count[std::size_t(x)] += row(y)[x];
  for (int y = 0; y < h; ++y) {
    if (y + r < h)
      for (int x = 0; x < w; ++x) count[std::size_t(x)] += row(y + r)[x];
    if (y - r - 1 >= 0)
      for (int x = 0; x < w; ++x) count[std::size_t(x)] -= row(y - r - 1)[x];
    std::uint8_t* o = out + std::ptrdiff_t(y) * w;
    for (int x = 0; x < w; ++x) o[x] = count[std::size_t(x)] > 0;
  }
}

}  // namespace

std::vector<std::uint8_t> near_boundary_mask(const ImageView& image, int k) {
  const int w = image.width, h = image.height;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  std::vector<std::uint32_t> label(pixels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      label[std::size_t(y) * std::size_t(w) + std::size_t(x)] = object_label(image, x, y);
  // Mark both pixels of every horizontal and vertical label change.
  std::vector<std::uint8_t> boundary(pixels, 0);
  for (int y = 0; y < h; ++y) {
    const std::size_t row = std::size_t(y) * std::size_t(w);
    for (int x = 0; x + 1 < w; ++x)
      if (label[row + std::size_t(x)] != label[row + std::size_t(x) + 1])
        boundary[row + std::size_t(x)] = boundary[row + std::size_t(x) + 1] = 1;
    if (y + 1 < h)
      for (std::size_t i = row; i < row + std::size_t(w); ++i)
        if (label[i] != label[i + std::size_t(w)]) boundary[i] = boundary[i + std::size_t(w)] = 1;
  }
  // A Chebyshev ball is a square, so dilating rows then columns gives exactly it.
  const int radius = k - 1;
  std::vector<std::uint8_t> rows(pixels), mask(pixels);
  for (int y = 0; y < h; ++y)
    dilate_row(boundary.data() + std::ptrdiff_t(y) * w, rows.data() + std::ptrdiff_t(y) * w, w, radius);
  std::vector<int> count(static_cast<std::size_t>(w));
  dilate_columns(rows.data(), mask.data(), w, h, radius, count);
  return mask;
}

}  // namespace facet::compare_detail
