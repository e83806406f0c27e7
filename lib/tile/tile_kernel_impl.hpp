// The tile kernel, written once over a lane layout `Ops` (see simd_traits.hpp) and
// instantiated per ISA by tile_kernel_<isa>.cpp. Include only from those files.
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
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "tile/illumination.hpp"
#include "tile/simd_traits.hpp"
#include "tile/tile_stage.hpp"

namespace facet::pipeline {

template <class Ops>
struct TileKernelImpl {
  using F = typename Ops::F;
  using I = typename Ops::I;
  static constexpr int W = Ops::lanes;
  static constexpr int T = kTileSize;
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // RGBA8 from the material color (packed, alpha 255) and the illumination.
  static I shade(I rgba, F intensity) {
    auto channel = [&](I c) {
      const F v = Ops::floor(Ops::to_float(c & I(255)) * intensity + F(0.5f));
      return Ops::to_int(Ops::min(v, F(255.0f)));
    };
    return channel(rgba) | (channel(rgba >> 8) << 8) | (channel(rgba >> 16) << 16) |
           I(std::int32_t(0xff000000u));
  }

  static void clear_tile(const TileFrame& f, float* depth, int ox, int oy, int w, int h) {
    std::memset(depth, 0, sizeof(float) * T * T);
    for (int j = 0; j < h; ++j) {
      auto* row = reinterpret_cast<std::uint32_t*>(f.color + (oy + j) * f.color_pitch) + ox;
      for (int i = 0; i < w; ++i) row[i] = f.background;
      if (f.ids) std::memset(f.ids + (oy + j) * f.ids_pitch + ox, 0, sizeof(std::uint32_t) * std::size_t(w));
    }
  }

