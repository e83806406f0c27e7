#include "geometry/geometry_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <xsimd/xsimd.hpp>

#include "base/scene_parts.hpp"
#include "base/unit_normal.hpp"
#include "geometry/curved_fit.hpp"

namespace facet::pipeline {

namespace {

std::uint32_t pack_rgba(const Color8& c, float intensity) {
  auto channel = [&](std::uint8_t v) {
    const float x = std::floor(float(v) * intensity + 0.5f);
    // NaN (inf * 0 in the illumination sum of intensities near 3e38) fails both tests and
    // is 0: converting NaN to an integer is undefined.
    return std::uint32_t(x >= 255.0f ? 255.0f : (x >= 0 ? x : 0.0f));
  };
  return channel(c.r) | channel(c.g) << 8 | channel(c.b) << 16 | 0xff000000u;
}

// A clip-space vertex: camera position and the attributes that travel with it.
struct ClipVertex {
  float p[3];
  float attr[3];
};

// Sutherland-Hodgman against z >= 1; attributes are affine over the triangle, so
// interpolating them linearly along the cut edge in camera space is exact. A cut point is
// emitted only where an edge crosses the plane strictly (one end at z > 1, the other at
// z < 1): a corner exactly on z = 1 is its own crossing, and emitting a cut there as well
// duplicated it (a zero-area first triple, and the triangle vanished). The cut is computed
// from the kept corner toward the dropped one, as the reference does
// (reference/clip_near.hpp), so an edge two triangles share is cut at the same bits
// whichever way each walks it.
int clip_near(const ClipVertex in[3], ClipVertex out[4]) {
  int m = 0;
  for (int i = 0; i < 3; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % 3];
    const float da = a.p[2] - 1.0f, db = b.p[2] - 1.0f;
    if (da >= 0) out[m++] = a;
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) {
      const ClipVertex& kept = da > 0 ? a : b;
      const ClipVertex& dropped = da > 0 ? b : a;
      const float dk = kept.p[2] - 1.0f, dd = dropped.p[2] - 1.0f;
      const float t = dk / (dk - dd);  // in (0, 1]
      ClipVertex& c = out[m++];
      for (int k = 0; k < 3; ++k) {
        c.p[k] = kept.p[k] + t * (dropped.p[k] - kept.p[k]);
        c.attr[k] = kept.attr[k] + t * (dropped.attr[k] - kept.attr[k]);
      }
      c.p[2] = 1.0f;
    }
  }
  return m;
}

// The corner triple of a clipped polygon (3 or 4 corners, in winding order) to build the
// attribute planes from: the one with the largest screen area. Any non-collinear triple
// spans the same planes in exact arithmetic (the polygon is planar and its attributes
// affine), but one of a quad's triples can be a sliver: a corner just in front of z = 1
// whose neighbour is behind it gets a cut point a hair away, and planes solved from those
// two points and a third amplify rounding by the ratio of the areas (Gouraud was 24 levels
// off). Dropping one corner of a quad keeps the other three in winding order.
void well_conditioned_triple(const ScreenVertex* v, int n, ScreenVertex out[3]) {
  auto area = [&](int i, int j, int k) {
    return std::fabs((v[j].sx - v[i].sx) * (v[k].sy - v[i].sy) - (v[k].sx - v[i].sx) * (v[j].sy - v[i].sy));
  };
  int skip = n;  // n == 3: none
  if (n == 4) {
    double best = -1;
    for (int k = 3; k >= 0; --k) {  // ties keep the first three; a NaN area never wins
      const double a = area((k + 1) % 4, (k + 2) % 4, (k + 3) % 4);
      if (a > best) best = a, skip = k;
    }
  }
  for (int i = 0, m = 0; i < n; ++i)
    if (i != skip) out[m++] = v[i];
}

ScreenVertex project(const ViewSetup& view, const ClipVertex& v) {
  const double iz = 1.0 / double(v.p[2]);
  const double h = view.height;
  ScreenVertex s;
  s.sx = 0.5 * view.width + double(v.p[0]) * iz * h;
  s.sy = 0.5 * h - double(v.p[1]) * iz * h;
  s.iz = iz;
  for (int k = 0; k < 3; ++k) s.attr[k] = v.attr[k];
  return s;
}

}  // namespace

void VertexCache::clear() {
  std::memset(vertex_tag, 0xff, sizeof(vertex_tag));
  std::memset(light_position, 0xff, sizeof(light_position));
  std::memset(normal_tag, 0xff, sizeof(normal_tag));
}

