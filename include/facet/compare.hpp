// facet: image error metrics (docs/design.md section 5).
//
// Part of facet_reference (CMake target facet::reference), not of the core library facet.
#pragma once

#include <cstdint>

#include "facet/framebuffer.hpp"

namespace facet {

struct ImageView {  // read-only RGBA8 image with an optional object-id plane
  const std::uint8_t* pixels = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t pitch_bytes = 0;
  const std::uint32_t* ids = nullptr;  // nullptr: use alpha (0 = background)
  std::ptrdiff_t id_pitch = 0;
};

struct ImageMetrics {
  std::uint64_t pixels_compared = 0;   // covered in both (and interior, if asked)
  std::uint64_t covered_a = 0, covered_b = 0;
  std::uint64_t coverage_mismatch = 0; // covered in exactly one of the two
  double rmse = 0;                     // over RGB channels, 8-bit levels
  double psnr_db = 0;                  // 20 log10(255 / rmse); +inf when identical
  int max_abs_error = 0;
  int p99_abs_error = 0;               // 99th percentile (nearest rank) of a pixel's largest channel error
  double share_over_1 = 0;             // share of compared pixels off by > 1 level
  double share_over_8 = 0;             // ... by > 8 levels (any channel)
};

// Compares B against the reference A over pixels covered in both. With interior_k > 0,
// pixels within interior_k pixels (Chebyshev distance) of an object boundary of A (a
// change of object id between 4-neighbours, coverage edges included) are left out.
// A and B must have the same size (else the metrics are empty: pixels_compared == 0).
// With object > 0 only that object counts: a pixel is "covered" in an image where its
// label (id, or 1 where alpha is non-zero without an id plane) equals `object`, so the
// figures are that object's alone (compared where both images show it, mismatch where
// one does); the interior still leaves out every boundary of A, not only the object's.
ImageMetrics compare_images(const ImageView& a, const ImageView& b, int interior_k = 0, std::uint32_t object = 0);

}  // namespace facet