  static void run(const TileFrame& f, int tile, TileCounts& counts) {
    const int ox = (tile % f.tiles_x) * T, oy = (tile / f.tiles_x) * T;
    const int w = std::min(T, f.width - ox), h = std::min(T, f.height - oy);
    float* depth = f.depth + std::size_t(tile) * T * T;
    auto* depth_bits = reinterpret_cast<std::int32_t*>(depth);
    if (f.tile_epoch[tile] != f.epoch) {
      clear_tile(f, depth, ox, oy, w, h);
      f.tile_epoch[tile] = f.epoch;
    }
    if (f.bins->tile_empty(tile)) return;

    // Winner rows are reset to kNone lazily, as triangles reach them: rows [cy0, cy1].
    alignas(64) std::uint32_t winner[T * T];
    int cx0 = T, cx1 = -1, cy0 = T, cy1 = -1;  // rectangle of possibly changed pixels
    const I lane = Ops::lane_index();

    // Pass 1: coverage and depth, triangles in submission order.
    for (std::uint32_t b = f.bins->head(tile); b != TileBins::kNone; b = f.bins->block(b).next) {
      const BinBlock& block = f.bins->block(b);
      for (std::uint32_t e = 0; e < block.count; ++e) {
        const std::uint32_t t = block.entry[e];
        const RasterRecord& r = f.raster[t];
        const int x0 = std::max(r.x0 - ox, 0), x1 = std::min(r.x1 - ox, w - 1);
        const int y0 = std::max(r.y0 - oy, 0), y1 = std::min(r.y1 - oy, h - 1);
        if (x0 > x1 || y0 > y1) continue;
        const int xs = x0 & ~(W - 1);
        const std::int64_t X0 = std::int64_t(ox + x0) * kSubpixelScale + kSubpixelScale / 2;
        const std::int64_t X1 = std::int64_t(ox + x1) * kSubpixelScale + kSubpixelScale / 2;
        const std::int64_t Xs = std::int64_t(ox + xs) * kSubpixelScale + kSubpixelScale / 2;
        const std::int64_t Y0 = std::int64_t(oy + y0) * kSubpixelScale + kSubpixelScale / 2;
        const std::int64_t Y1 = std::int64_t(oy + y1) * kSubpixelScale + kSubpixelScale / 2;
        std::int32_t ea[3], eb[3], eq[3];
        bool reject = false;
        for (int k = 0; k < 3; ++k) {
          const EdgeSetup& es = r.edge[k];
          const std::int64_t lo = es.c + (es.a >= 0 ? es.a * X0 : es.a * X1) + (es.b >= 0 ? es.b * Y0 : es.b * Y1);
          const std::int64_t hi = es.c + (es.a >= 0 ? es.a * X1 : es.a * X0) + (es.b >= 0 ? es.b * Y1 : es.b * Y0);
          if (hi < 0) { reject = true; break; }
          if (lo >= 0) { ea[k] = eb[k] = eq[k] = 0; continue; }
          ea[k] = es.a;
          eb[k] = es.b;
          eq[k] = std::int32_t((es.c + es.a * Xs + es.b * Y0) >> kSubpixelBits);
        }
        if (reject) continue;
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
        cx0 = std::min(cx0, x0);
        cx1 = std::max(cx1, x1);

        const I ea_lane[3] = {I(ea[0]) * lane, I(ea[1]) * lane, I(ea[2]) * lane};
        const I tri = I(std::int32_t(t));
        const I col_lo(x0), col_hi(x1);
        const F zdx(float(r.inv_z_dx));
        const F lane_f = Ops::to_float(lane);
        for (int j = y0; j <= y1; ++j) {
          const float row_z = float(r.inv_z_c + r.inv_z_dy * (double(oy + j - r.y0) + 0.5) +
                                    r.inv_z_dx * (double(ox + xs - r.x0) + 0.5));
          std::int32_t row_e[3];
          for (int k = 0; k < 3; ++k)
            row_e[k] = std::int32_t(std::uint32_t(eq[k]) + std::uint32_t(eb[k]) * std::uint32_t(j - y0));
          for (int i = xs; i <= x1; i += W) {
            const std::int32_t di = i - xs;
            const I e0 = I(std::int32_t(std::uint32_t(row_e[0]) + std::uint32_t(ea[0]) * std::uint32_t(di))) + ea_lane[0];
            const I e1 = I(std::int32_t(std::uint32_t(row_e[1]) + std::uint32_t(ea[1]) * std::uint32_t(di))) + ea_lane[1];
            const I e2 = I(std::int32_t(std::uint32_t(row_e[2]) + std::uint32_t(ea[2]) * std::uint32_t(di))) + ea_lane[2];
            const I col = I(i) + lane;
            const auto inside = ((e0 | e1 | e2) >= I(0)) & (col >= col_lo) & (col_hi >= col);
            if (!Ops::any(inside)) continue;
            const F z = Ops::fma(zdx, lane_f + F(float(di)), F(row_z));
            const I zb = Ops::as_int(z);  // 1/z > 0: float order == int order of the bits
            std::int32_t* dp = depth_bits + j * T + i;
            const I d = Ops::load(dp);
            const auto pass = inside & (zb > d);
            Ops::store(dp, Ops::select(pass, zb, d));
            std::uint32_t* wp = winner + j * T + i;
            Ops::store(wp, Ops::select(pass, tri, Ops::load(wp)));
          }
        }
      }
    }
    if (cx1 < 0) return;

    // Pass 2: shade each pixel whose winner changed, once; write the caller's view.
    const ShadeStore s = f.store;  // by value: the pointers stay in registers
    const simd::LightSet& lights = *f.lights;
    const bool any_directed = lights.points + lights.directionals > 0;
    const float inv_h = 1.0f / float(f.height);
    const float x_bias = 0.5f - 0.5f * float(f.width);
    std::uint64_t shaded = 0;
    for (int j = cy0; j <= cy1; ++j) {
      const int py = oy + j;
      auto* color_row = reinterpret_cast<std::uint32_t*>(f.color + py * f.color_pitch) + ox;
      std::uint32_t* id_row = f.ids ? f.ids + py * f.ids_pitch + ox : nullptr;
      for (int i = cx0 & ~(W - 1); i <= cx1; i += W) {
        const I wv = Ops::load(winner + j * T + i);
        const auto valid = wv != I(std::int32_t(kNone));
        if (!Ops::any(valid)) continue;
        shaded += std::uint64_t(Ops::count(valid));
        const I idx = Ops::select(valid, wv, I(0));
        // One triangle under all lanes (large triangles): broadcast instead of gathering.
        const std::int32_t t0 = Ops::first(wv);
        const bool uniform = Ops::all(wv == I(t0));
        auto fetch = [&](const auto* p) {
          using V = std::conditional_t<std::is_same_v<std::remove_cv_t<std::remove_pointer_t<decltype(p)>>, float>, F, I>;
          if (uniform) return V(p[t0]);
          return V(Ops::gather(p, idx));
        };
        const I material = fetch(s.rgba);
        I rgba;
        if (f.shading == Shading::flat) {
          rgba = material;
        } else {
          const F px = Ops::to_float(I(ox + i) + lane);
          const F X = px + F(0.5f) - fetch(s.ref_x);
          const F Y = F(float(py) + 0.5f) - fetch(s.ref_y);
          const F iz = Ops::load(depth + j * T + i);
          auto plane = [&](int k) {
            return Ops::fma(fetch(s.plane_dy[k]), Y, Ops::fma(fetch(s.plane_dx[k]), X, fetch(s.plane_c[k])));
          };
          if (f.shading == Shading::gouraud) {
            rgba = shade(material, plane(0) / iz);
          } else {
            const F z = F(1.0f) / iz;
            const F p[3] = {(px + F(x_bias)) * F(inv_h) * z, F((0.5f * float(f.height) - 0.5f - float(py)) * inv_h) * z, z};
            F n[3] = {plane(0), plane(1), plane(2)};
            const F inv_len = Ops::rsqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (auto& c : n) c = c * inv_len;
            const F spec = fetch(s.specular);
            const F cut = fetch(s.specular_cut);
            const bool specular = any_directed && Ops::any(valid & (Ops::as_int(spec) != Ops::as_int(F(-1.0f))));
            rgba = shade(material, simd::illuminate<Ops>(lights, p, n, spec, cut, specular));
          }
        }
        if (i + W <= w) {
          Ops::store(color_row + i, Ops::select(valid, rgba, Ops::load(color_row + i)));
          if (id_row) Ops::store(id_row + i, Ops::select(valid, fetch(s.id), Ops::load(id_row + i)));
        } else {
          alignas(64) std::uint32_t c[W], v[W], id[W];
          Ops::store(c, rgba);
          Ops::store(v, Ops::select(valid, I(1), I(0)));
          Ops::store(id, fetch(s.id));
          for (int l = 0; l < w - i; ++l) {
            if (!v[l]) continue;
            color_row[i + l] = c[l];
            if (id_row) id_row[i + l] = id[l];
          }
        }
      }
    }
    counts.fragments += shaded;
  }
};

}  // namespace facet::pipeline