namespace {

// Round half away from zero, inline (std::llround is a libm call on baseline x86-64).
inline std::int32_t round_to_int(double v) {
  return v >= 0 ? std::int32_t(std::int64_t(v + 0.5)) : -std::int32_t(std::int64_t(0.5 - v));
}

inline const CameraVertex& camera_vertex(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t index,
                                         VertexCache& cache) {
  const std::uint32_t slot = index & (VertexCache::kSlots - 1);
  CameraVertex& v = cache.vertex[slot];
  if (cache.vertex_tag[slot] == index) return v;
  cache.vertex_tag[slot] = index;
  const InstanceTransform& xf = g.transform;
  float p[3];
  load_vec3(g.mesh.positions, g.mesh.position_stride, index, p);
  for (int r = 0; r < 3; ++r) v.p[r] = xf.m[r][0] * p[0] + xf.m[r][1] * p[1] + xf.m[r][2] * p[2] + xf.t[r];
  v.X = v.Y = CameraVertex::kNotProjected;
  if (!(v.p[2] >= 1.0f)) return v;
  // Float projection: |error| ~ 1e-7 relative, 1e-4 px on an 8192 px screen, far below
  // the 1/256 px snap.
  const float h = float(view.height);
  v.iz = 1.0f / v.p[2];
  v.sx = 0.5f * float(view.width) + v.p[0] * v.iz * h;
  v.sy = 0.5f * h - v.p[1] * v.iz * h;
  const float limit = float(kGuardLimitPixels);
  if (!(v.sx >= -limit && v.sx <= limit && v.sy >= -limit && v.sy <= limit)) return v;
  v.X = round_to_int(double(v.sx) * kSubpixelScale);
  v.Y = round_to_int(double(v.sy) * kSubpixelScale);
  return v;
}

// Transforms and projects the positions [lo, lo + n) of the model into their cache slots,
// n <= kBlock, with the same float operations in the same order as camera_vertex (so a
// vertex's value does not depend on which path computed it), in structure-of-arrays
// loops the compiler vectorizes; rounding to the sub-pixel grid stays per vertex.
// With `normals`, also transforms normals [lo, lo + n) into cache.normal, with
// camera_normal's operations in its order.
void project_block(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t lo, int n, bool normals,
                   VertexCache& cache) {
  constexpr int kBlock = 64;
  const InstanceTransform& xf = g.transform;
  alignas(64) float x[kBlock], y[kBlock], z[kBlock], c0[kBlock], c1[kBlock], c2[kBlock], iz[kBlock], sx[kBlock],
      sy[kBlock];
  for (int i = 0; i < n; ++i) {
    float p[3];
    load_vec3(g.mesh.positions, g.mesh.position_stride, lo + std::size_t(i), p);
    x[i] = p[0];
    y[i] = p[1];
    z[i] = p[2];
  }
  const float h = float(view.height), half_w = 0.5f * float(view.width), half_h = 0.5f * h;
  for (int i = 0; i < n; ++i) {
    c0[i] = xf.m[0][0] * x[i] + xf.m[0][1] * y[i] + xf.m[0][2] * z[i] + xf.t[0];
    c1[i] = xf.m[1][0] * x[i] + xf.m[1][1] * y[i] + xf.m[1][2] * z[i] + xf.t[1];
    c2[i] = xf.m[2][0] * x[i] + xf.m[2][1] * y[i] + xf.m[2][2] * z[i] + xf.t[2];
  }
  for (int i = 0; i < n; ++i) {
    iz[i] = 1.0f / c2[i];
    sx[i] = half_w + c0[i] * iz[i] * h;
    sy[i] = half_h - c1[i] * iz[i] * h;
  }
  // Snapping without branches, the same integers as round_to_int(double(sx) * 256): v =
  // 256 sx is exact in float, and inside the guard band |v| <= 256 * 16383 < 2^22, where
  // |v| + 0.5 is exact as well, so truncating it is floor(|v| + 0.5): round half away
  // from zero. Outside, v is clamped first (NaN to the low end), so every conversion is
  // in range, and the result is replaced by kNotProjected. In explicit baseline vectors:
  // GCC does not vectorize this loop written per element (it keeps control flow).
  using FB = xsimd::batch<float, xsimd::default_arch>;
  using IB = xsimd::batch<std::int32_t, xsimd::default_arch>;
  constexpr int kLanes = int(FB::size);
  static_assert(kBlock % kLanes == 0);
  const float limit = float(kGuardLimitPixels), big = limit * float(kSubpixelScale);
  alignas(64) std::int32_t X[kBlock], Y[kBlock];
  for (int i = n; i % kLanes != 0; ++i) c2[i] = sx[i] = sy[i] = 0.0f;  // the last vector's tail
  auto snap = [&](FB s) {
    const FB v = xsimd::min(FB(big), xsimd::max(FB(-big), s * FB(float(kSubpixelScale))));  // NaN -> -big
    const IB r = xsimd::to_int(xsimd::abs(v) + FB(0.5f));  // truncates
    return xsimd::select(xsimd::bool_cast(v < FB(0.0f)), -r, r);
  };
  for (int i = 0; i < n; i += kLanes) {
    const FB z = FB::load_aligned(c2 + i), x_s = FB::load_aligned(sx + i), y_s = FB::load_aligned(sy + i);
    const auto inside = xsimd::bool_cast((z >= FB(1.0f)) & (x_s >= FB(-limit)) & (x_s <= FB(limit)) &
                                         (y_s >= FB(-limit)) & (y_s <= FB(limit)));
    xsimd::select(inside, snap(x_s), IB(CameraVertex::kNotProjected)).store_aligned(X + i);
    xsimd::select(inside, snap(y_s), IB(CameraVertex::kNotProjected)).store_aligned(Y + i);
  }
  // sx, sy, iz are meaningless where X == kNotProjected (nothing reads them there).
  for (int i = 0; i < n; ++i) {
    const std::uint32_t index = lo + std::uint32_t(i);
    const std::uint32_t slot = index & (VertexCache::kSlots - 1);
    CameraVertex& v = cache.vertex[slot];
    cache.vertex_tag[slot] = index;
    v.p[0] = c0[i];
    v.p[1] = c1[i];
    v.p[2] = c2[i];
    v.iz = iz[i];
    v.sx = sx[i];
    v.sy = sy[i];
    v.X = X[i];
    v.Y = Y[i];
  }
  if (!normals) return;
  for (int i = 0; i < n; ++i) {
    float q[3];
    load_vec3(g.normals, g.normal_stride, lo + std::size_t(i), q);
    x[i] = q[0];
    y[i] = q[1];
    z[i] = q[2];
  }
  if (!g.normals_unit)
    for (int i = 0; i < n; ++i) make_unit(x[i], y[i], z[i]);
  for (int i = 0; i < n; ++i) {
    c0[i] = xf.n[0][0] * x[i] + xf.n[0][1] * y[i] + xf.n[0][2] * z[i];
    c1[i] = xf.n[1][0] * x[i] + xf.n[1][1] * y[i] + xf.n[1][2] * z[i];
    c2[i] = xf.n[2][0] * x[i] + xf.n[2][1] * y[i] + xf.n[2][2] * z[i];
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t slot = (lo + std::uint32_t(i)) & (VertexCache::kSlots - 1);
    float* out = cache.normal[slot];
    out[0] = c0[i];
    out[1] = c1[i];
    out[2] = c2[i];
    cache.normal_tag[slot] = lo + std::uint32_t(i);
  }
}

// Whether positions [lo, lo + n) are all in their slots already (and, with `normals`, their
// normals too): the same bits project_block would write, so it can be skipped. Chunks of
// a strip-ordered mesh share a ring of corners with the chunk before, which the same
// thread often ran.
bool block_cached(const VertexCache& cache, std::uint32_t lo, int n, bool normals) {
  const std::uint32_t first = lo & (VertexCache::kSlots - 1);
  auto tags_match = [&](const std::uint32_t* tag) {
    std::uint32_t differ = 0;
    if (first + std::uint32_t(n) <= VertexCache::kSlots) {  // contiguous slots: vectorized
      for (int i = 0; i < n; ++i) differ |= tag[first + std::uint32_t(i)] ^ (lo + std::uint32_t(i));
    } else {
      for (int i = 0; i < n; ++i) differ |= tag[(lo + std::uint32_t(i)) & (VertexCache::kSlots - 1)] ^ (lo + std::uint32_t(i));
    }
    return differ == 0;
  };
  return tags_match(cache.vertex_tag) && (!normals || tags_match(cache.normal_tag));
}

void camera_normal(const InstanceGeometry& g, std::uint32_t index, float out[3]);

// Gouraud, when every corner of the chunk pairs position i with normal i (smooth meshes
// like the sphere): lights the corners of the triangles that survived the cull (already
// projected into the cache) in SIMD batches and fills the light cache, instead of one
// corner at a time on first use; corners only culled triangles use are never lit. A
// corner's light is the same bits in any batch (lanes are independent).
void light_kept_corners(const ViewSetup& view, const InstanceGeometry& g, const Triangle* tris,
                        const std::uint32_t* keep, std::uint32_t kept, VertexCache& cache) {
  LightBatch batch;
  std::uint32_t batch_slot[LightBatch::kMax];
  auto flush = [&] {
    view.light_batch(*view.lights, g.specular, g.specular_cut, batch);
    for (int i = 0; i < batch.count; ++i) cache.light[batch_slot[i]] = batch.out[i];
    batch.count = 0;
  };
  for (std::uint32_t i = 0; i < kept; ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t index = tris[keep[i]].position[k];
      const std::uint32_t slot = index & (VertexCache::kSlots - 1);
      if (cache.light_position[slot] == index && cache.light_normal[slot] == index) continue;  // lit or queued
      cache.light_position[slot] = cache.light_normal[slot] = index;
      float nc[3];
      camera_normal(g, index, nc);
      const int n = batch.count;
      for (int r = 0; r < 3; ++r) {
        batch.p[r][n] = cache.vertex[slot].p[r];
        batch.n[r][n] = nc[r];
      }
      batch_slot[n] = slot;
      if (++batch.count == LightBatch::kMax) flush();
    }
  }
  if (batch.count) flush();
}

