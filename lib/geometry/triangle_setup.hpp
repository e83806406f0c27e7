// Screen-space triangle set-up: attribute planes, snapping to the sub-pixel grid, integer
// edge functions with the top-left rule, bounding box and scissor, and the guard band.
#pragma once

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

#include "base/limits.hpp"
#include "facet/scene.hpp"  // Color8
#include "records/triangle_records.hpp"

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
  float curved[ShadeStore::kCurvedFields] = {};  // curved shading's sphere (geometry/curved_fit.hpp)
};

// False when the three points are collinear on screen (nothing to draw). Inline: the
// set-up loop calls it per triangle with a constant `attrs`.
inline bool make_planes(const ScreenVertex v[3], int attrs, PlaneSet& out) {
  const double x10 = v[1].sx - v[0].sx, y10 = v[1].sy - v[0].sy;
  const double x20 = v[2].sx - v[0].sx, y20 = v[2].sy - v[0].sy;
  const double det = x10 * y20 - x20 * y10;
  if (det == 0 || !std::isfinite(det)) return false;
  const double inv = 1.0 / det;
  out.x0 = v[0].sx;
  out.y0 = v[0].sy;
  out.attrs = attrs;
  auto plane = [&](int slot, double f0, double f1, double f2) {
    const double d1 = f1 - f0, d2 = f2 - f0;
    out.v[slot] = f0;
    out.dx[slot] = (d1 * y20 - d2 * y10) * inv;
    out.dy[slot] = (x10 * d2 - x20 * d1) * inv;
  };
  plane(0, v[0].iz, v[1].iz, v[2].iz);
  for (int k = 0; k < attrs; ++k)
    plane(1 + k, v[0].attr[k] * v[0].iz, v[1].attr[k] * v[1].iz, v[2].attr[k] * v[2].iz);
  return true;
}

struct TriangleMaterial {
  std::uint32_t rgba;  // flat: lit color; otherwise the material color; alpha 255
  float specular;
  float specular_cut;
  std::uint32_t id;    // instance index + 1
};

// A material color as TriangleMaterial::rgba holds it: RGBA8, alpha 255.
inline std::uint32_t material_rgba(const Color8& c) {
  return std::uint32_t(c.r) | std::uint32_t(c.g) << 8 | std::uint32_t(c.b) << 16 | 0xff000000u;
}

// Record t's material in the store (the arrays of the frame's mode only). Where the mode
// lights pixels (planes), alpha carries the instance tag (ShadeStore::rgba).
inline void store_material(const TriangleMaterial& mat, ShadeStore& s, std::uint32_t t) {
  if (s.specular) {
    s.specular[t] = mat.specular;
    s.specular_cut[t] = mat.specular_cut;
  }
  s.rgba[t] = s.planes ? with_instance_tag(mat.rgba, mat.id) : mat.rgba;
  s.id[t] = mat.id;
}

// Where triangles go: records [first, first + capacity) of the store.
struct TriangleSink {
  RasterRecord* raster;
  ShadeStore store;
  std::uint32_t first, capacity, count;
};

// A triangle snapped to the sub-pixel grid, with its scissored pixel bounding box.
struct SnappedTriangle {
  std::int64_t X[3], Y[3];
  int x0, y0, x1, y1;
};

// floor(a / 256) for any sign (arithmetic shift).
inline std::int64_t floor_div256_(std::int64_t a) { return a >> kSubpixelBits; }

// Small triangles (on sphere(700), a third to a half of those left after the facing and
// box tests) often lie between pixel centers although their box holds some: they would
// cost a plane set-up, a record, bin entries and a tile-stage pass for no pixel. So when
// the box holds at most kSmallBoxCenters x kSmallBoxCenters pixel centers and the
// corners span less than kSmallBoxExtent subpixels, each of those centers is tested
// against the three edges here, with exactly the tile stage's integer test, and a
// triangle covering none is dropped: no pixel changes. The extent bound keeps every
// value of that test below 2^22, so the SIMD cull makes the same decision in int32
// lanes (see triangle_cull_impl.hpp).
constexpr int kSmallBoxCenters = 3;
constexpr std::int64_t kSmallBoxExtent = 1024;

// `span_x`, `span_y`: the box's last minus first pixel center; extents: max - min corner.
inline bool is_small_box(std::int64_t span_x, std::int64_t span_y, std::int64_t extent_x, std::int64_t extent_y) {
  return span_x < kSmallBoxCenters && span_y < kSmallBoxCenters && extent_x < kSmallBoxExtent &&
         extent_y < kSmallBoxExtent;
}

