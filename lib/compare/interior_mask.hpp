// The "interior" of design.md section 5: pixels farther than k (Chebyshev distance) from
// every object boundary of the reference image.
#pragma once

#include <cstdint>
#include <vector>

#include "facet/compare.hpp"

namespace facet::compare_detail {

// The object label of a pixel: its id when the image has an id plane, else 1 where alpha
// is non-zero and 0 where the background shows.
std::uint32_t object_label(const ImageView& image, int x, int y);

// Per pixel (row-major, width * height): 1 where the pixel is within k of a boundary
// pixel, i.e. a pixel whose label differs from one of its 4-neighbours' (coverage edges
// are label changes too). k >= 0. Cost: O(pixels), by a separable dilation of the
// boundary set: rows first, then columns.
std::vector<std::uint8_t> near_boundary_mask(const ImageView& image, int k);

}  // namespace facet::compare_detail