struct ChunkCorners {
  bool cached = false;  // every corner's position is in its cache slot
  bool paired = true;   // normal index == position index at every corner
};

// The chunk's triangles [0, n) that are not in a cluster skipped whole (cluster_cull.hpp),
// as runs in order, and how many were skipped, by cause; without clusters, one run of all n.
struct LiveRuns {
  static constexpr int kMax = int(VertexCache::kStaged / kClusterTriangles) + 2;
  std::uint32_t begin[kMax], end[kMax];
  int count = 0;
};

// `first`: the mesh index of the chunk's triangle 0; n <= VertexCache::kStaged. `outside`:
// per run, the triangles before it (and after the last) skipped as outside the view, the
// rest of each gap facing away; filled up to count + 1.
LiveRuns live_runs(const ClusterCull& cc, std::uint32_t first, std::uint32_t n, std::uint32_t* outside) {
  LiveRuns r;
  outside[0] = 0;
  if (!cc.skip || n > VertexCache::kStaged) {
    r.begin[0] = 0, r.end[0] = n, r.count = n > 0;
    outside[1] = 0;
    return r;
  }
  constexpr auto K = std::uint32_t(kClusterTriangles);
  for (std::uint32_t c = first / K; c * K < first + n; ++c) {
    const std::uint32_t lo = std::max(c * K, first) - first, hi = std::min((c + 1) * K, first + n) - first;
    const ClusterFate fate = cluster_fate(cc, cc.clusters[c]);
    if (fate != ClusterFate::kept) {
      if (fate == ClusterFate::outside) outside[r.count] += hi - lo;
      continue;
    }
    if (r.count > 0 && r.end[r.count - 1] == lo) {
      r.end[r.count - 1] = hi;
    } else {
      r.begin[r.count] = lo, r.end[r.count] = hi;
      outside[++r.count] = 0;
    }
  }
  return r;
}

// Projects positions [lo, hi] (hi - lo < kSlots) into the cache, in blocks of 64 from lo
// (only those whose bit in `blocks` is set, and that are not cached already).
void project_blocks(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t lo, std::uint32_t hi,
                    std::uint64_t blocks, bool normals, VertexCache& cache) {
  static_assert(VertexCache::kSlots / 64 <= 64);
  for (std::uint32_t base = lo, b = 0; base <= hi; base += 64, ++b) {
    if (!(blocks >> b & 1)) continue;
    const int n = int(std::min<std::uint32_t>(64, hi - base + 1));
    if (!block_cached(cache, base, n, normals)) project_block(view, g, base, n, normals, cache);
  }
}

// Without clusters (a plain Scene or view: every triangle is live): when the chunk's
// corners span at most kSlots consecutive positions (meshes generated or stored in strips,
// like the sphere), projects them up front in blocks of 64; triangles then find every
// corner in the cache. Otherwise corners are projected on first use.
ChunkCorners project_chunk_vertices(const ViewSetup& view, const InstanceGeometry& g, const Triangle* tris,
                                    std::uint32_t n, VertexCache& cache) {
  ChunkCorners out;
  if (n == 0) return out;
  // One accumulator per corner, so the three min/max chains run side by side; "paired"
  // as an OR of differences rather than a chain of compares.
  std::uint32_t lo[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi[3] = {0, 0, 0}, unpaired = 0;
  for (std::uint32_t t = 0; t < n; ++t) {
    const Triangle& tri = tris[t];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], tri.position[k]);
      hi[k] = std::max(hi[k], tri.position[k]);
      unpaired |= tri.normal[k] ^ tri.position[k];
    }
  }
  out.paired = unpaired == 0;
  const std::uint32_t lo_all = std::min({lo[0], lo[1], lo[2]}), hi_all = std::max({hi[0], hi[1], hi[2]});
  if (hi_all - lo_all >= VertexCache::kSlots) return out;
  // Paired normals are model normals [lo, hi] too (Gouraud transforms them as it lights).
  project_blocks(view, g, lo_all, hi_all, ~std::uint64_t(0), out.paired && view.shading != Shading::gouraud, cache);
  out.cached = true;
  return out;
}

