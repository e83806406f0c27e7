// Screen-space triangle set-up: attribute planes, snapping to the sub-pixel grid, integer
// edge functions with the top-left rule, bounding box and scissor, and the guard band.
#pragma once

#include <cstdint>

#include "geometry/triangle_setup.hpp"

namespace facet::pipeline {

// A vertex after near clipping and projection. (sx, sy) are continuous screen coordinates
// (pixel (px, py) is centered at (px + 0.5, py + 0.5), y down); iz = 1/z; attr are the
// values to interpolate perspective-correctly (Gouraud: I; Phong: the normal).
struct ScreenVertex {
  double sx, sy, iz;
  float attr[3];
};

// Planes over continuous screen coordinates: value(X, Y) = v + dx (X - x0) + dy (Y - y0),
// for 1/z and for attr * (1/z). Shared by every piece the guard band cuts a triangle into.
struct PlaneSet {
  double x0, y0;
  double v[4], dx[4], dy[4];  // [0] = 1/z, [1 + k] = attr k / z
  int attrs;
};

// False when the three points are collinear on screen (nothing to draw).
bool make_planes(const ScreenVertex v[3], int attrs, PlaneSet& out);

struct TriangleMaterial {
  std::uint32_t rgba;  // flat: lit color; otherwise the material color; alpha 255
  float specular;
  std::uint32_t id;    // instance index + 1
};

// Where triangles go: records [first, first + capacity) of the store.
struct TriangleSink {
  RasterRecord* raster;
  ShadeStore store;
  std::uint32_t first, capacity, count;
};

// The most records one screen triangle can become (guard-band clipping: a 7-gon).
constexpr int kMaxPiecesPerTriangle = 5;

// Snaps, sets up and stores the triangle (sx, sy) with `planes`; returns how many records
// it wrote (0: zero area after snapping, or no pixel center inside the view). Triangles
// reaching beyond the guard band are clipped to it first. Caller guarantees
// kMaxPiecesPerTriangle free records.
int emit_triangle(const double sx[3], const double sy[3], const PlaneSet& planes, const TriangleMaterial& mat,
                  int width, int height, TriangleSink& sink);

}  // namespace facet::pipeline
