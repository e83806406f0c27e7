// The tile kernel, written once over a lane layout `Ops` (see simd/ops.hpp) and
// instantiated per ISA by kernels/kernels_<isa>.cpp. Include only from those files.
//
// Exact 32-bit edge stepping: with pixel centers on the 256-subpixel grid, moving one
// pixel changes E by 256 a (or 256 b), so inside a rectangle E(i, j) = 256 (q + a i + b j)
// + r with E_c = E at its first pixel center, q = floor(E_c / 256) and r = E_c - 256 q in
// [0, 256). Hence E >= 0 iff q + a i + b j >= 0. We only step edges that change sign over
// the (triangle bbox ∩ tile) rectangle; elsewhere the sign is constant and decided once
// from the rectangle's corners in 64 bits (trivial accept: the edge is dropped; trivial
// reject: the triangle is skipped). For an edge that changes sign over a rectangle at most
// 64 pixels wide, |q + a i + b j| <= 64 (|a| + |b|) < 2^30, since the guard band bounds
// |a|, |b| < 2^23: every intermediate fits int32.
//
// Four ways through a rectangle, all giving the same pixels: a rectangle inside one vector
// (rasterize_one_vector); every edge accepted (inside a big triangle): depth test only; a
// rectangle of at least kBlockMinPixels: the block level (rasterize_blocks: blocks
// rejected, accepted or tested per pixel); otherwise per pixel row by row (a rectangle of
// at most two vectors by fewer than kBranchlessRows rows without branches on coverage).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "shading/illuminate.hpp"
#include "simd/isa_namespace.hpp"
#include "simd/ops.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {
inline namespace FACET_ISA {

template <class Ops>
struct TileKernelImpl {
  using F = typename Ops::F;
  using I = typename Ops::I;
  static constexpr int W = Ops::lanes;
  static constexpr int T = kTileSize;
  static constexpr std::uint32_t kNone = TileScratch::kNoWinner;

  // RGBA8 from the material color (packed, alpha 255) and the illumination. The rounding
  // c I + 0.5 is left unfused on purpose: as Ops::fma it gives the same colors, but Phong's
  // pass 2 measured ~25% slower on AVX-512 (docs/design.md section 10).
  static I shade(I rgba, F intensity) {
    auto channel = [&](I c) {
      const F v = Ops::floor(Ops::to_float(c & I(255)) * intensity + F(0.5f));
      return Ops::to_int(Ops::min(v, F(255.0f)));
    };
    return channel(rgba) | (channel(rgba >> 8) << 8) | (channel(rgba >> 16) << 16) |
           I(std::int32_t(0xff000000u));
  }

  // The tile's pixels of the caller's views to the background (alpha 0) and id 0.
  static void clear_view(const TileFrame& f, int ox, int oy, int w, int h) {
    for (int j = 0; j < h; ++j) {
      auto* row = reinterpret_cast<std::uint32_t*>(f.color + (oy + j) * f.color_pitch) + ox;
      for (int i = 0; i < w; ++i) row[i] = f.background;
      if (f.ids) std::memset(f.ids + (oy + j) * f.ids_pitch + ox, 0, sizeof(std::uint32_t) * std::size_t(w));
    }
  }

  // Both passes with the scratch on the stack (80 KiB, no allocation): the renderer's entry.
  // Q is the shading quality (facet/quality.hpp): pass 2 only, one build per setting.
  // K: the frame's light key (shading/light_key.hpp), pass 2 only.
  template <ShadingQuality Q, simd::LightKey K = simd::kGeneralLightKey>
  static void run(const TileFrame& f, int tile, TileCounts& counts) {
    TileScratch scratch;
    rasterize(f, tile, scratch);
    counts += scratch.counts;
    shade_tile<Q, K>(f, tile, scratch, counts);
  }

  // Smallest (triangle, tile) rectangle, in pixels, that takes the block level. With up to
  // 4 lanes a rejected block skips 64 (16) per-pixel iterations, a small gain from 1024
  // pixels on; with 16 lanes a vector's edge test is 4 instructions next to the depth and
  // winner work, and no threshold measured faster than none, so 16 lanes, and 8 with them
  // (not measured on their own), take it for whole 64x64 rectangles only
  // (docs/performance.md, "Block level threshold").
  static constexpr int kBlockMinPixels = W <= 4 ? 1024 : T * T;
  // Rectangles at most two vectors wide and shorter than this take the row path without
  // its per-vector skips (rasterize_rectangle): taller ones are big enough triangles that
  // half their box's vectors are empty, and the skips pay.
  static constexpr int kBranchlessRows = 16;

  // Pass 1: coverage and depth, triangles in submission order, and the winners' attribute
  // planes (as many as the shading mode reads: flat pays nothing).
  static void rasterize(const TileFrame& f, int tile, TileScratch& s) {
    switch (f.shading) {
      case Shading::gouraud: return rasterize_planes<1>(f, tile, s);
      case Shading::phong:
      case Shading::curved: return rasterize_planes<3>(f, tile, s);
      default: return rasterize_planes<0>(f, tile, s);
    }
  }

  // The tile's first pixel (ox, oy) in the frame and its size, cut at the frame's edge.
  struct TilePlace {
    int ox, oy, w, h;
  };

  // What pass 1 holds fixed over a tile's triangles: where the tile is, its 1/z as int32
  // bits (1/z > 0: float order == int order of the bits), its winner rows, the lane index.
  struct TileTargets {
    TilePlace at;
    std::int32_t* depth_bits;
    std::uint32_t* winner;
    I lane;
    F lane_f;
    float* block_far;  // the blocks' depth bounds (rasterize_blocks); nullptr: SkipSettings::block_depth off
  };

  // A triangle's box cut to the tile, in tile pixels: [x0, x1] x [y0, y1]; xs is x0 rounded
  // down to a whole vector, where the rectangle's rows of vectors start.
  struct Rect {
    int x0, x1, y0, y1, xs;
    bool empty() const { return x0 > x1 || y0 > y1; }
  };

  // The three edges over a Rect (header comment): reject, the triangle misses it; or per
  // edge the int32 terms of e(i, j) = q + a i + b j counted from (xs, y0): ea = a, eb = b,
  // eq = q, all three 0 for an edge that accepts the whole rectangle. Not set on reject.
  struct Edges {
    bool reject;
    std::int32_t ea[3], eb[3], eq[3];
    bool all_accepted() const { return (ea[0] | eb[0] | ea[1] | eb[1] | ea[2] | eb[2]) == 0; }
  };

  // Its steps below are forced inline: they share the per-triangle loop's registers. The
  // structs the steps return (at, box, ed) are not const locals: GCC 12 does not split into
  // registers a const local that an inlined call builds in place (SRA: "a store to a
  // read-only decl"), so it stays in memory, and a box in memory loses its bounds
  // (x1, y1 <= 63) by the block level, which then does not unroll its row loops.
  //
  // On the tile's first touch in the frame its depth is cleared at once, and its color and
  // ids at the end of the pass (pass 1 does not read them), unless a triangle covered the
  // whole tile (SkipSettings::covered_clear): then every pixel has a winner of this pass,
  // since the tile's 1/z started at 0 and a covering triangle's 1/z > 0 passes wherever
  // nothing nearer came first, and pass 2 writes every pixel.
  template <int kPlanes>
  static void rasterize_planes(const TileFrame& f, int tile, TileScratch& s) {
    TilePlace at = tile_origin_and_size(f, tile);
    float* depth = s.depth = f.depth_in_scratch ? s.own_depth : f.depth + std::size_t(tile) * T * T;
    TileCounts& tc = s.counts;
    tc = TileCounts{};
    const bool fresh = f.tile_epoch[tile] != f.epoch;
    if (fresh || f.depth_in_scratch) {
      std::memset(depth, 0, sizeof(float) * T * T);
      if (f.tile_far) f.tile_far[tile] = 0.0f;
      f.tile_epoch[tile] = f.epoch;
    }
    int cx0 = T, cx1 = -1, cy0 = T, cy1 = -1;  // rectangle of possibly changed pixels
    s.cx0 = cx0, s.cx1 = cx1, s.cy0 = cy0, s.cy1 = cy1;
    if (!f.bins->tile_empty(tile)) rasterize_bin<kPlanes>(f, tile, s, at, depth);
    if (fresh) {
      if (f.view_cleared || (f.covered_clear && tc.covered_whole)) tc.clear_skipped = 1;
      else clear_view(f, at.ox, at.oy, at.w, at.h);
    }
  }

  // 1/z bounds of a record's plane over a rectangle, widened to hold every value pass 1
  // stores there. Pass 1 stores float(fma(float(dx), i, float(z_row))) for i < 64 columns
  // from the rectangle's first vector, z_row the plane in double at that vector: each of
  // the three roundings moves the value by at most 2^-24 of |c| + |dx| (|x| + 64) + |dy| |y|
  // (x, y the offsets from the record's corner; |dx| 64 for float(dx) over 64 columns),
  // a fourth without FMA; 2^-18 of it is a bound with room to spare.
  struct ZRange {
    double lo, hi;
  };
  [[gnu::always_inline]] static double z_slack(const RasterRecord& r, double xa, double xb, double ya, double yb) {
    return (std::abs(r.inv_z_c) + std::abs(r.inv_z_dx) * (std::max(std::abs(xa), std::abs(xb)) + 2 * T) +
            std::abs(r.inv_z_dy) * std::max(std::abs(ya), std::abs(yb))) *
           0x1p-18;
  }
  [[gnu::always_inline]] static ZRange z_range(const RasterRecord& r, const TilePlace& at, const Rect& box) {
    const double xa = double(at.ox + box.x0 - r.x0) + 0.5, xb = double(at.ox + box.x1 - r.x0) + 0.5;
    const double ya = double(at.oy + box.y0 - r.y0) + 0.5, yb = double(at.oy + box.y1 - r.y0) + 0.5;
    const double dxa = r.inv_z_dx * xa, dxb = r.inv_z_dx * xb, dya = r.inv_z_dy * ya, dyb = r.inv_z_dy * yb;
    const double slack = z_slack(r, xa, xb, ya, yb);
    return {r.inv_z_c + std::min(dxa, dxb) + std::min(dya, dyb) - slack,
            r.inv_z_c + std::max(dxa, dxb) + std::max(dya, dyb) + slack};
  }

  // The bin's records in submission order. Hierarchical depth (TileFrame::tile_far): once
  // a triangle has covered the whole tile, every pixel's 1/z is at least that triangle's
  // smallest over the tile (ZRange::lo), and stays so (1/z only grows); a later record
  // whose largest 1/z over its rectangle (ZRange::hi) is at most that bound fails the
  // strict depth test at every pixel, so it is skipped before coverage: same pixels.
  //
  // Pass 1 starts at covered_start(): the records before it cannot win a pixel.
  template <int kPlanes>
  static void rasterize_bin(const TileFrame& f, int tile, TileScratch& s, TilePlace at, float* depth) {
    TileCounts& tc = s.counts;
    int cx0 = T, cx1 = -1, cy0 = T, cy1 = -1;
    float far = f.tile_far ? f.tile_far[tile] : 0.0f;
    const I lane = Ops::lane_index();
    // Block bounds live for one tile pass: 0 (no bound) at its start, whatever earlier
    // passes held; a bound is a lower bound of the depth buffer, which only grows.
    // [kBlocks]: the largest bound set, 0 while no block has one.
    float block_far[kBlocks + 1];
    if (f.block_depth) std::fill(block_far, block_far + kBlocks + 1, 0.0f);
    TileTargets tt{at, reinterpret_cast<std::int32_t*>(depth), s.winner, lane, Ops::to_float(lane),
                   f.block_depth ? block_far : nullptr};

    const BinStart start = covered_start(f, tile, at);
    tc.dropped += start.dropped;
    for (std::uint32_t b = start.block; b != TileBins::kNone; b = f.bins->block(b).next) {
      const BinBlock& block = f.bins->block(b);
      for (std::uint32_t e = b == start.block ? start.entry : 0; e < block.count; ++e) {
        const std::uint32_t t = block.entry[e];
        if (kRecordPrefetch > 0 && e + kRecordPrefetch < block.count) {
          prefetch_record<kPlanes>(f, block.entry[e + kRecordPrefetch]);
        }
        const RasterRecord& r = f.raster[t];
        Rect box = clip_to_tile(r, at);
        if (box.empty()) {
          ++tc.pairs_out;
          continue;
        }
        // A curved frame's sphere patch: its sphere first, then (front faces) its mesh,
        // which wins only the pixels its chord holds nearer (none on a convex patch whose
        // corners lie on the sphere: the chord is inside it).
        if constexpr (kPlanes == ShadeStore::kPlanes) {
          if (f.store.patch) {
            const float* pb = f.store.patch_block(t);
            if (pb[ShadeStore::kPatchQ] > 0.0f) {
              // Behind the tile's bound (its nearest point is): nothing, as for a triangle.
              if (!(far > 0.0f && pb[ShadeStore::kPatchMaxInvZ] <= far)) {
                reset_winner_rows(tt.winner, box, cy0, cy1);
                cx0 = std::min(cx0, box.x0);
                cx1 = std::max(cx1, box.x1);
                tc.depth_rejected += rasterize_patch(f, s, t, pb, tt, box);
              }
              // The mesh only over the triangle's own box.
              std::int16_t mb[4];
              std::memcpy(mb, pb + ShadeStore::kPatchMeshBox, sizeof mb);
              box.x0 = std::max(box.x0, mb[0] - at.ox), box.x1 = std::min(box.x1, mb[2] - at.ox);
              box.y0 = std::max(box.y0, mb[1] - at.oy), box.y1 = std::min(box.y1, mb[3] - at.oy);
              box.xs = box.x0 & ~(W - 1);
              if (box.empty()) {
                ++tc.pairs_out;
                continue;
              }
            }
          }
        }
        Edges ed = classify_edges(r, at, box);
        if (ed.reject) {
          ++tc.pairs_out;
          continue;
        }
        const bool accepted = ed.all_accepted();
        const bool whole = accepted && box.x0 == 0 && box.y0 == 0 && box.x1 == at.w - 1 && box.y1 == at.h - 1;
        tc.covered_whole |= std::uint32_t(whole);
        // The plane's range over the box, once: the test below reads hi, a whole cover lo.
        const bool ranged = far > 0.0f || (whole && f.tile_far);
        const ZRange zr = ranged ? z_range(r, at, box) : ZRange{0.0, 0.0};
        if (far > 0.0f && zr.hi <= double(far)) {
          ++tc.depth_culled;
          continue;
        }
        ++(accepted ? tc.pairs_whole : tc.pairs_partial);
        reset_winner_rows(tt.winner, box, cy0, cy1);
        cx0 = std::min(cx0, box.x0);
        cx1 = std::max(cx1, box.x1);
        rasterize_rectangle<kPlanes>(f, s, t, r, tt, box, ed);
        if (whole && f.tile_far) {
          // Rounded down to float: (1 - 2^-20) lo is at least 2^-24 of it below lo.
          const double lo = zr.lo * (1.0 - 0x1p-20);
          if (lo > double(far)) far = float(lo);
        }
      }
    }
    if (f.tile_far) f.tile_far[tile] = far;
    s.cx0 = cx0, s.cx1 = cx1, s.cy0 = cy0, s.cy1 = cy1;
  }

  // Where pass 1 starts in a tile's bin (SkipSettings::covered_drop): at the last record k
  // that covers the whole tile, when its smallest 1/z over the tile (ZRange::lo) is above
  // the largest (ZRange::hi) of every earlier record whose edges do not reject the tile.
  // Then at every pixel k's stored 1/z is strictly above every earlier record's, so with
  // the strict depth test the pixel ends as it would have with them: k (or a later record)
  // wins wherever it beats what the tile held before the pass, and where the tile's older
  // depth (an earlier flush's) is at least k's, that depth wins either way, ties included,
  // being earlier than all of them. The earlier records are skipped whole (`dropped`).
  // Only the last covering record is tried: the scan stops at the first earlier record
  // that is not behind it, at once when the bin runs front to back (the nearest first),
  // where trying every covering record cost a scan of the whole bin for nothing
  // (bench_skips: 0.85x at 64 layers). A first look at the records' boxes finds it, in
  // bins where binning saw a box that may cover the tile.
  struct BinStart {
    std::uint32_t block, entry;
    std::uint64_t dropped;
  };
  static BinStart covered_start(const TileFrame& f, int tile, const TilePlace& at) {
    const std::uint32_t head = f.bins->head(tile);
    const BinStart none{head, 0, 0};
    if (!f.covered_drop) return none;
    // No record's box covers the tile (binning's superset, BinBlock::may_cover): nothing to
    // find, and the records' boxes are not read.
    std::uint32_t may_cover = 0;
    for (std::uint32_t b = head; b != TileBins::kNone; b = f.bins->block(b).next)
      may_cover |= f.bins->block(b).may_cover;
    if (may_cover == 0) return none;
    // The last two records whose boxes cover the tile (a quad's two triangles both have
    // such boxes, and either may be the one that covers it), the first record excepted.
    BinStart last[2] = {none, none};
    std::uint64_t n = 0;
    for (std::uint32_t b = head; b != TileBins::kNone; b = f.bins->block(b).next) {
      const BinBlock& block = f.bins->block(b);
      for (std::uint32_t e = 0; e < block.count; ++e, ++n) {
        const RasterRecord& r = f.raster[block.entry[e]];
        if (n > 0 && r.x0 <= at.ox && r.y0 <= at.oy && r.x1 >= at.ox + at.w - 1 && r.y1 >= at.oy + at.h - 1) {
          last[0] = last[1];
          last[1] = {b, e, n};
        }
      }
    }
    const Rect tile_box{0, at.w - 1, 0, at.h - 1, 0};
    BinStart k = none;
    for (int c = 1; c >= 0 && k.dropped == 0; --c) {
      if (last[c].dropped == 0) continue;
      const RasterRecord& r = f.raster[f.bins->block(last[c].block).entry[last[c].entry]];
      const Edges ed = classify_edges(r, at, tile_box);
      if (!ed.reject && ed.all_accepted()) k = last[c];
    }
    if (k.dropped == 0) return none;
    const double lo = z_range(f.raster[f.bins->block(k.block).entry[k.entry]], at, tile_box).lo;
    n = 0;
    for (std::uint32_t b = head; n < k.dropped; b = f.bins->block(b).next) {
      const BinBlock& block = f.bins->block(b);
      for (std::uint32_t e = 0; e < block.count && n < k.dropped; ++e, ++n) {
        const RasterRecord& r = f.raster[block.entry[e]];
        const Rect box = clip_to_tile(r, at);
        if (box.empty() || z_range(r, at, box).hi < lo) continue;
        if (!classify_edges(r, at, box).reject) return none;  // not behind k: it may win a pixel
      }
    }
    return k;
  }

  [[gnu::always_inline]] static TilePlace tile_origin_and_size(const TileFrame& f, int tile) {
    const int ox = (tile % f.tiles_x) * T, oy = (tile / f.tiles_x) * T;
    return {ox, oy, std::min(T, f.width - ox), std::min(T, f.height - oy)};
  }

  // Record t's cache lines, kRecordPrefetch entries before its turn: all lines of the
  // 80-byte RasterRecord and, with planes, of its plane block (reference point and
  // coefficients side by side: one or two lines), which every triangle that is not rejected
  // reads, covered or occluded. A tile's records are scattered over the store (strips of a
  // mesh), and on fine meshes most are cache misses (docs/performance.md, "Record prefetch").
  static constexpr std::uint32_t kRecordPrefetch = 4;

  template <int kPlanes>
  [[gnu::always_inline]] static void prefetch_record(const TileFrame& f, std::uint32_t t) {
    const char* p = reinterpret_cast<const char*>(f.raster + t);
    __builtin_prefetch(p);
    __builtin_prefetch(p + sizeof(RasterRecord) - 1);
    __builtin_prefetch(p + 64);
    if constexpr (kPlanes > 0) {
      const float* pb = f.store.plane_block(t);
      __builtin_prefetch(pb);
      __builtin_prefetch(pb + 2 + 3 * kPlanes - 1);
    }
  }

  [[gnu::always_inline]] static Rect clip_to_tile(const RasterRecord& r, const TilePlace& at) {
    const int x0 = std::max(r.x0 - at.ox, 0), x1 = std::min(r.x1 - at.ox, at.w - 1);
    const int y0 = std::max(r.y0 - at.oy, 0), y1 = std::min(r.y1 - at.oy, at.h - 1);
    return {x0, x1, y0, y1, x0 & ~(W - 1)};
  }

  // Each edge's sign over the rectangle from its corners, in 64 bits (header comment).
  [[gnu::always_inline]] static Edges classify_edges(const RasterRecord& r, const TilePlace& at, const Rect& box) {
    const int ox = at.ox, oy = at.oy;
    const std::int64_t X0 = std::int64_t(ox + box.x0) * kSubpixelScale + kSubpixelScale / 2;
    const std::int64_t X1 = std::int64_t(ox + box.x1) * kSubpixelScale + kSubpixelScale / 2;
    const std::int64_t Xs = std::int64_t(ox + box.xs) * kSubpixelScale + kSubpixelScale / 2;
    const std::int64_t Y0 = std::int64_t(oy + box.y0) * kSubpixelScale + kSubpixelScale / 2;
    const std::int64_t Y1 = std::int64_t(oy + box.y1) * kSubpixelScale + kSubpixelScale / 2;
    Edges ed;
    ed.reject = false;
    for (int k = 0; k < 3; ++k) {
      const EdgeSetup& es = r.edge[k];
      const std::int64_t lo = es.c + (es.a >= 0 ? es.a * X0 : es.a * X1) + (es.b >= 0 ? es.b * Y0 : es.b * Y1);
      const std::int64_t hi = es.c + (es.a >= 0 ? es.a * X1 : es.a * X0) + (es.b >= 0 ? es.b * Y1 : es.b * Y0);
      if (hi < 0) { ed.reject = true; break; }
      if (lo >= 0) { ed.ea[k] = ed.eb[k] = ed.eq[k] = 0; continue; }
      ed.ea[k] = es.a;
      ed.eb[k] = es.b;
      ed.eq[k] = std::int32_t((es.c + es.a * Xs + es.b * Y0) >> kSubpixelBits);
    }
    return ed;
  }

  // Winner rows are reset to kNone lazily, as triangles reach them: rows [cy0, cy1] hold
  // this pass's winners (cy1 < 0: no rows yet). Grows them to the box's rows, resetting
  // the rows it adds.
  [[gnu::always_inline]] static void reset_winner_rows(std::uint32_t* winner, const Rect& box, int& cy0, int& cy1) {
    const int y0 = box.y0, y1 = box.y1;
    if (cy1 < 0) {
      std::memset(winner + y0 * T, 0xff, sizeof(std::uint32_t) * T * std::size_t(y1 - y0 + 1));
      cy0 = y0;
      cy1 = y1;
    } else {
      if (y0 < cy0) std::memset(winner + y0 * T, 0xff, sizeof(std::uint32_t) * T * std::size_t(cy0 - y0));
      if (y1 > cy1) std::memset(winner + (cy1 + 1) * T, 0xff, sizeof(std::uint32_t) * T * std::size_t(y1 - cy1));
      cy0 = std::min(cy0, y0);
      cy1 = std::max(cy1, y1);
    }
  }

  // One triangle's rectangle, by one of the ways of the header comment (the same pixels
  // from each): inside one vector, every edge accepted, the block level, or per pixel.
  template <int kPlanes>
  [[gnu::always_inline]] static void rasterize_rectangle(const TileFrame& f, TileScratch& s, std::uint32_t t,
                                                         const RasterRecord& r, const TileTargets& tt, const Rect& box,
                                                         const Edges& ed) {
    const int ox = tt.at.ox, oy = tt.at.oy, xs = box.xs;
    const int x0 = box.x0, x1 = box.x1, y0 = box.y0, y1 = box.y1;
    // 1/z at the row's first vector, in double (see RasterRecord): fused twice where the
    // ISA has FMA, unfused without (the project builds with -ffp-contract=off, so the
    // plain expression is never fused behind our back; docs/design.md section 10).
    auto row_z = [&](int j) {
      const double y = double(oy + j - r.y0) + 0.5, x = double(ox + xs - r.x0) + 0.5;
#if defined(__FMA__)
      return float(std::fma(r.inv_z_dx, x, std::fma(r.inv_z_dy, y, r.inv_z_c)));
#else
      return float(r.inv_z_c + r.inv_z_dy * y + r.inv_z_dx * x);
#endif
    };
    // SkipSettings::accepted_rectangle off: accepted edges (a = b = q = 0) are stepped too.
    // Once a block of the tile has a depth bound (BlockDepth), a rectangle inside all edges
    // takes the block level too, whatever its size, so that it skips the blocks behind
    // their bounds: a view-filling layer behind nearer triangles that cover no whole tile.
    const bool bounded = tt.block_far && tt.block_far[kBlocks] > 0.0f && f.block_level;
    const bool all_accepted = ed.all_accepted() && f.accepted_rectangle && !bounded;
    TileCounts& tc = s.counts;
    // Rectangles inside one vector with a stepped edge take the short path; accepted ones
    // (rare there) keep the span path, which gives the same bits.
    if (x1 < xs + W && !all_accepted) {
      tc.depth_rejected += rasterize_one_vector<kPlanes>(f, s, t, ed.ea, ed.eb, ed.eq, ox, oy, xs, x0, x1, y0, y1,
                                                         tt.lane, tt.lane_f, float(r.inv_z_dx), row_z, tt.depth_bits,
                                                         tt.winner);
      return;
    }
    Span<kPlanes> sp = make_span<kPlanes>(f, s, t, r, tt, box, ed);
    std::uint32_t rejected = 0;
    if (all_accepted) {
      // Every edge accepted over the whole rectangle (inside a big triangle): depth only.
      for (int j = y0; j <= y1; ++j) rejected += sp.template row<false>(j, xs, x1, row_z(j));
    } else if (f.block_level && ((x1 - x0 + 1) * (y1 - y0 + 1) >= kBlockMinPixels || (bounded && ed.all_accepted()))) {
      rejected += rasterize_blocks(sp, x0, x1, y0, y1, row_z, tc, BlockDepth::of(r, tt));
    } else if (x1 - xs < 2 * W && y1 - y0 < kBranchlessRows) {
      // Small rectangles: every vector of the box is tested and stored, without the
      // skips of empty and hidden vectors, whose branches on coverage mispredict on
      // triangles a few vectors in size (docs/performance.md, "Branchless small spans").
      for (int j = y0; j <= y1; ++j) rejected += sp.template row<true, true, false>(j, xs, x1, row_z(j));
    } else {
      for (int j = y0; j <= y1; ++j) rejected += sp.template row<true>(j, xs, x1, row_z(j));
    }
    tc.depth_rejected += rejected;
  }

  // Plane 0's value at a pixel a sphere patch won: -FLT_MAX, which no n/z reaches.
  static constexpr std::int32_t kOnSphereBits = std::int32_t(0xff7fffffu);

  // A sphere patch over a rectangle (docs/design.md section 2, "Sphere patches"). Per
  // pixel, the view ray t D, D = (x', y', 1) (the pixel's viewport point, as pass 2 finds
  // it), enters the sphere |X - c|^2 = r^2 at 1/t = (b + sqrt(b^2 - a q)) / q, with
  // b = D.c, a = |D|^2, q = |c|^2 - r^2 > 0 (Vieta: the entry root q / (b + sqrt(...)),
  // no cancellation and no divide); the pixel is the patch's where the ray meets the sphere
  // in front (b > 0) and the entry X = D / iz lies inside the cone's three sides,
  // m_k.(X - c) >= -1e-4 r, i.e. m_k.D - d_k iz >= 0 (iz > 0). Then the depth test, the
  // winner, and instead of Phong's planes the mark kOnSphereBits in plane 0 (planes 1 and
  // 2 are not written: pass 2 reads no arithmetic from them there): pass 2 lights the
  // pixel at P = D / iz itself, on the sphere. Returns the covered pixels that failed the
  // depth test.
  static std::uint32_t rasterize_patch(const TileFrame& f, TileScratch& s, std::uint32_t t, const float* pb,
                                       const TileTargets& tt, const Rect& box) {
    const int ox = tt.at.ox, oy = tt.at.oy;
    const F cx(pb[ShadeStore::kPatchC]), cy(pb[ShadeStore::kPatchC + 1]), cz(pb[ShadeStore::kPatchC + 2]);
    const F q(pb[ShadeStore::kPatchQ]), inv_q(pb[ShadeStore::kPatchInvQ]);
    F mx[3], my[3], mz[3], md[3];
    for (int k = 0; k < 3; ++k) {
      const float* side = pb + ShadeStore::patch_side(k);
      mx[k] = F(side[0]), my[k] = F(side[1]), mz[k] = F(side[2]), md[k] = F(side[3]);
    }
    const float inv_h = 1.0f / float(f.frame_height);
    const F x_bias(0.5f - 0.5f * float(f.frame_width)), inv_hv(inv_h), step(float(W) * inv_h);
    const I lo(box.x0), hi(box.x1), id = I(std::int32_t(t));
    std::uint32_t rejected = 0;
    for (int j = box.y0; j <= box.y1; ++j) {
      const F y((0.5f * float(f.frame_height) - 0.5f - float(f.frame_y + oy + j)) * inv_h);
      const F b_y = Ops::fma(cy, y, cz), a_y = Ops::fma(y, y, F(1.0f));
      F side_y[3];
      for (int k = 0; k < 3; ++k) side_y[k] = Ops::fma(my[k], y, mz[k]);
      std::int32_t* drow = tt.depth_bits + j * T;
      std::uint32_t* wrow = tt.winner + j * T;
      F x = (Ops::to_float(I(f.frame_x + ox + box.xs) + tt.lane) + x_bias) * inv_hv;
      for (int i = box.xs; i <= box.x1; i += W, x = x + step) {
        const I col = I(i) + tt.lane;
        const F b = Ops::fma(cx, x, b_y), a = Ops::fma(x, x, a_y);
        const F disc = Ops::fnma(a, q, b * b);
        // sqrt(disc) as disc / sqrt(disc), the estimate and a Newton step (about 22 bits,
        // against the IEEE root's slower issue on every ISA); 2^-100 keeps it finite at 0.
        const F dm = Ops::max(disc, F(0x1p-100f));
        const F iz = Ops::fma(dm, Ops::rsqrt(dm), b) * inv_q;
        auto cover = (col >= lo) & (hi >= col) & Ops::int_mask((disc >= F(0.0f)) & (b > F(0.0f)));
        for (int k = 0; k < 3; ++k)
          cover = cover & Ops::int_mask(Ops::fnma(md[k], iz, Ops::fma(mx[k], x, side_y[k])) >= F(0.0f));
        // No branch on `cover`: it is data-dependent, and the stores below are masked.
        const I zb = Ops::as_int(iz);
        const I d = Ops::load(drow + i);
        const auto pass = cover & (zb > d);
        rejected += std::uint32_t(Ops::count(cover) - Ops::count(pass));
        Ops::store(drow + i, Ops::select(pass, zb, d));
        Ops::store(wrow + i, Ops::select(pass, id, Ops::load(wrow + i)));
        float* mark = s.plane[0] + j * T + i;
        Ops::store(mark, Ops::as_float(Ops::select(pass, I(kOnSphereBits), Ops::as_int(Ops::load(mark)))));
      }
    }
    return rejected;
  }

  // A rectangle inside one vector (x0..x1 within [xs, xs + W)): most records of a finely
  // tessellated mesh (spheres divs 700: 1-4 pixels). The same arithmetic as Span::row at
  // its first vector (di = 0), without building a Span, and with what does not change down
  // the column set up once: the column mask, the edge values stepped by b per row (the
  // same wrapping int32 sums as q + b dj + a lane), the planes' fma(dx, X, c) (X is the
  // same in every row).
  // Returns the covered pixels that failed the depth test.
  template <int kPlanes, class RowZ>
  static std::uint32_t rasterize_one_vector(const TileFrame& f, TileScratch& s, std::uint32_t t, const std::int32_t (&ea)[3],
                                   const std::int32_t (&eb)[3], const std::int32_t (&eq)[3], int ox, int oy, int xs,
                                   int x0, int x1, int y0, int y1, I lane, F lane_f, float inv_z_dx, const RowZ& row_z,
                                   std::int32_t* depth_bits, std::uint32_t* winner) {
    const I col = I(xs) + lane;
    const auto cols = (col >= I(x0)) & (I(x1) >= col);
    I e0 = I(eq[0]) + I(ea[0]) * lane, e1 = I(eq[1]) + I(ea[1]) * lane, e2 = I(eq[2]) + I(ea[2]) * lane;
    const I b0(eb[0]), b1(eb[1]), b2(eb[2]), id = I(std::int32_t(t));
    const F dz(inv_z_dx), zx = lane_f + F(0.0f);
    constexpr int P = kPlanes > 0 ? kPlanes : 1;
    [[maybe_unused]] F ry(0.0f), pdy[P], pcx[P];
    [[maybe_unused]] float* pcol[P] = {};
    if constexpr (kPlanes > 0) {
      const float* pb = f.store.plane_block(t);
      const F X = Ops::to_float(I(ox + xs) + lane) + F(0.5f) - F(pb[ShadeStore::kRefX]);
      ry = F(pb[ShadeStore::kRefY]);
      for (int k = 0; k < kPlanes; ++k) {
        pdy[k] = F(pb[ShadeStore::plane_c(k) + 2]);
        pcx[k] = Ops::fma(F(pb[ShadeStore::plane_c(k) + 1]), X, F(pb[ShadeStore::plane_c(k)]));
        pcol[k] = s.plane[k] + xs;
      }
    }
    std::int32_t* dp = depth_bits + y0 * T + xs;
    std::uint32_t* wp = winner + y0 * T + xs;
    std::uint32_t rejected = 0;
    for (int j = y0; j <= y1; ++j, dp += T, wp += T) {
      const auto inside = ((e0 | e1 | e2) >= I(0)) & cols;
      e0 = e0 + b0, e1 = e1 + b1, e2 = e2 + b2;
      if (!Ops::any(inside)) continue;
      // Fused, as Span::row computes it, so that both paths give the same bits.
      const F z = Ops::fma(dz, zx, F(row_z(j)));
      const I zb = Ops::as_int(z);
      const I d = Ops::load(dp);
      const auto pass = inside & (zb > d);
      rejected += std::uint32_t(Ops::count(inside) - Ops::count(pass));
      if (!Ops::any(pass)) continue;  // hidden (a sphere patch's mesh behind its patch): no stores
      Ops::store(dp, Ops::select(pass, zb, d));
      Ops::store(wp, Ops::select(pass, id, Ops::load(wp)));
      if constexpr (kPlanes > 0) {
        const F Y = F(float(oy + j) + 0.5f) - ry;
        for (int k = 0; k < kPlanes; ++k) {
          float* pp = pcol[k] + j * T;
          const F v = Ops::fma(pdy[k], Y, pcx[k]);
          Ops::store(pp, Ops::as_float(Ops::select(pass, Ops::as_int(v), Ops::as_int(Ops::load(pp)))));
        }
      }
    }
    return rejected;
  }

  // Attribute planes of one triangle for pass 1 (kPlanes of them; none: no members).
  // No default member initializers: every member is assigned before use (make_span).
  template <int kPlanes>
  struct SpanPlanes {
    int ox, oy;
    float ref_x, ref_y;
    float pc[kPlanes], pdx[kPlanes], pdy[kPlanes];
    float* plane[kPlanes];
  };
  struct NoPlanes {};

  // One (triangle, tile) rectangle's stepped edges, the depth/winner targets and (kPlanes
  // > 0) the triangle's attribute planes with their per-pixel targets.
  // Plain values only (arrays copied, passed by value): no pointer into the caller's
  // locals, so the compiler can keep the caller's copy in registers.
  template <int kPlanes>
  struct Span {
    std::int32_t ea[3], eb[3], eq[3];
    I ea_lane[3];
    I lane, tri, col_lo, col_hi;
    F zdx, lane_f;
    int xs, y0;
    std::int32_t* depth_bits;
    std::uint32_t* winner;
    [[no_unique_address]] std::conditional_t<(kPlanes > 0), SpanPlanes<(kPlanes > 0 ? kPlanes : 1)>, NoPlanes> pl;

    // Vectors [i_begin, i_end] (i_begin - xs a multiple of W) of row j, whose first vector
    // (at xs) has 1/z `z_row`. kEdges false: every pixel of the span is known inside all
    // three edges (a trivially accepted block): the depth test only, no edge math.
    // kMasked false: every vector lies inside [x0, x1] as well (no column mask either).
    // kSkipEmpty false: no vector is skipped for covering no pixel or hiding all it covers
    // (its stores then write back what they read): no branch on coverage.
    // Returns the covered pixels that failed the depth test.
    template <bool kEdges, bool kMasked = true, bool kSkipEmpty = true>
    std::uint32_t row(int j, int i_begin, int i_end, float z_row) const {
      // Everything in locals first: the depth and winner stores are int32 stores, which
      // the compiler must otherwise assume may change this struct's ints and the edge
      // arrays it points to, and reload them after every store.
      const std::int32_t a0 = ea[0], a1 = ea[1], a2 = ea[2], x_first = xs;
      const I l0 = ea_lane[0], l1 = ea_lane[1], l2 = ea_lane[2], lanes = lane, lo = col_lo, hi = col_hi, id = tri;
      const F dz = zdx, lf = lane_f, zr(z_row);
      std::int32_t* const drow = depth_bits + j * T;
      std::uint32_t* const wrow = winner + j * T;
      std::int32_t r0 = 0, r1 = 0, r2 = 0;
      // The planes at the pixel centers: X = px + 0.5 - ref_x, Y = py + 0.5 - ref_y in
      // float, then fma(dy, Y, fma(dx, X, c)), fused on every ISA with FMA (the bits
      // tests/golden/fast_path.txt holds). The coefficients are the triangle's: broadcasts.
      [[maybe_unused]] F Y(0.0f), rx(0.0f), pc[kPlanes > 0 ? kPlanes : 1], pdx[kPlanes > 0 ? kPlanes : 1],
          pdy[kPlanes > 0 ? kPlanes : 1];
      [[maybe_unused]] std::int32_t px0 = 0;
      [[maybe_unused]] float* prow[kPlanes > 0 ? kPlanes : 1] = {};
      if constexpr (kPlanes > 0) {
        Y = F(float(pl.oy + j) + 0.5f) - F(pl.ref_y);
        rx = F(pl.ref_x);
        px0 = pl.ox;
        for (int k = 0; k < kPlanes; ++k) {
          pc[k] = F(pl.pc[k]);
          pdx[k] = F(pl.pdx[k]);
          pdy[k] = F(pl.pdy[k]);
          prow[k] = pl.plane[k] + j * T;
        }
      }
      if constexpr (kEdges) {
        const std::uint32_t dj = std::uint32_t(j - y0);
        r0 = std::int32_t(std::uint32_t(eq[0]) + std::uint32_t(eb[0]) * dj);
        r1 = std::int32_t(std::uint32_t(eq[1]) + std::uint32_t(eb[1]) * dj);
        r2 = std::int32_t(std::uint32_t(eq[2]) + std::uint32_t(eb[2]) * dj);
      }
      std::uint32_t rejected = 0;
      for (int i = i_begin; i <= i_end; i += W) {
        const std::int32_t di = i - x_first;
        const I col = I(i) + lanes;
        auto inside = (col >= lo) & (hi >= col);
        if constexpr (!kMasked) inside = decltype(inside)(true);
        if constexpr (kEdges) {
          const I e0 = I(std::int32_t(std::uint32_t(r0) + std::uint32_t(a0) * std::uint32_t(di))) + l0;
          const I e1 = I(std::int32_t(std::uint32_t(r1) + std::uint32_t(a1) * std::uint32_t(di))) + l1;
          const I e2 = I(std::int32_t(std::uint32_t(r2) + std::uint32_t(a2) * std::uint32_t(di))) + l2;
          inside = ((e0 | e1 | e2) >= I(0)) & inside;
          if (kSkipEmpty && !Ops::any(inside)) continue;
        }
        const F z = Ops::fma(dz, lf + F(float(di)), zr);
        const I zb = Ops::as_int(z);  // 1/z > 0: float order == int order of the bits
        std::int32_t* dp = drow + i;
        const I d = Ops::load(dp);
        const auto pass = inside & (zb > d);
        rejected += std::uint32_t(Ops::count(inside) - Ops::count(pass));
        if (kSkipEmpty && !Ops::any(pass)) continue;  // hidden (a sphere patch's mesh behind its patch): no stores
        Ops::store(dp, Ops::select(pass, zb, d));
        std::uint32_t* wp = wrow + i;
        Ops::store(wp, Ops::select(pass, id, Ops::load(wp)));
        if constexpr (kPlanes > 0) {
          const F X = Ops::to_float(I(px0 + i) + lanes) + F(0.5f) - rx;
          for (int k = 0; k < kPlanes; ++k) {
            float* pp = prow[k] + i;
            const F v = Ops::fma(pdy[k], Y, Ops::fma(pdx[k], X, pc[k]));
            // Selected as bits: the depth test's mask is an int32 lane mask.
            Ops::store(pp, Ops::as_float(Ops::select(pass, Ops::as_int(v), Ops::as_int(Ops::load(pp)))));
          }
        }
      }
      return rejected;
    }
  };

  // The Span of a triangle's rectangle for the row paths. Assigned member by member, never
  // brace-initialized: the braced aggregate form value-initializes the whole struct first
  // (GCC 12: a `rep stos` over its ~700 bytes with 16 lanes), about a fifth of pass 1 on
  // spheres divs 700 (docs/performance.md, "Span initialization").
  template <int kPlanes>
  [[gnu::always_inline]] static Span<kPlanes> make_span(const TileFrame& f, TileScratch& s, std::uint32_t t,
                                                        const RasterRecord& r, const TileTargets& tt, const Rect& box,
                                                        const Edges& ed) {
    Span<kPlanes> sp;
    for (int k = 0; k < 3; ++k) {
      sp.ea[k] = ed.ea[k];
      sp.eb[k] = ed.eb[k];
      sp.eq[k] = ed.eq[k];
      sp.ea_lane[k] = I(ed.ea[k]) * tt.lane;
    }
    sp.lane = tt.lane;
    sp.tri = I(std::int32_t(t));
    sp.col_lo = I(box.x0);
    sp.col_hi = I(box.x1);
    sp.zdx = F(float(r.inv_z_dx));
    sp.lane_f = tt.lane_f;
    sp.xs = box.xs;
    sp.y0 = box.y0;
    sp.depth_bits = tt.depth_bits;
    sp.winner = tt.winner;
    if constexpr (kPlanes > 0) {
      sp.pl.ox = tt.at.ox;
      sp.pl.oy = tt.at.oy;
      const float* pb = f.store.plane_block(t);
      sp.pl.ref_x = pb[ShadeStore::kRefX];
      sp.pl.ref_y = pb[ShadeStore::kRefY];
      for (int k = 0; k < kPlanes; ++k) {
        sp.pl.pc[k] = pb[ShadeStore::plane_c(k)];
        sp.pl.pdx[k] = pb[ShadeStore::plane_c(k) + 1];
        sp.pl.pdy[k] = pb[ShadeStore::plane_c(k) + 2];
        sp.pl.plane[k] = s.plane[k];
      }
    }
    return sp;
  }

  // The block level (hierarchical half-space test) over rectangle [x0, x1] x [y0, y1]:
  // blocks of kBlockH rows by kBlockW columns aligned to the tile (8x8, or one vector wide
  // when a vector has more than 8 lanes: a row of a block is then whole vectors). Each
  // stepped edge is classified over the block's part of the rectangle from its corners:
  // e(i, j) = q + a i + b j is linear, so its extremes are at corners, and E >= 0 iff
  // e >= 0 (header comment), so the classification is exact in the same int32 values the
  // per-pixel test uses (|e| < 2^30 inside the rectangle). Edges accepted over the whole
  // rectangle have a = b = q = 0: e = 0 accepts every block.
  static constexpr int kBlockH = 8;
  static constexpr int kBlockW = W > 8 ? W : 8;
  static constexpr int kBlocksX = T / kBlockW, kBlocks = kBlocksX * (T / kBlockH);

  // Hierarchical depth per block (SkipSettings::block_depth): far[block] is 0 or a lower
  // bound of every 1/z the block holds, set when the block level accepted the block whole
  // (all kBlockW x kBlockH pixels inside all three edges): each pixel then holds at least
  // the triangle's smallest 1/z over the block, as for the tile (rasterize_bin). A block
  // whose largest 1/z of the triangle is at most the bound fails the strict depth test at
  // every pixel and is skipped before its edges are classified. The plane's range over a
  // block is its value at the block's first pixel center (v) plus the fixed extremes of
  // dx i + dy j over the block's offsets, widened by the rectangle's ZRange slack, which
  // bounds pass 1's rounding at every pixel of the tile: 2 fmas a block, not a ZRange.
  struct BlockDepth {
    float* far;  // kBlocks bounds, then the largest of them; nullptr: off
    double v00, dx, dy, lo_off, hi_off, slack;
    [[gnu::always_inline]] static BlockDepth of(const RasterRecord& r, const TileTargets& tt) {
      BlockDepth bd{};
      bd.far = tt.block_far;
      if (!bd.far) return bd;
      // Offsets of the tile's first and last pixel centers from the record's corner.
      const double xa = double(tt.at.ox - r.x0) + 0.5, ya = double(tt.at.oy - r.y0) + 0.5;
      bd.dx = r.inv_z_dx, bd.dy = r.inv_z_dy;
      bd.v00 = r.inv_z_c + bd.dx * xa + bd.dy * ya;
      const double ex = bd.dx * (kBlockW - 1), ey = bd.dy * (kBlockH - 1);
      bd.lo_off = std::min(ex, 0.0) + std::min(ey, 0.0);
      bd.hi_off = std::max(ex, 0.0) + std::max(ey, 0.0);
      bd.slack = z_slack(r, xa, xa + (T - 1), ya, ya + (T - 1));  // z_range's, over the whole tile
      return bd;
    }
    double value(int bx, int by) const { return v00 + dx * bx + dy * by; }
  };

  // Returns the covered pixels that failed the depth test; counts the blocks in `tc`.
  template <class SpanT, class RowZ>
  static std::uint32_t rasterize_blocks(const SpanT sp, int x0, int x1, int y0, int y1, const RowZ& row_z,
                                        TileCounts& tc, const BlockDepth bd) {
    std::uint32_t rejected = 0, blocks_in = 0, blocks_out = 0, blocks_hidden = 0;
    float z_rows[T];
    for (int j = y0; j <= y1; ++j) z_rows[j] = row_z(j);
    for (int by = y0 & ~(kBlockH - 1); by <= y1; by += kBlockH) {
      const int j0 = std::max(by, y0), j1 = std::min(by + kBlockH - 1, y1);
      for (int bx = x0 & ~(kBlockW - 1); bx <= x1; bx += kBlockW) {
        const int i0 = std::max(bx, x0), i1 = std::min(bx + kBlockW - 1, x1);
        float* const block_far = bd.far ? bd.far + (by / kBlockH) * kBlocksX + bx / kBlockW : nullptr;
        if (block_far && *block_far > 0.0f && bd.value(bx, by) + bd.hi_off + bd.slack <= double(*block_far)) {
          ++blocks_hidden;
          continue;
        }
        bool accept = true, reject = false;
        for (int k = 0; k < 3; ++k) {
          const std::int32_t a = sp.ea[k], b = sp.eb[k];
          const std::uint32_t ilo = std::uint32_t(a >= 0 ? i0 - sp.xs : i1 - sp.xs);
          const std::uint32_t ihi = std::uint32_t(a >= 0 ? i1 - sp.xs : i0 - sp.xs);
          const std::uint32_t jlo = std::uint32_t(b >= 0 ? j0 - y0 : j1 - y0);
          const std::uint32_t jhi = std::uint32_t(b >= 0 ? j1 - y0 : j0 - y0);
          const std::int32_t lo = std::int32_t(std::uint32_t(sp.eq[k]) + std::uint32_t(a) * ilo + std::uint32_t(b) * jlo);
          const std::int32_t hi = std::int32_t(std::uint32_t(sp.eq[k]) + std::uint32_t(a) * ihi + std::uint32_t(b) * jhi);
          reject = reject || hi < 0;
          accept = accept && lo >= 0;
        }
        if (reject) {
          ++blocks_out;
          continue;
        }
        blocks_in += std::uint32_t(accept);
        const int ib = std::max(bx, sp.xs);  // first vector of the block inside the rectangle's vectors
        if (accept && ib == i0 && (i1 + 1 - ib) % W == 0) {
          for (int j = j0; j <= j1; ++j) rejected += sp.template row<false, false>(j, ib, i1, z_rows[j]);
        } else if (accept) {
          for (int j = j0; j <= j1; ++j) rejected += sp.template row<false>(j, ib, i1, z_rows[j]);
        } else {
          for (int j = j0; j <= j1; ++j) rejected += sp.template row<true>(j, ib, i1, z_rows[j]);
        }
        if (block_far && accept && i0 == bx && i1 == bx + kBlockW - 1 && j0 == by && j1 == by + kBlockH - 1) {
          // Rounded down to float as the tile's bound is (rasterize_bin).
          const double lo = (bd.value(bx, by) + bd.lo_off - bd.slack) * (1.0 - 0x1p-20);
          if (lo > double(*block_far)) *block_far = float(lo);
          bd.far[kBlocks] = std::max(bd.far[kBlocks], *block_far);
        }
      }
    }
    tc.blocks_accepted += blocks_in;
    tc.blocks_rejected += blocks_out;
    tc.blocks_depth_culled += blocks_hidden;
    return rejected;
  }

  // Curved shading (docs/design.md section 2): moves the chord point p = z d (d = (x', y', 1),
  // the pixel's view ray) to where the ray meets the triangle's sphere |X - c|^2 = r^2, and
  // n to that point's normal (X - c) / r. With w = p - c the ray p + s d meets it where
  //   a s^2 + 2 beta s + q = 0,  a = |d|^2, beta = d.w, q = |w|^2 - r^2,
  // whose roots are -h / a and -q / h with h = beta + sign(beta) sqrt(beta^2 - a q) (no
  // cancellation, Vieta's product q / a). A convex patch (r > 0) shows the ray's entry, the
  // smaller s; a concave one (r < 0, normals toward c) its exit. Lanes where the ray misses
  // the sphere or the hit lies more than the reach from the chord, s^2 a > reach^2, keep
  // p and n: plain Phong (a triangle that fell back has reach^2 = -1, so all its lanes).
  // `n` comes in as interpolated and leaves unit: Phong's normalization runs only when a
  // lane keeps it.
  template <ShadingQuality Q, class FloatMask>
  static void curve(const F d[3], F cx, F cy, F cz, F r2, F inv_r, F reach2, FloatMask on_sphere, F p[3], F n[3]) {
    const F w[3] = {p[0] - cx, p[1] - cy, p[2] - cz};
    const F a = simd::dot3<Ops>(d, d), beta = simd::dot3<Ops>(d, w), q = simd::dot3<Ops>(w, w) - r2;
    const F disc = beta * beta - a * q;
    const F root = Ops::sqrt(Ops::max(disc, F(0.0f)));
    const F h = Ops::select(F(0.0f) > beta, beta - root, beta + root);
    // One divide for both roots: -h / a = -h^2 / (a h), -q / h = -q a / (a h).
    const F inv_ah = F(1.0f) / (a * h);
    const F s1 = F(0.0f) - h * h * inv_ah, s2 = F(0.0f) - q * a * inv_ah;
    // Lanes a sphere patch won in pass 1 (`on_sphere`) hold their point on the sphere
    // already: s = 0, whatever rounding left of the root.
    const F s = Ops::select(on_sphere, F(0.0f), Ops::select(inv_r > F(0.0f), Ops::min(s1, s2), Ops::max(s1, s2)));
    // NaN s (h = 0: the chord point on the sphere and the ray tangent) fails the reach test.
    const auto take = ((disc >= F(0.0f)) & (reach2 >= s * s * a)) | on_sphere;
    F keep[3] = {n[0], n[1], n[2]};
    if (!Ops::all(take)) {
      const F inv_len = simd::inv_sqrt<Ops, Q.inv_sqrt>(simd::dot3<Ops>(keep, keep));
      for (auto& c : keep) c = c * inv_len;
    }
    for (int k = 0; k < 3; ++k) {
      const F hit = s * d[k];
      n[k] = Ops::select(take, (w[k] + hit) * inv_r, keep[k]);
      p[k] = Ops::select(take, p[k] + hit, p[k]);
    }
  }

  using IMask = decltype(I() == I());
  static constexpr int kTileShift = 6;  // T = 2^6
  static_assert(1 << kTileShift == T);

  // What pass 2 holds fixed over a tile: the frame's store and lights, where the tile is,
  // and the viewport mapping of its pixels.
  struct ShadeContext {
    ShadeStore s;  // by value: the pointers stay in registers
    const simd::LightSet* lights;
    Shading mode;
    bool any_directed;
    int frame_x_ox;  // the tile's first column in the frame
    // Viewport x', y' (docs/design.md section 1) from the pixel's frame coordinates and the
    // frame's size: a band's pixels get the whole frame's P.
    float inv_h, x_bias;
  };

  // Which triangles a vector's lanes fetch their fields from. With 16 lanes, at most two
  // under the valid lanes, those of the first and the last lane (a triangle's interior, a
  // silhouette against the background, one edge between two triangles), take two
  // broadcasts and a blend instead of a gather; with fewer lanes, one triangle under all
  // lanes takes a broadcast. Zen 4's 16-lane gathers are slow (a quarter of pass 2 on
  // `spheres`); with 8 lanes the two-triangle test measured no gain (docs/performance.md,
  // "Quality levels"). Lanes without a winner are not shaded, whatever they fetch, and a
  // valid lane's value is its winner's on every path: the same pixels as the gather.
  // `last`: the last lane's winner (a scalar load is cheaper than an extract).
  struct Fetch {
    I idx;
    IMask in_a;
    std::uint32_t ta, tb;
    bool broadcast;

    [[gnu::always_inline]] Fetch(I wv, IMask valid, int valid_lanes, std::uint32_t last)
        : idx(Ops::select(valid, wv, I(0))) {
      ta = std::uint32_t(Ops::first(wv));
      tb = ta;
      if constexpr (W == 16) {
        tb = last;
        if (ta == kNone) ta = tb;
        if (tb == kNone) tb = ta;
        // ta != tb: the two masks are disjoint, so their counts add up.
        const int in_ab = Ops::count(valid & (wv == I(std::int32_t(ta)))) +
                          (ta == tb ? 0 : Ops::count(valid & (wv == I(std::int32_t(tb)))));
        broadcast = in_ab == valid_lanes;
      } else {
        broadcast = Ops::all(wv == I(std::int32_t(ta)));
      }
      in_a = wv == I(std::int32_t(ta));  // read with 16 lanes only
    }
    template <class P>
    [[gnu::always_inline]] auto operator()(const P* p) const {
      using V = std::conditional_t<std::is_same_v<std::remove_cv_t<P>, float>, F, I>;
      if (broadcast) {
        if constexpr (W != 16) return V(p[ta]);
        else if constexpr (std::is_same_v<V, F>)
          return Ops::as_float(Ops::select(in_a, Ops::as_int(F(p[ta])), Ops::as_int(F(p[tb]))));
        else return Ops::select(in_a, I(p[ta]), I(p[tb]));
      }
      return V(Ops::gather(p, idx));
    }
  };

  // The illumination of Phong (and curved) lanes: P from 1/z (`iz`) at viewport
  // (view_x, view_y), the unit normal from the interpolated one (`n`, zero in lanes without
  // a winner), the lights (illuminate()). Q and K as in shade_tile.
  template <ShadingQuality Q, simd::LightKey K>
  [[gnu::always_inline]] static F phong_intensity(const ShadeContext& c, const Fetch& fetch,
                                                   IMask valid, F view_x, F view_y, F iz,
                                                   F n[3]) {
    constexpr bool kNeedP = K.points != 0 || K.specular;
    const ShadeStore& s = c.s;
    F p[3] = {F(0.0f), F(0.0f), F(0.0f)};
    if (kNeedP || c.mode == Shading::curved) {
      // Recip::estimate (the fastest levels): P scales uniformly with the estimate's
      // relative error r, so V's direction is exact and only the point lights' L
      // moves, by r |P| (include/facet/quality.hpp gives the image error).
      const F z = simd::recip<Ops, Q.recip>(iz);
      p[0] = view_x * z;
      p[1] = view_y * z;
      p[2] = z;
    }
    bool phong_normal = true;
    if (c.mode == Shading::curved) {
      // Every valid lane a pixel a sphere patch won (pass 1's mark): the sphere's
      // normal at P, no intersection. Otherwise curve(), unless every lane lies on
      // a triangle that fell back (reach^2 = -1): then the sphere and its five other
      // fetches are skipped, as curve() would keep every lane's Phong point and
      // normal, normalized by the same operations as below.
      const F mark = Ops::as_float(I(kOnSphereBits));
      const auto on_sphere = n[0] == mark;
      if (!Ops::any(Ops::int_mask(n[0] != mark) & valid)) {
        const F cc[3] = {fetch(s.curved_field(ShadeStore::kCx)), fetch(s.curved_field(ShadeStore::kCy)),
                         fetch(s.curved_field(ShadeStore::kCz))};
        const F inv_r = fetch(s.curved_field(ShadeStore::kInvR));
        for (int k = 0; k < 3; ++k) n[k] = (p[k] - cc[k]) * inv_r;
        phong_normal = false;
      } else {
        const F reach2 = fetch(s.curved_field(ShadeStore::kReach2));
        if (Ops::any(reach2 >= F(0.0f))) {
          const F d[3] = {view_x, view_y, F(1.0f)};
          curve<Q>(d, fetch(s.curved_field(ShadeStore::kCx)), fetch(s.curved_field(ShadeStore::kCy)),
                   fetch(s.curved_field(ShadeStore::kCz)), fetch(s.curved_field(ShadeStore::kR2)),
                   fetch(s.curved_field(ShadeStore::kInvR)), reach2, on_sphere, p, n);
          phong_normal = false;
        }
      }
    }
    if (phong_normal) {
      const F inv_len = simd::inv_sqrt<Ops, Q.inv_sqrt>(simd::dot3<Ops>(n, n));
      for (int k = 0; k < 3; ++k) n[k] = n[k] * inv_len;
    }
    F spec(-1.0f), cut(2.0f);
    bool specular = false;
    if constexpr (K.specular) {
      spec = fetch(s.specular);
      cut = fetch(s.specular_cut);
      specular = c.any_directed && Ops::any(valid & (Ops::as_int(spec) != Ops::as_int(F(-1.0f))));
    }
    return simd::illuminate<Ops, Q, K>(*c.lights, p, n, spec, cut, specular);
  }

  // Writes a vector of shaded pixels into the caller's views (valid lanes only).
  [[gnu::always_inline]] static void store_pixels(const TileFrame& f, std::uint32_t* color_row,
                                                  std::uint32_t* id_row, int i, int w,
                                                  IMask valid, I rgba, const Fetch& fetch) {
    if (i + W <= w) {
      Ops::store_where(color_row + i, valid, rgba);
      if (id_row) Ops::store_where(id_row + i, valid, fetch(f.store.id));
    } else {
      alignas(64) std::uint32_t c[W], v[W], id[W];
      Ops::store(c, rgba);
      Ops::store(v, Ops::select(valid, I(1), I(0)));
      Ops::store(id, fetch(f.store.id));
      for (int l = 0; l < w - i; ++l) {
        if (!v[l]) continue;
        color_row[i + l] = c[l];
        if (id_row) id_row[i + l] = id[l];
      }
    }
  }

  static ShadeContext shade_context(const TileFrame& f, int ox) {
    const simd::LightSet& lights = *f.lights;
    return {f.store,
            &lights,
            f.shading,
            lights.points + lights.directionals > 0,
            f.frame_x + ox,
            1.0f / float(f.frame_height),
            0.5f - 0.5f * float(f.frame_width)};
  }
  // The row's viewport y', once per row.
  static float view_y_of(const TileFrame& f, int py) {
    return (0.5f * float(f.frame_height) - 0.5f - float(f.frame_y + py)) * (1.0f / float(f.frame_height));
  }

  // The Phong (and curved) illumination of W pixels at frame column `px` and viewport
  // row `view_y`, lanes `valid` (their winners in `fetch`), `iz` their 1/z and `plane`
  // pass 1's planes there. Lanes without a winner hold whatever an earlier tile left in
  // the planes: zeroed, so that no arithmetic runs on stale bits (NaN, denormals).
  template <ShadingQuality Q, simd::LightKey K>
  [[gnu::always_inline]] static F light_pixels(const ShadeContext& c, const Fetch& fetch, IMask valid, F iz, I px,
                                                F view_y, const F plane[3]) {
    F n[3];
    for (int k = 0; k < 3; ++k) n[k] = Ops::as_float(Ops::select(valid, Ops::as_int(plane[k]), I(0)));
    const F view_x = (Ops::to_float(px) + F(c.x_bias)) * F(c.inv_h);
    return phong_intensity<Q, K>(c, fetch, valid, view_x, view_y, iz, n);
  }
  // The W pixels from (i, j) of the tile, their planes loaded from pass 1's scratch. Its
  // own body rather than a call of light_pixels: through the planes' array GCC 12 laid
  // out the standard level's pass 2 worse (bench_stages' tile stage 0.81x, same bits).
  template <ShadingQuality Q, simd::LightKey K>
  [[gnu::always_inline]] static F light_in_row(const ShadeContext& c, const TileScratch& scratch, const Fetch& fetch,
                                                IMask valid, F iz, I lane, int j, int i, float view_y) {
    auto plane = [&](int k) {
      return Ops::as_float(Ops::select(valid, Ops::as_int(Ops::load(scratch.plane[k] + j * T + i)), I(0)));
    };
    const F px = Ops::to_float(I(c.frame_x_ox + i) + lane);
    const F view_x = (px + F(c.x_bias)) * F(c.inv_h);
    F n[3] = {plane(0), plane(1), plane(2)};
    return phong_intensity<Q, K>(c, fetch, valid, view_x, F(view_y), iz, n);
  }

  // Pass 2: shade each pixel whose winner changed, once; write the caller's view. Q picks
  // Phong's approximations (the normal's 1/sqrt, and those of illuminate()) and its rate
  // (ShadingRate::coarse: shade_coarse). K is the frame's light key: the general key is the
  // general kernel; any other is a variant for Phong and curved frames (the kernel table
  // gives it to those only; flat and Gouraud pixels come out as the general kernel's) that
  // leaves out what its frame cannot need: with no point light and no specular term, P
  // (and 1/iz) is never recovered (curved frames always recover it); with no directed light
  // at all, neither is the normal (the pixel is ambient); without a specular material, the
  // exponent and cut are never gathered. The same bits as the general kernel
  // (tests/test_frame_kernels.cpp).
  template <ShadingQuality Q, simd::LightKey K = simd::kGeneralLightKey>
  static void shade_tile(const TileFrame& f, int tile, const TileScratch& scratch, TileCounts& counts) {
    constexpr bool kDirected = K.points != 0 || K.directionals != 0;
    // The mode stays a run-time value in the variants too, although they draw Phong only:
    // with it folded to Phong, GCC 12 allocated the pixel loop's registers worse and the
    // `spheres` variant ran 0.78x the general kernel (bench_stages, lights=book).
    const Shading mode = f.shading;
    const int cx0 = scratch.cx0, cx1 = scratch.cx1, cy0 = scratch.cy0, cy1 = scratch.cy1;
    if (cx1 < 0) return;
    if constexpr (Q.rate == ShadingRate::coarse && kDirected) {
      if ((mode == Shading::phong || mode == Shading::curved) && f.lights->points + f.lights->directionals > 0)
        return shade_coarse<Q, K>(f, tile, scratch, counts);
    }
    const std::uint32_t* winner = scratch.winner;
    const TilePlace at = tile_origin_and_size(f, tile);
    const int ox = at.ox, oy = at.oy, w = at.w;
    const float* depth = scratch.depth;
    const I lane = Ops::lane_index();
    const ShadeContext c = shade_context(f, ox);
    std::uint64_t shaded = 0;
    for (int j = cy0; j <= cy1; ++j) {
      const int py = oy + j;
      const float view_y = view_y_of(f, py);
      auto* color_row = reinterpret_cast<std::uint32_t*>(f.color + py * f.color_pitch) + ox;
      std::uint32_t* id_row = f.ids ? f.ids + py * f.ids_pitch + ox : nullptr;
      for (int i = cx0 & ~(W - 1); i <= cx1; i += W) {
        const I wv = Ops::load(winner + j * T + i);
        const auto valid = wv != I(std::int32_t(kNone));
        if (!Ops::any(valid)) continue;
        const int valid_lanes = Ops::count(valid);
        shaded += std::uint64_t(valid_lanes);
        const Fetch fetch(wv, valid, valid_lanes, W == 16 ? winner[j * T + i + W - 1] : 0u);
        const I material = fetch(c.s.rgba);
        I rgba;
        if (mode == Shading::flat) {
          rgba = material;
        } else if (!kDirected && mode == Shading::phong) {
          rgba = shade(material, F(c.lights->ambient));
        } else {
          const F iz = Ops::load(depth + j * T + i);
          // The winner's planes at the pixel, evaluated by pass 1. Lanes without a winner
          // hold whatever an earlier tile left there: zero them, so that no arithmetic
          // runs on stale bits (NaN, denormals).
          auto plane = [&](int k) {
            return Ops::as_float(Ops::select(valid, Ops::as_int(Ops::load(scratch.plane[k] + j * T + i)), I(0)));
          };
          if (mode == Shading::gouraud) {
            rgba = shade(material, plane(0) / iz);
          } else {
            rgba = shade(material, light_in_row<Q, K>(c, scratch, fetch, valid, iz, lane, j, i, view_y));
          }
        }
        store_pixels(f, color_row, id_row, i, w, valid, rgba, fetch);
      }
    }
    counts.fragments += shaded;
  }

  // ShadingRate::coarse, Phong and curved frames with a directed light: the illumination
  // is computed at the samples only, a grid every kCoarseStep pixels along each axis of
  // the tile (tile coordinates 0, 4, ..., and the tile's last column and row, so that
  // every pixel lies between samples of its own tile), and a pixel between samples takes
  // their bilinear blend (linear along a row or column of samples), times its own
  // material color. A pixel takes the blend only where the samples it reads lie on its
  // own instance (its winner's id) and each pair of them along an axis lies within
  // kCoarseSpread; the others (silhouettes, seams between instances, steep highlights, a
  // sample without a winner of this pass) are lit on their own, as at
  // ShadingRate::per_pixel: in their row where a vector has kLitInRow of them, else
  // gathered W at a time after the tile's rows. A sample is lit exactly as its pixel would
  // be (the same inputs and phong_intensity), so the samples' pixels hold the per-pixel
  // level's bits. Coverage, depth and ids are every level's.
  // The step, 4: 17 x 17 samples light a full tile, 1/14 of its pixels (a step of 2 lit a
  // quarter and ran 1.35 to 1.70x the standard level's pass 2, docs/performance.md, "The
  // coarse level"). The spread, 8 levels on a white channel between two samples 4 pixels
  // apart (docs/performance.md gives the error it leaves).
  static constexpr int kCoarseStep = 4;
  static constexpr int kAxisSamples = T / kCoarseStep + 1;
  static constexpr int kGridPitch = kAxisSamples + W;  // a row read W + 1 past its last sample
  static constexpr float kCoarseSpread = 8.0f / 255.0f;
  // A vector with this many pixels to light on their own lights them in its row.
  static constexpr int kLitInRow = 6;

  // The samples along one axis of a tile `size` pixels long: sample k at min(4k, size - 1),
  // n of them; for each coordinate v, the sample at or before it (`left`) and the next
  // one's weight (0 on a sample and past the tile's end), and `rel`, left less the left of
  // the first coordinate of v's vector of W (a lane index into a load from that one).
  // (No initializers: sample_axis sets every member, and a full tile's shading does not
  // clear a partial tile's axes it never uses.)
  struct SampleAxis {
    int size, n;
    alignas(64) std::int32_t left[T];
    alignas(64) std::int32_t rel[T];
    alignas(64) float weight[T];
  };
  static constexpr SampleAxis sample_axis(int size) {
    SampleAxis a;
    a.size = size;
    a.n = (size - 1) / kCoarseStep + 1 + ((size - 1) % kCoarseStep != 0 ? 1 : 0);
    auto pos = [&](int k) { return std::min(kCoarseStep * k, size - 1); };
    for (int v = 0; v < T; ++v) {
      int k = v < size ? v / kCoarseStep : a.n - 1;
      if (v < size && k + 1 < a.n && pos(k + 1) == v) ++k;
      a.left[v] = k;
      a.weight[v] = v >= size || pos(k) == v ? 0.0f : float(v - pos(k)) / float(pos(k + 1) - pos(k));
    }
    for (int v = 0; v < T; ++v) a.rel[v] = a.left[v] - a.left[v & ~(W - 1)];
    return a;
  }
  static constexpr SampleAxis kFullAxis = sample_axis(T);

  // Whether two illuminations lie within kCoarseSpread of each other.
  [[gnu::always_inline]] static auto close(F a, F b) {
    const F d = a - b;
    return Ops::int_mask(F(kCoarseSpread) >= Ops::max(d, F(0.0f) - d));
  }

  // A tile's samples: illumination and instance id (kNone: no sample) per grid row, and
  // each sample row spread over the tile's pixels: each pixel's blend of the two samples
  // beside it (its own where it lies on one) and the instance they share, kNone where they
  // differ or lie more than kCoarseSpread apart.
  struct SampleGrid {
    alignas(64) float light[kAxisSamples * kGridPitch + W];  // + W: cleared W at a time
    alignas(64) std::uint32_t id[kAxisSamples * kGridPitch + W];
    alignas(64) float span_light[kAxisSamples][T];
    alignas(64) std::uint32_t span_id[kAxisSamples][T];
    // Between sample rows r and r + 1: the instance both spans share where they lie
    // within kCoarseSpread, else kNone; once for the three rows that read it.
    alignas(64) std::uint32_t band_id[kAxisSamples][T];

    // Sample row r spread over the tile's columns [i0, i1] (span_light, span_id).
    void spread(const SampleAxis& ax, int r, int i0, int i1) {
      const float* row_light = light + r * kGridPitch;
      const std::uint32_t* row_id = id + r * kGridPitch;
      for (int i = i0; i <= i1; i += W) {
        const int base = ax.left[i];
        const I rel = Ops::load(ax.rel + i);
        const F wt = Ops::load(ax.weight + i);
        const F a = Ops::permute(Ops::load(row_light + base), rel);
        const F b = Ops::permute(Ops::load(row_light + base + 1), rel);
        const I ia = Ops::permute(Ops::load(row_id + base), rel), ib = Ops::permute(Ops::load(row_id + base + 1), rel);
        const I pair = Ops::select((ia == ib) & close(a, b), ia, I(std::int32_t(kNone)));
        Ops::store(span_light[r] + i, a * (F(1.0f) - wt) + b * wt);
        Ops::store(span_id[r] + i, Ops::select(Ops::int_mask(wt == F(0.0f)), ia, pair));
      }
    }
    // Band r from spans r and r + 1 (band_id).
    void band(int r, int i0, int i1) {
      for (int i = i0; i <= i1; i += W) {
        const I a = Ops::load(span_id[r] + i);
        const auto agree = (a == Ops::load(span_id[r + 1] + i)) &
                           close(Ops::load(span_light[r] + i), Ops::load(span_light[r + 1] + i));
        Ops::store(band_id[r] + i, Ops::select(agree, a, I(std::int32_t(kNone))));
      }
    }
  };

  // The illumination of the pixels list[g, g + W) (tile index y T + x; the lanes past n
  // repeat list[g]): their winners, 1/z and planes gathered. Lit exactly as shade_tile
  // lights a pixel.
  struct Listed {
    I at;
    IMask in_list;
    Fetch fetch;
    F light;
  };
  template <ShadingQuality Q, simd::LightKey K>
  [[gnu::always_inline]] static Listed light_listed(const TileFrame& f, const TileScratch& scratch,
                                                     const ShadeContext& c, const float* depth, int oy,
                                                     const std::int32_t* list, int g, int n) {
    const I lane = Ops::lane_index();
    const auto in_list = I(n) > lane + I(g);
    const I at_pixel = Ops::select(in_list, Ops::load(list + g), I(list[g]));
    const I wv = Ops::gather(scratch.winner, at_pixel);
    const Fetch fetch(wv, in_list, std::min(W, n - g), scratch.winner[list[std::min(g + W, n) - 1]]);
    const F iz = Ops::gather(depth, at_pixel);
    F plane[3];
    for (int k = 0; k < 3; ++k) plane[k] = Ops::gather(scratch.plane[k], at_pixel);
    const I x = at_pixel & I(T - 1), y = at_pixel >> kTileShift;
    const F view_y0(0.5f * float(f.frame_height) - 0.5f), inv_h(1.0f / float(f.frame_height));
    const F view_y = (view_y0 - Ops::to_float(I(f.frame_y + oy) + y)) * inv_h;
    return {at_pixel, in_list, fetch,
            light_pixels<Q, K>(c, fetch, in_list, iz, I(c.frame_x_ox) + x, view_y, plane)};
  }

  // Lights the grid's samples of rows [r0, r1] that have a winner in this pass; the rest
  // keep light 0 and id kNone. The samples at x = 4k are lit W to a vector, from a row's
  // pixels read 4W at a time (every fourth lane); the tile's last column, where it is not
  // one of them, is listed and lit W samples at a time by light_listed.
  template <ShadingQuality Q, simd::LightKey K>
  static void light_samples(const TileFrame& f, const TileScratch& scratch, const ShadeContext& c,
                            const float* depth, int oy, const SampleAxis& ax, const SampleAxis& ay, int r0, int r1,
                            SampleGrid& g) {
    const I lane = Ops::lane_index();
    for (int k = r0 * kGridPitch; k < (r1 + 1) * kGridPitch; k += W) {
      Ops::store(g.light + k, F(0.0f));
      Ops::store(g.id + k, I(std::int32_t(kNone)));
    }
    const int cx0 = scratch.cx0, cx1 = scratch.cx1;
    const int last_x = ax.size - 1;
    const bool last_listed = last_x % kCoarseStep != 0;
    const int kmin = (cx0 + kCoarseStep - 1) / kCoarseStep;
    const int kmax = std::min(cx1 / kCoarseStep, ax.n - 1 - (last_listed ? 1 : 0));
    alignas(64) std::int32_t list[kAxisSamples + W], slot[kAxisSamples + W];
    int listed = 0;
    for (int r = r0; r <= r1; ++r) {
      const int y = std::min(kCoarseStep * r, ay.size - 1);
      if (y < scratch.cy0 || y > scratch.cy1) continue;
      const std::uint32_t* wrow = scratch.winner + y * T;
      if (last_listed && last_x <= cx1 && wrow[last_x] != kNone) {
        list[listed] = y * T + last_x;
        slot[listed++] = r * kGridPitch + ax.n - 1;
      }
      const F view_y(view_y_of(f, oy + y));
      for (int k = kmin & ~(W - 1); k <= kmax; k += W) {
        const int x0 = kCoarseStep * k;
        auto pick = [&](const auto* row) {
          return Ops::every_fourth(Ops::load(row + x0), Ops::load(row + x0 + W), Ops::load(row + x0 + 2 * W),
                                   Ops::load(row + x0 + 3 * W));
        };
        const I kk = I(k) + lane;
        const I wv = pick(wrow);
        const auto valid = (wv != I(std::int32_t(kNone))) & (kk >= I(kmin)) & (I(kmax) >= kk);
        if (!Ops::any(valid)) continue;
        const Fetch fetch(wv, valid, Ops::count(valid), W == 16 ? wrow[x0 + kCoarseStep * (W - 1)] : 0u);
        const F plane[3] = {pick(scratch.plane[0] + y * T), pick(scratch.plane[1] + y * T),
                            pick(scratch.plane[2] + y * T)};
        const F light = light_pixels<Q, K>(c, fetch, valid, pick(depth + y * T),
                                           I(c.frame_x_ox + x0) + (lane + lane + lane + lane), view_y, plane);
        Ops::store(g.light + r * kGridPitch + k, Ops::as_float(Ops::select(valid, Ops::as_int(light), I(0))));
        Ops::store(g.id + r * kGridPitch + k, Ops::select(valid, fetch(c.s.id), I(std::int32_t(kNone))));
      }
    }
    for (int s = 0; s < listed; s += W) {
      const Listed l = light_listed<Q, K>(f, scratch, c, depth, oy, list, s, listed);
      alignas(64) float light[W];
      alignas(64) std::int32_t id[W];
      Ops::store(light, l.light);
      Ops::store(id, l.fetch(c.s.id));
      for (int q = 0; q < std::min(W, listed - s); ++q) {
        g.light[slot[s + q]] = light[q];
        g.id[slot[s + q]] = std::uint32_t(id[q]);
      }
    }
  }

  template <ShadingQuality Q, simd::LightKey K>
  [[gnu::noinline]] static void shade_coarse(const TileFrame& f, int tile, const TileScratch& scratch, TileCounts& counts) {
    const int cx0 = scratch.cx0, cx1 = scratch.cx1, cy0 = scratch.cy0, cy1 = scratch.cy1;
    const std::uint32_t* winner = scratch.winner;
    const TilePlace at = tile_origin_and_size(f, tile);
    const int ox = at.ox, oy = at.oy, w = at.w;
    const float* depth = scratch.depth;
    const I lane = Ops::lane_index();
    const ShadeContext c = shade_context(f, ox);
    // A full tile's axes are constants; a partial tile (the frame's right or bottom edge)
    // builds its own.
    SampleAxis partial_x, partial_y;
    if (at.w < T) partial_x = sample_axis(at.w);
    if (at.h < T) partial_y = sample_axis(at.h);
    const SampleAxis& ax = at.w < T ? partial_x : kFullAxis;
    const SampleAxis& ay = at.h < T ? partial_y : kFullAxis;
    SampleGrid grid;
    const int i0 = cx0 & ~(W - 1);
    const int r0 = ay.left[cy0], r1 = std::min(ay.left[cy1] + 1, ay.n - 1);
    light_samples<Q, K>(f, scratch, c, depth, oy, ax, ay, r0, r1, grid);
    for (int r = r0; r <= r1; ++r) grid.spread(ax, r, i0, cx1);
    for (int r = r0; r < r1; ++r) grid.band(r, i0, cx1);
    // Pixels lit on their own (tile index y T + x), gathered after the rows.
    alignas(64) std::int32_t own[T * T + W];
    int owns = 0;
    std::uint64_t shaded = 0;
    for (int j = cy0; j <= cy1; ++j) {
      const int r = ay.left[j];
      const float wy = ay.weight[j];
      const float* top_light = grid.span_light[r];
      const std::uint32_t* top_id = grid.span_id[r];
      const float* below_light = grid.span_light[std::min(r + 1, ay.n - 1)];
      const std::uint32_t* band_id = grid.band_id[r];
      const int py = oy + j;
      const float view_y = view_y_of(f, py);
      auto* color_row = reinterpret_cast<std::uint32_t*>(f.color + py * f.color_pitch) + ox;
      std::uint32_t* id_row = f.ids ? f.ids + py * f.ids_pitch + ox : nullptr;
      for (int i = i0; i <= cx1; i += W) {
        const I wv = Ops::load(winner + j * T + i);
        const auto valid = wv != I(std::int32_t(kNone));
        if (!Ops::any(valid)) continue;
        const int valid_lanes = Ops::count(valid);
        shaded += std::uint64_t(valid_lanes);
        const Fetch fetch(wv, valid, valid_lanes, W == 16 ? winner[j * T + i + W - 1] : 0u);
        F light = Ops::load(top_light + i);
        I id;
        if (wy != 0.0f) {
          id = Ops::load(band_id + i);
          light = light * F(1.0f - wy) + Ops::load(below_light + i) * F(wy);
        } else {
          id = Ops::load(top_id + i);
        }
        // The pixel's instance from its material's tag (with_instance_tag): exact where
        // the tag is set, and the id fetched where it is not.
        const I rgba = fetch(c.s.rgba);
        const I tag = (rgba >> 24) & I(255);
        auto mean = valid & (id == tag);
        if (Ops::any(valid & (tag == I(std::int32_t(kNoInstanceTag))))) mean = valid & (id == fetch(c.s.id));
        const int means = Ops::count(mean);
        if (valid_lanes - means >= kLitInRow) {
          // Enough of the vector to light on its own that lighting it here from the rows
          // (about a standard pixel's cost) beats gathering its lanes later (about three
          // times that per lane): 3 to 8% of the coarse pass in place.
          const F own_light = light_in_row<Q, K>(c, scratch, fetch, valid & ~mean, Ops::load(depth + j * T + i),
                                                 lane, j, i, view_y);
          light = Ops::as_float(Ops::select(mean, Ops::as_int(light), Ops::as_int(own_light)));
          store_pixels(f, color_row, id_row, i, w, valid, shade(rgba, light), fetch);
          continue;
        }
        if (means != valid_lanes) owns += int(Ops::compact(own + owns, I(j * T + i) + lane, valid & ~mean));
        if (means > 0) store_pixels(f, color_row, id_row, i, w, mean, shade(rgba, light), fetch);
      }
    }
    // The pixels lit on their own, W at a time.
    for (int g = 0; g < owns; g += W) {
      const Listed l = light_listed<Q, K>(f, scratch, c, depth, oy, own, g, owns);
      const I rgba = shade(l.fetch(c.s.rgba), l.light);
      alignas(64) std::int32_t pix[W], color[W], id[W];
      Ops::store(pix, l.at);
      Ops::store(color, rgba);
      if (f.ids) Ops::store(id, l.fetch(c.s.id));
      for (int q = 0; q < std::min(W, owns - g); ++q) {
        const int py = oy + (pix[q] >> kTileShift), px_tile = ox + (pix[q] & (T - 1));
        reinterpret_cast<std::uint32_t*>(f.color + py * f.color_pitch)[px_tile] = std::uint32_t(color[q]);
        if (f.ids) f.ids[py * f.ids_pitch + px_tile] = std::uint32_t(id[q]);
      }
    }
    counts.fragments += shaded;
  }
};

}  // namespace FACET_ISA
}  // namespace facet::pipeline