// The same for a prepared scene's model, from the live clusters' position ranges and
// pairing (TriangleCluster), without a pass over the triangles: on dense meshes that pass
// was most of the set-up's time outside the cull and the survivors, waiting on memory.
// `first`: the mesh index of the chunk's triangle 0.
ChunkCorners project_cluster_vertices(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t first,
                                      const LiveRuns& runs, VertexCache& cache) {
  ChunkCorners out;
  if (runs.count == 0) return out;
  constexpr auto K = std::uint32_t(kClusterTriangles);
  const TriangleCluster* clusters = g.clusters.clusters;
  std::uint32_t lo = UINT32_MAX, hi = 0, paired = 1;
  for (int r = 0; r < runs.count; ++r)
    for (std::uint32_t c = (first + runs.begin[r]) / K; c <= (first + runs.end[r] - 1) / K; ++c) {
      lo = std::min(lo, clusters[c].position_lo);
      hi = std::max(hi, clusters[c].position_hi);
      paired &= clusters[c].paired;
    }
  out.paired = paired != 0;
  if (hi - lo >= VertexCache::kSlots) return out;
  std::uint64_t blocks = 0;
  for (int r = 0; r < runs.count; ++r)
    for (std::uint32_t c = (first + runs.begin[r]) / K; c <= (first + runs.end[r] - 1) / K; ++c) {
      const std::uint32_t b0 = (clusters[c].position_lo - lo) / 64, b1 = (clusters[c].position_hi - lo) / 64;
      blocks |= (~std::uint64_t(0) >> (63 - b1)) & (~std::uint64_t(0) << b0);  // bits b0..b1
    }
  project_blocks(view, g, lo, hi, blocks, out.paired && view.shading != Shading::gouraud, cache);
  out.cached = true;
  return out;
}

void camera_normal(const InstanceGeometry& g, std::uint32_t index, float out[3]) {
  float q[3];
  load_vec3(g.normals, g.normal_stride, index, q);
  float x = q[0], y = q[1], z = q[2];
  if (!g.normals_unit) make_unit(x, y, z);
  const InstanceTransform& xf = g.transform;
  for (int r = 0; r < 3; ++r) out[r] = xf.n[r][0] * x + xf.n[r][1] * y + xf.n[r][2] * z;
}

float corner_light(const ViewSetup& view, const InstanceGeometry& g, const CameraVertex& v, std::uint32_t position,
                   std::uint32_t normal, VertexCache& cache) {
  const std::uint32_t slot = position & (VertexCache::kSlots - 1);
  if (cache.light_position[slot] == position && cache.light_normal[slot] == normal) return cache.light[slot];
  // Through the batch path with one point, so a corner's light is the same bits whether
  // it was lit here or up front with its chunk's survivors (light_kept_corners).
  LightBatch one;
  one.count = 1;
  float n[3];
  camera_normal(g, normal, n);
  for (int r = 0; r < 3; ++r) {
    one.p[r][0] = v.p[r];
    one.n[r][0] = n[r];
  }
  view.light_batch(*view.lights, g.specular, g.specular_cut, one);
  const float intensity = one.out[0];
  cache.light_position[slot] = position;
  cache.light_normal[slot] = normal;
  cache.light[slot] = intensity;
  return intensity;
}

// Set-up of one chunk, in phases: project the chunk's corners (project_chunk_vertices);
// then either every triangle through set_up_any (corners projected on first use), or, when
// every corner is in the cache, a SIMD cull per block and the survivors through
// set_up_survivor; flat lighting is batched across triangles throughout and the records'
// colors patched when a batch is lit (flush_flat_lights). The shading mode is a
// compile-time constant below setup_triangles, so each mode gets its own loops.

// Flat: a triangle whose records are stored but whose color waits for the batch light.
struct PendingFlat {
  std::uint32_t first, end;  // records [first, end) of the sink
  Color8 color;
};

// Flat lighting, batched across triangles: batch point i lights pending[i]. Entry
// batch.count is staged by corner_attributes and taken by queue_flat_light.
struct FlatLights {
  LightBatch batch;
  PendingFlat pending[LightBatch::kMax];
};

// What the set-up of one chunk works through: references and a flag fixed for the chunk.
// Passed by value: a copy is the callee's own, so the compiler may keep its fields in
// registers across the calls in the loops (through a ChunkState& it reloads them).
struct ChunkState {
  const ViewSetup& view;
  const InstanceGeometry& g;
  const Triangle* triangles;  // the chunk's: its triangle t is triangles[t]
  VertexCache& cache;
  TriangleSink& sink;
  ChunkCounts& counts;
  FlatLights& flat;
  // Corner normals (flat, Phong) and lights (Gouraud) are read from the position's slot:
  // the chunk's corners are cached and pair position i with normal i, so project_block
  // transformed the normals and light_kept_corners lit the survivors' corners.
  bool from_slots;
};

// Lights the queued flat triangles and writes their records' colors.
void flush_flat_lights(const ViewSetup& view, const InstanceGeometry& g, FlatLights& flat, TriangleSink& sink) {
  LightBatch& batch = flat.batch;
  if (batch.count == 0) return;
  view.light_batch(*view.lights, g.specular, g.specular_cut, batch);
  for (int i = 0; i < batch.count; ++i) {
    const PendingFlat& p = flat.pending[i];
    const std::uint32_t rgba = pack_rgba(p.color, batch.out[i]);
    for (std::uint32_t r = p.first; r < p.end; ++r) sink.store.rgba[sink.first + r] = rgba;
  }
  batch.count = 0;
}

// Flat: takes the staged triangle (records [pending.first, sink.count)) into the batch,
// lit with the rest of it.
[[gnu::always_inline]] inline void queue_flat_light(ChunkState c) {
  c.flat.pending[c.flat.batch.count].end = c.sink.count;
  if (++c.flat.batch.count == LightBatch::kMax) flush_flat_lights(c.view, c.g, c.flat, c.sink);
}

inline TriangleMaterial material(const InstanceGeometry& g, const Triangle& tri) {
  return TriangleMaterial{material_rgba(tri.color), g.specular, g.specular_cut, g.id};
}

inline bool all_projected(const CameraVertex* const v[3]) {
  return v[0]->X != CameraVertex::kNotProjected && v[1]->X != CameraVertex::kNotProjected &&
         v[2]->X != CameraVertex::kNotProjected;
}