// Whether a pixel center of [px0, px1] x [py0, py1] passes all three edge tests, with
// store_triangle's edges in the equivalent form E_k = a (x - Xi) + b (y - Yi) - bias
// (a Xi + b Yi + c = 0, so this is a x + b y + c; bias 1 off top-left edges).
inline bool covers_a_center(const SnappedTriangle& t, int px0, int py0, int px1, int py1) {
  static constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};
  for (int py = py0; py <= py1; ++py) {
    for (int px = px0; px <= px1; ++px) {
      const std::int64_t x = std::int64_t(px) * kSubpixelScale + kSubpixelScale / 2;
      const std::int64_t y = std::int64_t(py) * kSubpixelScale + kSubpixelScale / 2;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const int i = kFrom[k], j = kTo[k];
        const std::int64_t a = t.Y[i] - t.Y[j], b = t.X[j] - t.X[i];
        const std::int64_t bias = (a > 0 || (a == 0 && b > 0)) ? 0 : 1;
        inside = inside && a * (x - t.X[i]) + b * (y - t.Y[i]) - bias >= 0;
      }
      if (inside) return true;
    }
  }
  return false;
}

// Sets the triangle's pixel box (x0..y1): pixel px has its center at subpixel
// 256 px + 128, so the centers between the corners are ceil((min - 128) / 256) ..
// floor((max - 128) / 256), scissored to the view. Empty when x0 > x1 or y0 > y1.
// From the corners' extremes:
[[gnu::always_inline]] inline void set_pixel_box(SnappedTriangle& t, std::int64_t min_x, std::int64_t max_x,
                                                 std::int64_t min_y, std::int64_t max_y, int width, int height) {
  t.x0 = int(std::max<std::int64_t>(0, floor_div256_(min_x - 128 + 255)));
  t.x1 = int(std::min<std::int64_t>(width - 1, floor_div256_(max_x - 128)));
  t.y0 = int(std::max<std::int64_t>(0, floor_div256_(min_y - 128 + 255)));
  t.y1 = int(std::min<std::int64_t>(height - 1, floor_div256_(max_y - 128)));
}
[[gnu::always_inline]] inline void set_pixel_box(SnappedTriangle& t, int width, int height) {
  const std::int64_t* X = t.X;
  const std::int64_t* Y = t.Y;
  set_pixel_box(t, std::min({X[0], X[1], X[2]}), std::max({X[0], X[1], X[2]}), std::min({Y[0], Y[1], Y[2]}),
                std::max({Y[0], Y[1], Y[2]}), width, height);
}

// The part of the frame being drawn (a band, facet::FrameRegion), in frame pixels; the
// default is every pixel of any frame.
struct BandWindow {
  int x = 0, y = 0, width = INT_MAX, height = INT_MAX;
};

// Moves a triangle whose box was scissored to the frame into band coordinates, or returns
// false when its box misses the band (off screen). Corners move by whole pixels, so
// coverage is the frame's exactly: a and b keep their values and c becomes the edge
// function at the band's origin, a frame point (|c| <= kMaxEdgeValue below), and every
// value the tile stage steps is the frame's at the same pixel. The box keeps its frame
// scissor, moved (it may start left of or above the band, int16 still: |x| < 8192):
// its corner is the records' reference point, which 1/z and the attribute planes are
// re-based at in double (store_triangle, in frame pixels) and rounded to float, so the
// band's records hold the frame's bits. Binning clamps the box to the band's tiles.
[[gnu::always_inline]] inline bool to_band(SnappedTriangle& t, const BandWindow& b) {
  if (t.x1 < b.x || t.y1 < b.y || t.x0 - b.x >= b.width || t.y0 - b.y >= b.height) return false;
  if ((b.x | b.y) != 0) {
    const std::int64_t dx = std::int64_t(b.x) * kSubpixelScale, dy = std::int64_t(b.y) * kSubpixelScale;
    for (int k = 0; k < 3; ++k) t.X[k] -= dx, t.Y[k] -= dy;
    t.x0 -= b.x, t.x1 -= b.x, t.y0 -= b.y, t.y1 -= b.y;
  }
  return true;
}

// Why snapped_cull_cause drops a triangle (kVisible: it does not).
enum class CullCause { kVisible, kBackFace, kZeroArea, kOffScreen, kBetweenCenters };

