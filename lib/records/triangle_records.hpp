// The geometry stage's output and the binning and tile stages' input: one record per
// visible, projected, snapped triangle. Plain data in structure-of-arrays form, so the
// tile stage can gather per-lane triangle data by index.
//
// Fixed point: screen coordinates are snapped to 1/256 pixel (kSubpixelBits = 8, as
// llvmpipe). Pixel (px, py) is sampled at its center, subpixel coordinates
// (px * 256 + 128, py * 256 + 128). Snapped vertex coordinates lie within the guard band
// [-kGuardBandPixels, kGuardBandPixels) pixels on both axes; the geometry stage clips
// whatever extends beyond it. That bounds edge coefficients to |a|, |b| < 2^23, so that
//   E(x, y) = a * x + b * y + c        (x, y in subpixels; int64 c, int32 a, b)
// is exact in 64 bits, and the per-pixel form inside a tile (see tile stage) fits 32.
//
// Edge convention: a pixel center is covered when E_k >= 0 for all three edges. The
// top-left fill rule is already folded into c (c is decremented by one for edges that
// are not top or left), so the test is a plain sign test and shared edges are covered
// exactly once.
#pragma once

#include <cstddef>
#include <cstdint>

#include "facet/shading.hpp"

namespace facet::pipeline {

constexpr int kSubpixelBits = 8;
constexpr int kSubpixelScale = 1 << kSubpixelBits;
constexpr int kGuardBandPixels = 1 << 14;  // +-16384 px: 2^22 subpixels each way

struct EdgeSetup {
  std::int64_t c;
  std::int32_t a, b;
};

// What the tile stage reads once per (triangle, tile) in its coverage pass: array of
// structures, since every field is used together and never gathered.
struct RasterRecord {
  EdgeSetup edge[3];
  // 1/z plane over continuous screen coordinates (pixel px's center at X = px + 0.5),
  // relative to the box corner: 1/z = inv_z_c + inv_z_dx (X - x0) + inv_z_dy (Y - y0).
  // In double: the tile stage evaluates it in double once per row, then steps in float
  // across at most 64 pixels. Float coefficients lose ~1e-7 of 1/z over a big triangle,
  // enough to flip near-ties such as a sphere resting on the floor.
  double inv_z_c, inv_z_dx, inv_z_dy;
  std::int16_t x0, y0, x1, y1;        // inclusive pixel bounding box, scissored to the view
};


// The rest of a stored triangle, by the same index t as RasterRecord t.
// Planes: per triangle, its reference point and the mode's attribute planes side by side
// (pass 1 reads them all for every triangle it rasterizes: one cache line, not one per
// coefficient), planes[t * plane_stride + ...]:
//   [0] ref_x, [1] ref_y (= x0, y0), then per plane k: [2 + 3k] c, [3 + 3k] dx, [4 + 3k] dy,
//   value(X, Y) = c + dx (X - ref_x) + dy (Y - ref_y).
//   Gouraud: plane 0 = I/z.   Phong: planes 0..2 = n/z (camera-space corner normals).
// The rest is structure of arrays, gathered per lane by pass 2. What the frame's mode does
// not read is null (flat: planes, specular, curved; Gouraud: specular, curved; Phong: curved).
// Curved (docs/design.md section 2): the sphere fitted to the triangle's corners and
// normals, kCurvedFields arrays of `capacity` floats each, curved[k * curved_stride + t]:
// centre c (camera space), r^2, 1/r (signed: r < 0 when the normals point toward c; 0
// when the triangle falls back to plain Phong) and the largest squared distance along
// the view ray from the chord to the sphere that a pixel still takes (beyond: Phong).
struct ShadeStore {
  static constexpr int kPlanes = 3;
  static constexpr int kRefX = 0, kRefY = 1;
  static constexpr int plane_c(int k) { return 2 + 3 * k; }
  float* planes = nullptr;
  int plane_stride = 0;             // floats per triangle: 2 + 3 * the mode's planes
  float* specular = nullptr;        // exponent or kMatte (-1)
  float* specular_cut = nullptr;    // simd::specular_cut(specular)
  std::uint32_t* rgba = nullptr;    // flat: the lit color; otherwise the material color,
                                    // its alpha the instance tag (with_instance_tag)
  std::uint32_t* id = nullptr;      // instance index + 1
  static constexpr int kCurvedFields = 6;
  static constexpr int kCx = 0, kCy = 1, kCz = 2, kR2 = 3, kInvR = 4, kReach2 = 5;
  float* curved = nullptr;          // Curved only: kCurvedFields arrays
  std::uint32_t curved_stride = 0;  // floats between two of those arrays (the capacity)
  // Curved only: a sphere patch's block (docs/design.md section 2, "Sphere patches"),
  // kPatchFloats per record side by side (pass 1 reads them together): q = |c|^2 - r^2
  // (0: the record is no patch, and the rest is 0), centre c, 1/q, the patch's largest
  // 1/z (a bound for hierarchical depth), then per side k the inward unit normal m_k of the
  // cone plane through c and the triangle's corners k, k + 1, and d_k = m_k.c - 1e-4 r;
  // last the triangle's own pixel box (four int16 in two floats' bytes, band coordinates),
  // where its mesh is drawn, inside the record's box, which holds the patch. A patch whose
  // triangle faces away has edges that reject every pixel (a = b = 0, c = -1): only its
  // patch is drawn.
  static constexpr int kPatchFloats = 20;
  static constexpr int kPatchQ = 0, kPatchC = 1, kPatchInvQ = 4, kPatchMaxInvZ = 5, kPatchMeshBox = 18;
  static constexpr int patch_side(int k) { return 6 + 4 * k; }
  float* patch = nullptr;