// Corner k's camera-space normal.
[[gnu::always_inline]] inline void corner_normal(ChunkState c, const Triangle& tri, int k, float out[3]) {
  if (c.from_slots) {
    const float* n = c.cache.normal[tri.position[k] & (VertexCache::kSlots - 1)];
    out[0] = n[0];
    out[1] = n[1];
    out[2] = n[2];
  } else {
    camera_normal(c.g, tri.normal[k], out);
  }
}

// The attributes the mode interpolates, into out[k].attr (the rest stays as it is):
// Gouraud the corner lights, Phong the corner normals. Flat interpolates none; it stages
// the triangle in the flat batch's next entry instead: centroid, summed normal, first
// record and color.
template <Shading Mode, class Corner>
[[gnu::always_inline]] inline void corner_attributes(ChunkState c, const Triangle& tri, const CameraVertex* const v[3],
                                                     Corner out[3]) {
  if constexpr (Mode == Shading::flat) {
    LightBatch& batch = c.flat.batch;
    float n3[3][3];
    for (int k = 0; k < 3; ++k) corner_normal(c, tri, k, n3[k]);
    for (int r = 0; r < 3; ++r) {
      batch.p[r][batch.count] = (v[0]->p[r] + v[1]->p[r] + v[2]->p[r]) * (1.0f / 3.0f);
      batch.n[r][batch.count] = n3[0][r] + n3[1][r] + n3[2][r];
    }
    // Field by field: a temporary struct copied here stalls on store forwarding.
    c.flat.pending[batch.count].first = c.sink.count;
    c.flat.pending[batch.count].color = tri.color;
  } else if constexpr (Mode == Shading::gouraud) {
    for (int k = 0; k < 3; ++k)
      out[k].attr[0] = c.from_slots ? c.cache.light[tri.position[k] & (VertexCache::kSlots - 1)]
                                    : corner_light(c.view, c.g, *v[k], tri.position[k], tri.normal[k], c.cache);
  } else {
    for (int k = 0; k < 3; ++k) corner_normal(c, tri, k, out[k].attr);
  }
}

// One culled triangle, by cause (FrameStats::culled_*).
inline void count_cull(ChunkCounts& counts, CullCause why) {
  ++counts.culled;
  counts.cause.add(why);
}

// `records` records of one triangle of a curved frame, by what its fit decided: counted per
// record, like FrameStats::triangles_binned, so that the counts compare with it.
inline void count_fit(ChunkCounts& counts, CurvedFit fit, std::uint64_t records) {
  counts.curved_planar += fit == CurvedFit::planar ? records : 0;
  counts.curved_misfit += fit == CurvedFit::misfit ? records : 0;
}

// A triangle with all three corners projected and inside the guard band. The snapped
// screen area then decides facing (for corners in front of the camera its sign is that of
// -dot(cross(v1 - v0, v2 - v0), v0), up to the 1/256 px snap) and rejects zero-area (pole)
// triangles; the bounding box rejects triangles between pixel centers. Both in integers,
// before any plane set-up or lighting; `Culled`: the SIMD cull has decided that already.
// `fitted`: in curved frames (Mode phong), the triangle's fit (its CurvedFit and
// ShadeStore::curved fields, from the curved set-up's group), else nullptr.
struct FittedSphere {
  CurvedFit fit;
  float fields[ShadeStore::kCurvedFields];
};
template <Shading Mode, bool Culled>
[[gnu::always_inline]] inline void set_up_projected(ChunkState c, const Triangle& tri, const CameraVertex* const v[3],
                                                    const FittedSphere* fitted = nullptr) {
  SnappedTriangle snapped;
  for (int k = 0; k < 3; ++k) {
    snapped.X[k] = v[k]->X;
    snapped.Y[k] = v[k]->Y;
  }
  if constexpr (Culled) {
    set_pixel_box(snapped, c.view.width, c.view.height);
  } else if (const CullCause why = snapped_cull_cause(snapped, c.view.width, c.view.height, c.view.drop_small);
             why != CullCause::kVisible) {
    count_cull(c.counts, why);
    return;
  }
  if (!to_band(snapped, c.view.band)) {
    count_cull(c.counts, CullCause::kOffScreen);
    return;
  }
  ScreenVertex sv[3];
  for (int k = 0; k < 3; ++k) sv[k] = {v[k]->sx, v[k]->sy, v[k]->iz, {0.0f, 0.0f, 0.0f}};
  corner_attributes<Mode>(c, tri, v, sv);
  PlaneSet planes;
  if (!make_planes(sv, attribute_planes(Mode), planes)) {
    count_cull(c.counts, CullCause::kZeroArea);
    return;
  }
  // Curved frames run Phong's set-up (one instance of these loops fewer) and add the sphere.
  if (Mode == Shading::phong && fitted) {
    std::copy_n(fitted->fields, ShadeStore::kCurvedFields, planes.curved);
    count_fit(c.counts, fitted->fit, 1);
  }
  store_triangle(snapped, planes, material(c.g, tri), c.sink, c.view.band);
  if constexpr (Mode == Shading::flat) queue_flat_light(c);
}