// Triangles dropped, by cause (FrameStats::culled_*).
struct CullCounts {
  std::uint64_t back_face = 0, zero_area = 0, off_screen = 0, between_centers = 0;
  // In a cluster skipped whole (cluster_cull.hpp): facing away, or outside the view.
  std::uint64_t back_cluster = 0, outside_cluster = 0;
  std::uint64_t total() const {
    return back_face + zero_area + off_screen + between_centers + back_cluster + outside_cluster;
  }
  // One triangle dropped for `why` (not kVisible).
  void add(CullCause why) {
    switch (why) {
      case CullCause::kBackFace: ++back_face; break;
      case CullCause::kZeroArea: ++zero_area; break;
      case CullCause::kOffScreen: ++off_screen; break;
      case CullCause::kBetweenCenters: ++between_centers; break;
      case CullCause::kVisible: break;
    }
  }
  CullCounts& operator+=(const CullCounts& o) {
    back_face += o.back_face, zero_area += o.zero_area, off_screen += o.off_screen;
    between_centers += o.between_centers, back_cluster += o.back_cluster, outside_cluster += o.outside_cluster;
    return *this;
  }
};

// kVisible when the snapped triangle has positive area and a pixel center inside the view
// that it may cover (then x0..y1 are set): small triangles must cover one (see above),
// unless `drop_small` is false. Cheap: integers only, no plane set-up.
inline CullCause snapped_cull_cause(SnappedTriangle& t, int width, int height, bool drop_small = true) {
  const std::int64_t* X = t.X;
  const std::int64_t* Y = t.Y;
  const std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  if (area < 0) return CullCause::kBackFace;
  if (area == 0) return CullCause::kZeroArea;
  const std::int64_t min_x = std::min({X[0], X[1], X[2]}), max_x = std::max({X[0], X[1], X[2]});
  const std::int64_t min_y = std::min({Y[0], Y[1], Y[2]}), max_y = std::max({Y[0], Y[1], Y[2]});
  set_pixel_box(t, min_x, max_x, min_y, max_y, width, height);
  if (t.x0 > t.x1 || t.y0 > t.y1) {  // no pixel center in the view: none in the box at all, or outside the view
    const bool no_center = floor_div256_(min_x - 128 + 255) > floor_div256_(max_x - 128) ||
                           floor_div256_(min_y - 128 + 255) > floor_div256_(max_y - 128);
    return no_center ? CullCause::kBetweenCenters : CullCause::kOffScreen;
  }
  if (drop_small && is_small_box(t.x1 - t.x0, t.y1 - t.y0, max_x - min_x, max_y - min_y) &&
      !covers_a_center(t, t.x0, t.y0, t.x1, t.y1))
    return CullCause::kBetweenCenters;
  return CullCause::kVisible;
}

inline bool snapped_visible(SnappedTriangle& t, int width, int height) {
  return snapped_cull_cause(t, width, height) == CullCause::kVisible;
}

// Stores a visible snapped triangle with its planes at sink.first + sink.count++ (inline,
// as make_planes). `band`: the band `tri` was moved into by to_band (the planes stay in
// frame coordinates).
inline void store_triangle(const SnappedTriangle& tri, const PlaneSet& p, const TriangleMaterial& mat,
                           TriangleSink& sink, const BandWindow& band = {}) {
  const std::int64_t* X = tri.X;
  const std::int64_t* Y = tri.Y;
  const std::uint32_t t = sink.first + sink.count++;
  RasterRecord& r = sink.raster[t];
  static constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};
  for (int k = 0; k < 3; ++k) {
    // Edge k runs from vertex i to j, opposite vertex k:
    //   E(x, y) = (Yi - Yj) x + (Xj - Xi) y + (Xi Yj - Yi Xj), E(vertex k) = area > 0.
    // Top-left rule on a y-down screen with this (clockwise-on-screen) winding: the
    // gradient (a, b) points inside, so a top edge is horizontal with the inside below
    // (a == 0, b > 0) and a left edge has the inside to its right (a > 0). Pixels exactly
    // on any other edge belong to the neighbour: c -= 1 turns E >= 0 into E > 0 there.
    const int i = kFrom[k], j = kTo[k];
    const std::int64_t a = Y[i] - Y[j], b = X[j] - X[i];
    std::int64_t c = X[i] * Y[j] - Y[i] * X[j];
    if (!(a > 0 || (a == 0 && b > 0))) c -= 1;
    r.edge[k] = {c, std::int32_t(a), std::int32_t(b)};
  }
  r.x0 = std::int16_t(tri.x0);
  r.y0 = std::int16_t(tri.y0);
  r.x1 = std::int16_t(tri.x1);
  r.y1 = std::int16_t(tri.y1);
  // Planes re-based at the record's reference point (x0, y0), in frame pixels: the same
  // doubles for a band as for the whole frame.
  const double ox = double(tri.x0 + band.x) - p.x0, oy = double(tri.y0 + band.y) - p.y0;
  r.inv_z_c = p.v[0] + p.dx[0] * ox + p.dy[0] * oy;
  r.inv_z_dx = p.dx[0];
  r.inv_z_dy = p.dy[0];
  ShadeStore& s = sink.store;
  if (p.attrs > 0) {  // the arrays of the frame's mode only (ShadeStore)
    float* block = s.plane_block(t);
    block[ShadeStore::kRefX] = float(tri.x0);
    block[ShadeStore::kRefY] = float(tri.y0);
    for (int k = 0; k < p.attrs; ++k) {
      float* plane = block + ShadeStore::plane_c(k);
      plane[0] = float(p.v[1 + k] + p.dx[1 + k] * ox + p.dy[1 + k] * oy);
      plane[1] = float(p.dx[1 + k]);
      plane[2] = float(p.dy[1 + k]);
    }
  }
  if (s.curved)
    for (int k = 0; k < ShadeStore::kCurvedFields; ++k) s.curved[std::size_t(k) * s.curved_stride + t] = p.curved[k];
  if (s.patch) std::fill_n(s.patch_block(t), ShadeStore::kPatchFloats, 0.0f);  // no patch (curved_fit.hpp)
  store_material(mat, s, t);
}

