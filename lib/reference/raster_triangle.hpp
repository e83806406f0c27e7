// Coverage of one screen-space triangle by edge functions in double precision, with the
// top-left fill rule (docs/design.md sections 1 and 4).
//
// Screen space: x right, y down, row 0 at the top; pixel (px, py) is sampled at its center
// (px + 0.5, py + 0.5). Front-facing triangles arrive with positive signed area
//   A = (x1 - x0)(y2 - y0) - (y1 - y0)(x2 - x0),
// which on this y-down screen is clockwise as seen, as in Direct3D.
#pragma once

#include <memory>
#include <type_traits>

namespace facet::reference {

struct ScreenTriangle {
  double x[3], y[3];
};

// Screen-space barycentric coordinates of a covered pixel center: l[i] weights corner i.
struct Barycentric {
  double l[3];
};

using FragmentFn = void (*)(void* context, int px, int py, const Barycentric& b);

// Calls `fragment` for every pixel center of the width x height screen that the triangle
// covers, row by row, left to right. Visits only the triangle's bounding box clamped to
// the screen, so no clipping against the sides is needed. A triangle whose signed area is
// not positive (back-facing or degenerate after rounding) covers nothing. Returns the
// number of covered pixels.
long rasterize_triangle(const ScreenTriangle& t, int width, int height, FragmentFn fragment,
                        void* context);

// The same with any callable f(px, py, const Barycentric&).
template <class F>
long rasterize_triangle(const ScreenTriangle& t, int width, int height, F&& f) {
  using Fn = std::remove_reference_t<F>;
  return rasterize_triangle(
      t, width, height,
      [](void* c, int px, int py, const Barycentric& b) { (*static_cast<Fn*>(c))(px, py, b); },
      const_cast<void*>(static_cast<const void*>(std::addressof(f))));
}

}  // namespace facet::reference