// A triangle with a corner not projected: behind the near plane or beyond the guard band.
// Culled in camera space, clipped against z >= 1, projected in double, and cut to the
// guard band by emit_triangle.
template <Shading Mode>
void set_up_clipped(ChunkState c, const Triangle& tri, const CameraVertex* const v[3]) {
  const float* p[3] = {v[0]->p, v[1]->p, v[2]->p};
  // Back-face and zero-area cull: dot(cross(v1 - v0, v2 - v0), v0) >= 0 (camera space).
  const float e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
  const float e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
  const float cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
              cz = e1[0] * e2[1] - e1[1] * e2[0];
  if (cx * p[0][0] + cy * p[0][1] + cz * p[0][2] >= 0) { count_cull(c.counts, CullCause::kBackFace); return; }
  if (p[0][2] < 1.0f && p[1][2] < 1.0f && p[2][2] < 1.0f) { count_cull(c.counts, CullCause::kOffScreen); return; }

  ClipVertex cv[3];
  for (int k = 0; k < 3; ++k) {
    for (int r = 0; r < 3; ++r) cv[k].p[r] = p[k][r];
    cv[k].attr[0] = cv[k].attr[1] = cv[k].attr[2] = 0;
  }
  corner_attributes<Mode>(c, tri, v, cv);
  ClipVertex poly[4];
  int n = 3;
  if (p[0][2] < 1.0f || p[1][2] < 1.0f || p[2][2] < 1.0f) {
    n = clip_near(cv, poly);
    ++c.counts.clipped;
  } else {
    for (int k = 0; k < 3; ++k) poly[k] = cv[k];
  }
  if (n < 3) { count_cull(c.counts, CullCause::kZeroArea); return; }  // two corners on z = 1, the third behind: a line
  ScreenVertex sv[4];
  for (int k = 0; k < n; ++k) sv[k] = project(c.view, poly[k]);
  ScreenVertex triple[3];
  well_conditioned_triple(sv, n, triple);
  PlaneSet planes;
  if (!make_planes(triple, attribute_planes(Mode), planes)) { count_cull(c.counts, CullCause::kZeroArea); return; }
  // Curved: the sphere of the whole (unclipped) triangle, so its pieces share it.
  CurvedFit fit = CurvedFit::sphere;
  if (Mode == Shading::phong && c.view.shading == Shading::curved) {
    const float n[3][3] = {{cv[0].attr[0], cv[0].attr[1], cv[0].attr[2]},
                           {cv[1].attr[0], cv[1].attr[1], cv[1].attr[2]},
                           {cv[2].attr[0], cv[2].attr[1], cv[2].attr[2]}};
    fit = fit_curved(p, n, planes.curved);
  }
  const TriangleMaterial mat = material(c.g, tri);
  int written = 0;
  for (int k = 1; k + 1 < n; ++k) {
    const double sx[3] = {sv[0].sx, sv[k].sx, sv[k + 1].sx};
    const double sy[3] = {sv[0].sy, sv[k].sy, sv[k + 1].sy};
    written += emit_triangle(sx, sy, planes, mat, c.view.width, c.view.height, c.view.band, c.sink);
  }
  count_fit(c.counts, fit, std::uint64_t(written));
  if (written == 0) count_cull(c.counts, CullCause::kOffScreen);
  else if constexpr (Mode == Shading::flat) queue_flat_light(c);
}

// A triangle's corners, projected on first use: pointers into the direct-mapped cache, or
// copies when two corners share a slot (a later corner would evict an earlier one).
[[gnu::always_inline]] inline void corners_of(ChunkState c, const Triangle& tri, CameraVertex copies[3],
                                              const CameraVertex* v[3]) {
  constexpr std::uint32_t kMask = VertexCache::kSlots - 1;
  const std::uint32_t i0 = tri.position[0], i1 = tri.position[1], i2 = tri.position[2];
  if (((i0 ^ i1) & kMask) && ((i1 ^ i2) & kMask) && ((i0 ^ i2) & kMask)) {
    v[0] = &camera_vertex(c.view, c.g, i0, c.cache);
    v[1] = &camera_vertex(c.view, c.g, i1, c.cache);
    v[2] = &camera_vertex(c.view, c.g, i2, c.cache);
  } else {
    copies[0] = camera_vertex(c.view, c.g, i0, c.cache);
    copies[1] = camera_vertex(c.view, c.g, i1, c.cache);
    copies[2] = camera_vertex(c.view, c.g, i2, c.cache);
    v[0] = &copies[0];
    v[1] = &copies[1];
    v[2] = &copies[2];
  }
}

// One triangle from its corners to its records (or to nothing: culled), corners projected
// on first use.
template <Shading Mode>
void set_up_any(ChunkState c, std::uint32_t t) {
  const Triangle& tri = c.triangles[t];
  CameraVertex copies[3];
  const CameraVertex* v[3];
  corners_of(c, tri, copies, v);
  if (all_projected(v)) set_up_projected<Mode, false>(c, tri, v);
  else set_up_clipped<Mode>(c, tri, v);
}

// A survivor of the cull, every corner in its slot (no tag checks, no evictions).
template <Shading Mode>
[[gnu::always_inline]] inline void set_up_survivor(ChunkState c, std::uint32_t t) {
  constexpr std::uint32_t kMask = VertexCache::kSlots - 1;
  const Triangle& tri = c.triangles[t];
  const CameraVertex* v[3] = {&c.cache.vertex[tri.position[0] & kMask], &c.cache.vertex[tri.position[1] & kMask],
                              &c.cache.vertex[tri.position[2] & kMask]};
  if (all_projected(v)) set_up_projected<Mode, true>(c, tri, v);
  else set_up_clipped<Mode>(c, tri, v);
}

// Room for the most records one more triangle can write.
inline bool sink_has_room(const TriangleSink& sink) { return sink.capacity - sink.count >= 2 * kMaxPiecesPerTriangle; }

// ShadeStore::curved's fields of lane i of `group`, as stored.
inline void curved_fields_of(const CurvedGroup& group, int i, float out[ShadeStore::kCurvedFields]) {
  for (int f = 0; f < ShadeStore::kCurvedFields; ++f) out[f] = float(group.curved[f][i]);
}

// A sphere patch's record (geometry/curved_setup.hpp, lane i of `group`): the triangle's
// edges when its snapped area is positive (its mesh coverage is drawn too), else edges that
// reject every pixel; the patch's box, moved into the band; Phong's planes re-based at it
// (pass 2 reads them only where the sphere cannot be taken), zero when the triangle is
// edge-on; the patch.
void store_patch(ChunkState c, const Triangle& tri, const CameraVertex* const v[3], const CurvedGroup& group, int i) {
  SnappedTriangle snapped;
  for (int k = 0; k < 3; ++k) {
    snapped.X[k] = v[k]->X;
    snapped.Y[k] = v[k]->Y;
  }
  // The mesh's own box (scissored to the view; empty when no center lies in it), moved
  // into the band with the rest below.
  set_pixel_box(snapped, c.view.width, c.view.height);
  std::int16_t mesh_box[4] = {std::int16_t(snapped.x0 - c.view.band.x), std::int16_t(snapped.y0 - c.view.band.y),
                              std::int16_t(snapped.x1 - c.view.band.x), std::int16_t(snapped.y1 - c.view.band.y)};
  // A patch's box lies in the guard band (curved_lanes.hpp): the conversions are exact.
  snapped.x0 = int(group.box[0][i]), snapped.y0 = int(group.box[1][i]);
  snapped.x1 = int(group.box[2][i]), snapped.y1 = int(group.box[3][i]);
  if (!to_band(snapped, c.view.band)) {
    count_cull(c.counts, CullCause::kOffScreen);
    return;
  }
  ScreenVertex sv[3];
  for (int k = 0; k < 3; ++k)
    sv[k] = {v[k]->sx, v[k]->sy, v[k]->iz, {float(group.n[k][0][i]), float(group.n[k][1][i]), float(group.n[k][2][i])}};
  PlaneSet planes;
  if (!make_planes(sv, ShadeStore::kPlanes, planes)) {
    planes.x0 = planes.y0 = 0;
    planes.attrs = ShadeStore::kPlanes;
    std::fill_n(planes.v, 4, 0.0), std::fill_n(planes.dx, 4, 0.0), std::fill_n(planes.dy, 4, 0.0);
  }
  curved_fields_of(group, i, planes.curved);
  store_triangle(snapped, planes, material(c.g, tri), c.sink, c.view.band);
  const std::uint32_t t = c.sink.first + c.sink.count - 1;
  if (group.front[i] == 0.0)
    for (auto& e : c.sink.raster[t].edge) e = {-1, 0, 0};
  float* block = c.sink.store.patch_block(t);
  for (int f = 0; f < ShadeStore::kPatchMeshBox; ++f) block[f] = float(group.block[f][i]);
  std::memcpy(block + ShadeStore::kPatchMeshBox, mesh_box, sizeof mesh_box);
  ++c.counts.curved_patches;
}