  float* plane_block(std::uint32_t t) const { return planes + std::size_t(t) * std::size_t(plane_stride); }
  const float* curved_field(int k) const { return curved + std::size_t(k) * curved_stride; }
  float* patch_block(std::uint32_t t) const { return patch + std::size_t(t) * kPatchFloats; }
};

// A lit record's material color keeps its instance's id in alpha where the id fits (an
// instance index below 255), else 0: pass 2's coarse rate tests a pixel's instance from
// the color it fetches anyway, and fetches the id itself only where the tag is 0. Pass 2
// sets alpha to 255 in every pixel it lights (shade()).
constexpr std::uint32_t kNoInstanceTag = 0;
constexpr std::uint32_t with_instance_tag(std::uint32_t rgba, std::uint32_t id) {
  return (rgba & 0x00ffffffu) | (id < 256 ? id : kNoInstanceTag) << 24;
}

// Bytes one stored triangle costs (raster record + the shade store arrays the mode reads):
// flat keeps the color and id only, Gouraud adds the reference point and one plane, Phong
// three planes and the specular exponent, curved Phong's and the fitted sphere. The store
// is laid out per frame for its mode, so a bin budget holds more flat and Gouraud
// triangles than Phong ones.
constexpr std::size_t record_bytes(int planes, bool curved = false) {
  return sizeof(RasterRecord) + 2 * sizeof(std::uint32_t) +
         (planes > 0 ? sizeof(float) * (2 + 3 * std::size_t(planes)) : 0) +
         (planes == ShadeStore::kPlanes ? 2 * sizeof(float) : 0) +
         (curved ? sizeof(float) * std::size_t(ShadeStore::kCurvedFields + ShadeStore::kPatchFloats) : 0);
}
// The attribute planes a shading mode interpolates: flat none, Gouraud I/z, Phong and
// curved n/z.
constexpr int attribute_planes(Shading shading) {
  return shading == Shading::phong || shading == Shading::curved ? ShadeStore::kPlanes
         : shading == Shading::gouraud                           ? 1
                                                                 : 0;
}
// The most any mode costs (curved: 244 bytes).
constexpr std::size_t kTriangleRecordBytes = record_bytes(ShadeStore::kPlanes, true);
static_assert(record_bytes(ShadeStore::kPlanes) == 140 && kTriangleRecordBytes == 244);

}  // namespace facet::pipeline