// The most records one screen triangle can become (guard-band clipping: a 7-gon).
constexpr int kMaxPiecesPerTriangle = 5;

// Guard band limit in pixels, a little inside +-2^14 so that snapped coordinates stay in
// [-2^22, 2^22) subpixels.
constexpr double kGuardLimitPixels = double(kGuardBandPixels) - 1.0;

// The fixed-point range (docs/design.md section 12), each bound against its type. M is
// the largest |snapped coordinate|: corners within +-kGuardLimitPixels snap (llround of
// v 256) to at most 16383 * 256. Then in store_triangle and snapped_visible:
//   |a|, |b| = |Yi - Yj|, |Xj - Xi| <= 2M                          (int32 in EdgeSetup)
//   |c| <= |Xi Yj| + |Yi Xj| + 1 <= 2M^2 + 1                         (int64)
//   |area| <= |(X1 - X0)(Y2 - Y0)| + |(X2 - X0)(Y1 - Y0)| <= 8M^2     (int64)
//   |E| at a pixel center of the largest view, |x|, |y| < V = 8192 * 256:
//        |a x| + |b y| + |c| <= 4M V + 2M^2 + 1                      (int64, tile corners)
//   a band's c (to_band) is E at a frame point, within that same bound     (int64)
//   the tile kernel's stepped form inside a rectangle of at most T = 64 pixels a side
//   (lib/tile/tile_kernel_impl.hpp): |q + a i + b j| <= T (|a| + |b|) <= 4 T M (int32).
constexpr std::int64_t kMaxSnappedCoordinate = std::int64_t(kGuardLimitPixels) * kSubpixelScale;
constexpr std::int64_t kMaxViewPixels = 8192;  // facet::kMaxFramebufferSize may not exceed it
constexpr std::int64_t kMaxEdgeCoefficient = 2 * kMaxSnappedCoordinate;
constexpr std::int64_t kMaxEdgeConstant = 2 * kMaxSnappedCoordinate * kMaxSnappedCoordinate + 1;
constexpr std::int64_t kMaxSnappedArea = 8 * kMaxSnappedCoordinate * kMaxSnappedCoordinate;
constexpr std::int64_t kMaxEdgeValue =
    4 * kMaxSnappedCoordinate * (kMaxViewPixels * kSubpixelScale) + kMaxEdgeConstant;
constexpr std::int64_t kMaxSteppedEdgeValue = 4 * std::int64_t(kTileSize) * kMaxSnappedCoordinate;
static_assert(kMaxSnappedCoordinate == 4194048 && kMaxSnappedCoordinate < (std::int64_t(1) << 22));
static_assert(kMaxEdgeCoefficient <= INT32_MAX);
static_assert(kMaxEdgeConstant < (std::int64_t(1) << 46) && kMaxSnappedArea < (std::int64_t(1) << 47));
static_assert(kMaxEdgeValue < (std::int64_t(1) << 47) && kMaxEdgeValue <= INT64_MAX / 4);
static_assert(kMaxSteppedEdgeValue < (std::int64_t(1) << 30));
static_assert(kMaxViewPixels - 1 <= INT16_MAX);  // RasterRecord's int16 pixel box

// Snaps, sets up and stores the triangle (sx, sy) with `planes`; returns how many records
// it wrote (0: zero area after snapping, or no pixel center inside the view or the band).
// Triangles reaching beyond the guard band are clipped to it first. Caller guarantees
// kMaxPiecesPerTriangle free records.
int emit_triangle(const double sx[3], const double sy[3], const PlaneSet& planes, const TriangleMaterial& mat,
                  int width, int height, const BandWindow& band, TriangleSink& sink);

}  // namespace facet::pipeline