// Curved frames' triangles [begin, end) a group at a time; returns the first not set up
// (the sink is full). A convex fit with every corner projected becomes a sphere patch
// whichever way the triangle faces (a back face's patch can show at the silhouette, so the
// SIMD cull, which drops back faces, is not run); any other triangle takes Phong's set-up
// with its sphere, as before patches. Staging reads the corners (projected on first use),
// decides the clipped and the surely hidden, and gives the rest a lane; the records are
// then written in submission order, each triangle's corners read again (the cache holds
// the same bits whichever triangle filled a slot).
std::uint32_t set_up_curved(ChunkState c, std::uint32_t begin, std::uint32_t end) {
  enum class Path : unsigned char { clipped, hidden, lane };
  constexpr std::uint32_t kBlock = 2 * CurvedGroup::kSize;
  CurvedGroup group;
  Path path[kBlock];
  for (std::uint32_t first = begin; first < end;) {
    std::uint32_t last = first;
    int lanes = 0;
    for (; last < end && last - first < kBlock && lanes < CurvedGroup::kSize; ++last) {
      const Triangle& tri = c.triangles[last];
      CameraVertex copies[3];
      const CameraVertex* v[3];
      corners_of(c, tri, copies, v);
      Path& to = path[last - first];
      if (!all_projected(v)) {
        to = Path::clipped;
        continue;
      }
      float n[3][3];
      for (int k = 0; k < 3; ++k) corner_normal(c, tri, k, n[k]);
      const float* p[3] = {v[0]->p, v[1]->p, v[2]->p};
      const std::int64_t X[3] = {v[0]->X, v[1]->X, v[2]->X}, Y[3] = {v[0]->Y, v[1]->Y, v[2]->Y};
      const bool front = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]) > 0;
      if (!front && surely_hidden(p, n)) {
        to = Path::hidden;
        continue;
      }
      to = Path::lane;
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) group.p[k][a][lanes] = double(p[k][a]), group.n[k][a][lanes] = double(n[k][a]);
      group.front[lanes] = front ? 1.0 : 0.0;
      ++lanes;
    }
    // Lanes past the group's up to the widest row's next vector: finite, unread.
    for (int i = lanes; i % CurvedGroup::kWidestLanes != 0; ++i) {
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) group.p[k][a][i] = group.n[k][a][i] = a == 2 ? 1.0 : 0.0;
      group.front[i] = 0.0;
    }
    if (lanes > 0) c.view.curved_setup(group, lanes, c.view.width, c.view.height);
    int lane = 0;
    for (std::uint32_t t = first; t < last; ++t) {
      if (!sink_has_room(c.sink)) return t;
      const Triangle& tri = c.triangles[t];
      if (path[t - first] == Path::hidden) {
        count_cull(c.counts, CullCause::kBackFace);
        continue;
      }
      CameraVertex copies[3];
      const CameraVertex* v[3];
      corners_of(c, tri, copies, v);
      if (path[t - first] == Path::clipped) {
        set_up_clipped<Shading::phong>(c, tri, v);
        continue;
      }
      const int i = lane++;
      const CurvedFit fit = CurvedFit(int(group.fit[i]));
      if (fit == CurvedFit::sphere) {
        switch (PatchSetup(int(group.setup[i]))) {
          case PatchSetup::hidden: count_cull(c.counts, CullCause::kBackFace); continue;
          case PatchSetup::off_screen: count_cull(c.counts, CullCause::kOffScreen); continue;
          case PatchSetup::patch: store_patch(c, tri, v, group, i); continue;
          case PatchSetup::none: break;
        }
      }
      FittedSphere fitted{fit, {}};
      curved_fields_of(group, i, fitted.fields);
      set_up_projected<Shading::phong, false>(c, tri, v, &fitted);
    }
    first = last;
  }
  return end;
}

// Triangles [begin, end) through set_up_any while the sink has room; returns the first not
// set up.
template <Shading Mode>
std::uint32_t set_up_each(ChunkState c, std::uint32_t begin, std::uint32_t end) {
  std::uint32_t t = begin;
  for (; t < end && sink_has_room(c.sink); ++t) set_up_any<Mode>(c, t);
  return t;
}

// Whether the row's vector set-up takes this chunk's survivors: Gouraud and Phong (not
// curved) with every corner attribute in its slot, and the frame drawn whole (to_band
// keeps every triangle). The rest (flat's batch, bands, the curved fit) stays scalar.
template <Shading Mode>
bool vector_survivors(const ChunkState& c) {
  const BandWindow& b = c.view.band;
  return (Mode == Shading::gouraud || (Mode == Shading::phong && c.view.shading == Shading::phong)) &&
         c.view.survivor_setup && c.from_slots && b.x == 0 && b.y == 0 && b.width >= c.view.width &&
         b.height >= c.view.height;
}

