// The "interior" of docs/design.md section 5: pixels more than k pixels (Chebyshev distance)
// away from every object boundary of the reference image. A boundary is a change of label
// between 4-neighbours, so the pixels on either side of it are 1 pixel from it: k = 2
// leaves out 2 pixels on each side of every silhouette, as the reference figures there do.
#pragma once

#include <cstdint>
#include <vector>

#include "facet/compare.hpp"

namespace facet::compare_detail {

// The object label of a pixel: its id when the image has an id plane, else 1 where alpha
// is non-zero and 0 where the background shows.
std::uint32_t object_label(const ImageView& image, int x, int y);

// Per pixel (row-major, width * height): 1 where the pixel is within k pixels of a
// boundary: within Chebyshev distance k - 1 of a boundary pixel (a pixel whose label
// differs from one of its 4-neighbours'; coverage edges are label changes too). k >= 1.
// Cost: O(pixels), by a separable dilation of the boundary pixels: rows, then columns.
std::vector<std::uint8_t> near_boundary_mask(const ImageView& image, int k);

}  // namespace facet::compare_detail
