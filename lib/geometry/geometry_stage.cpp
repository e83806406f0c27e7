#include "geometry/geometry_stage.hpp"

#include <cmath>

#include "tile/illumination.hpp"
#include "tile/simd_traits.hpp"

namespace facet::pipeline {

namespace {

using Ops = simd::Lane1Ops;

std::uint32_t pack_rgba(const Color8& c, float intensity) {
  auto channel = [&](std::uint8_t v) {
    const float x = std::floor(float(v) * intensity + 0.5f);
    return std::uint32_t(x >= 255.0f ? 255.0f : (x < 0 ? 0.0f : x));
  };
  return channel(c.r) | channel(c.g) << 8 | channel(c.b) << 16 | 0xff000000u;
}

std::uint32_t material_rgba(const Color8& c) {
  return std::uint32_t(c.r) | std::uint32_t(c.g) << 8 | std::uint32_t(c.b) << 16 | 0xff000000u;
}

float illuminate1(const ViewSetup& view, const float p[3], const float n_in[3], float specular) {
  const float len = std::sqrt(n_in[0] * n_in[0] + n_in[1] * n_in[1] + n_in[2] * n_in[2]);
  const float inv = len > 0 ? 1.0f / len : 0.0f;
  const Ops::F P[3] = {p[0], p[1], p[2]};
  const Ops::F N[3] = {n_in[0] * inv, n_in[1] * inv, n_in[2] * inv};
  return simd::illuminate<Ops>(*view.lights, P, N, specular, specular != kMatte).v;
}

// A clip-space vertex: camera position and the attributes that travel with it.
struct ClipVertex {
  float p[3];
  float attr[3];
};

// Sutherland-Hodgman against z >= 1; attributes are affine over the triangle, so
// interpolating them linearly along the cut edge in camera space is exact.
int clip_near(const ClipVertex in[3], ClipVertex out[4]) {
  int m = 0;
  for (int i = 0; i < 3; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % 3];
    const float da = a.p[2] - 1.0f, db = b.p[2] - 1.0f;
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      const float t = da / (da - db);
      ClipVertex& c = out[m++];
      for (int k = 0; k < 3; ++k) {
        c.p[k] = a.p[k] + t * (b.p[k] - a.p[k]);
        c.attr[k] = a.attr[k] + t * (b.attr[k] - a.attr[k]);
      }
      c.p[2] = 1.0f;
    }
  }
  return m;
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

void transform_positions(const InstanceTransform& xf, const Model& m, std::uint32_t begin, std::uint32_t end,
                         float* out) {
  for (std::uint32_t i = begin; i < end; ++i) {
    const Vec3& p = m.positions[i];
    for (int r = 0; r < 3; ++r) out[3 * i + r] = xf.m[r][0] * p.x + xf.m[r][1] * p.y + xf.m[r][2] * p.z + xf.t[r];
  }
}

void transform_normals(const InstanceTransform& xf, const Model& m, std::uint32_t begin, std::uint32_t end,
                       float* out) {
  for (std::uint32_t i = begin; i < end; ++i) {
    const Vec3& n = m.normals[i];
    for (int r = 0; r < 3; ++r) out[3 * i + r] = xf.n[r][0] * n.x + xf.n[r][1] * n.y + xf.n[r][2] * n.z;
  }
}

void light_corners(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin, std::uint32_t end,
                   float specular, float* out) {
  for (std::uint32_t c = begin; c < end; ++c)
    out[c] = illuminate1(view, g.position + 3 * g.corners.position[c], g.normal + 3 * g.corners.normal[c], specular);
}

std::uint32_t setup_triangles(const ViewSetup& view, const InstanceGeometry& g, std::uint32_t begin,
                              std::uint32_t end, TriangleSink& sink, ChunkCounts& counts) {
  const Model& model = *g.model;
  const int attrs = view.shading == Shading::flat ? 0 : view.shading == Shading::gouraud ? 1 : 3;
  std::uint32_t t = begin;
  for (; t < end; ++t) {
    if (sink.capacity - sink.count < std::uint32_t(2 * kMaxPiecesPerTriangle)) break;
    const Triangle& tri = model.triangles[t];
    const float* p[3] = {g.position + 3 * tri.position[0], g.position + 3 * tri.position[1],
                         g.position + 3 * tri.position[2]};
    // Back-face and zero-area cull: dot(cross(v1 - v0, v2 - v0), v0) >= 0 (camera space).
    const double e1[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1], double(p[1][2]) - p[0][2]};
    const double e2[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1], double(p[2][2]) - p[0][2]};
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    if (cx * p[0][0] + cy * p[0][1] + cz * p[0][2] >= 0) { ++counts.culled; continue; }
    if (p[0][2] < 1.0f && p[1][2] < 1.0f && p[2][2] < 1.0f) { ++counts.culled; continue; }

    TriangleMaterial mat{material_rgba(tri.color), g.specular, g.id};
    ClipVertex cv[3];
    for (int k = 0; k < 3; ++k) {
      for (int r = 0; r < 3; ++r) cv[k].p[r] = p[k][r];
      cv[k].attr[0] = cv[k].attr[1] = cv[k].attr[2] = 0;
    }
    if (view.shading == Shading::flat) {
      // Once per triangle: the original triangle's centroid, the normalized mean normal.
      float c[3], n[3];
      for (int r = 0; r < 3; ++r) {
        c[r] = (p[0][r] + p[1][r] + p[2][r]) * (1.0f / 3.0f);
        n[r] = g.normal[3 * tri.normal[0] + r] + g.normal[3 * tri.normal[1] + r] + g.normal[3 * tri.normal[2] + r];
      }
      mat.rgba = pack_rgba(tri.color, illuminate1(view, c, n, g.specular));
    } else if (view.shading == Shading::gouraud) {
      for (int k = 0; k < 3; ++k) cv[k].attr[0] = g.corner_light[g.corners.corner_of[3 * t + k]];
    } else {
      for (int k = 0; k < 3; ++k)
        for (int r = 0; r < 3; ++r) cv[k].attr[r] = g.normal[3 * tri.normal[k] + r];
    }

    ClipVertex poly[4];
    int n = 3;
    if (p[0][2] < 1.0f || p[1][2] < 1.0f || p[2][2] < 1.0f) {
      n = clip_near(cv, poly);
      ++counts.clipped;
    } else {
      for (int k = 0; k < 3; ++k) poly[k] = cv[k];
    }
    ScreenVertex sv[4];
    for (int k = 0; k < n; ++k) sv[k] = project(view, poly[k]);
    PlaneSet planes;
    if (!make_planes(sv, attrs, planes)) { ++counts.culled; continue; }
    int written = 0;
    for (int k = 1; k + 1 < n; ++k) {
      const double sx[3] = {sv[0].sx, sv[k].sx, sv[k + 1].sx};
      const double sy[3] = {sv[0].sy, sv[k].sy, sv[k + 1].sy};
      written += emit_triangle(sx, sy, planes, mat, view.width, view.height, sink);
    }
    if (written == 0) ++counts.culled;
  }
  return t;
}

}  // namespace facet::pipeline