// Survivors keep[i, kept) through the row's vector set-up, as many as surely find a record
// each (so set_up_survivors' room test would pass before every one); returns how many it
// took (0: keep[i] has a corner not projected, for set_up_survivor).
template <Shading Mode>
std::uint32_t set_up_vector(ChunkState c, const std::uint32_t* keep, std::uint32_t i, std::uint32_t kept) {
  const std::uint32_t room = c.sink.capacity - c.sink.count - 2 * kMaxPiecesPerTriangle + 1;
  const SurvivorBatch batch{c.triangles,   keep + i,       std::min(kept - i, room), c.cache.vertex,
                            c.cache.light, c.cache.normal, attribute_planes(Mode),   c.view.width,
                            c.view.height, c.g.specular,   c.g.specular_cut,         c.g.id};
  std::uint64_t zero_area = 0;
  const std::uint32_t done = c.view.survivor_setup(batch, c.sink, zero_area);
  c.counts.culled += zero_area;
  c.counts.cause.zero_area += zero_area;
  return done;
}

// Every corner is in the cache: cull a block at a time (SIMD), light the survivors'
// corners (Gouraud, from_slots), then set up the survivors in order (a vector at a time
// where vector_survivors). Triangles the cull drops count as culled only up to where the
// sink fills (the caller redoes the rest).
template <Shading Mode>
std::uint32_t set_up_survivors(ChunkState c, std::uint32_t begin, std::uint32_t end) {
  const TriangleCullFn cull = c.view.triangle_cull ? c.view.triangle_cull : &triangle_cull_scalar;
  const bool vector = vector_survivors<Mode>(c);
  std::uint32_t keep[kCullKeep];
  for (std::uint32_t block = begin; block < end; block += kCullBlock) {
    const std::uint32_t block_end = std::min(end, block + kCullBlock);
    CullCounts dropped;
    const std::uint32_t kept =
        cull(c.triangles, block, block_end, c.cache.vertex, c.view.width, c.view.height, c.view.drop_small, keep, dropped);
    if (Mode == Shading::gouraud && c.from_slots) light_kept_corners(c.view, c.g, c.triangles, keep, kept, c.cache);
    for (std::uint32_t i = 0; i < kept;) {
      if (!sink_has_room(c.sink)) {
        // The block's causes cover triangles the caller redoes: count only those before
        // keep[i], one by one (rare: only when clipping made more records than planned).
        c.counts.culled += keep[i] - block - i;
        std::uint32_t again[kCullKeep];
        CullCounts before;
        triangle_cull_scalar(c.triangles, block, keep[i], c.cache.vertex, c.view.width, c.view.height,
                             c.view.drop_small, again, before);
        c.counts.cause += before;
        return keep[i];
      }
      if (vector) {
        const std::uint32_t done = set_up_vector<Mode>(c, keep, i, kept);
        i += done;
        if (done > 0) continue;
      }
      set_up_survivor<Mode>(c, keep[i]);
      ++i;
    }
    c.counts.culled += block_end - block - kept;
    c.counts.cause += dropped;
  }
  return end;
}

// Every triangle of the chunk, through the survivor path when every corner is cached.
template <Shading Mode>
std::uint32_t set_up_in_mode(ChunkState c, bool cached, std::uint32_t begin, std::uint32_t end) {
  return cached ? set_up_survivors<Mode>(c, begin, end) : set_up_each<Mode>(c, begin, end);
}

// Triangles [0, n) of `tris` (the chunk's; `first` its first's index in the mesh), as
// setup_triangles; returns the first not set up. Triangles of clusters skipped whole are
// counted as culled up to where the set-up stops (the caller redoes the rest).
std::uint32_t setup_chunk(const ViewSetup& view, const InstanceGeometry& g, const Triangle* tris, std::uint32_t first,
                          std::uint32_t n, VertexCache& cache, TriangleSink& sink, ChunkCounts& counts) {
  std::uint32_t outside[LiveRuns::kMax + 1];
  const LiveRuns runs = live_runs(g.clusters, first, n, outside);
  const ChunkCorners corners = g.clusters.clusters ? project_cluster_vertices(view, g, first, runs, cache)
                                                   : project_chunk_vertices(view, g, tris, n, cache);
  FlatLights flat;
  const ChunkState c{view, g, tris, cache, sink, counts, flat, corners.cached && corners.paired};
  auto set_up = [&](std::uint32_t begin, std::uint32_t end) {
    switch (view.shading) {
      case Shading::flat: return set_up_in_mode<Shading::flat>(c, corners.cached, begin, end);
      case Shading::gouraud: return set_up_in_mode<Shading::gouraud>(c, corners.cached, begin, end);
      case Shading::curved: return set_up_curved(c, begin, end);
      default: return set_up_in_mode<Shading::phong>(c, corners.cached, begin, end);
    }
  };
  // The gap before run r (r == runs.count: after the last) of `triangles` skipped.
  auto count_skipped = [&](int r, std::uint32_t triangles) {
    counts.culled += triangles;
    counts.cause.outside_cluster += outside[r];
    counts.cause.back_cluster += triangles - outside[r];
  };
  std::uint32_t next = n, done = 0;
  for (int r = 0; r < runs.count && next == n; ++r) {
    count_skipped(r, runs.begin[r] - done);
    const std::uint32_t stop = set_up(runs.begin[r], runs.end[r]);
    if (stop < runs.end[r]) next = stop;
    done = runs.end[r];
  }
  if (next == n) count_skipped(runs.count, n - done);
  flush_flat_lights(view, g, flat, sink);
  return next;
}

}  // namespace

std::uint32_t setup_triangles(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin,
                              std::uint32_t end, VertexCache& cache, TriangleSink& sink, ChunkCounts& counts) {
  if (g.triangles) return begin + setup_chunk(view, g, g.triangles + begin, begin, end - begin, cache, sink, counts);
  // Borrowed triangles in another layout: read in pieces of kStaged (a chunk is at most
  // that many, so one piece), each set up as a chunk of its own; a piece's output does not
  // depend on where it starts (the caches hold the same bits whichever path filled them).
  for (std::uint32_t first = begin; first < end;) {
    const std::uint32_t n = std::min(end - first, VertexCache::kStaged);
    for (std::uint32_t t = 0; t < n; ++t) cache.staged[t] = load_triangle(g.mesh, first + t);
    const std::uint32_t done = setup_chunk(view, g, cache.staged, first, n, cache, sink, counts);
    if (done < n) return first + done;
    first += n;
  }
  return end;
}

}  // namespace facet::pipeline
