#include "reference/clip_near.hpp"

namespace facet::reference {
namespace {

bool inside(const ReferenceCorner& v) { return v.position.z >= kNearZ; }

// The point where segment kept -> dropped meets z = kNearZ: t = (1 - z_kept) / (z_dropped
// - z_kept) lies in (0, 1] because z_kept >= 1 > z_dropped.
ReferenceCorner cut(const ReferenceCorner& kept, const ReferenceCorner& dropped) {
  const double t = (kNearZ - kept.position.z) / (dropped.position.z - kept.position.z);
  ReferenceCorner v;
  v.position = kept.position + t * (dropped.position - kept.position);
  v.position.z = kNearZ;  // exactly on the plane, whatever the rounding of the line above
  v.normal = kept.normal + t * (dropped.normal - kept.normal);
  v.illumination = kept.illumination + t * (dropped.illumination - kept.illumination);
  return v;
}

}  // namespace

int clip_near(const CameraTriangle& in, std::array<CameraTriangle, 2>& out) {
  std::array<ReferenceCorner, 4> polygon;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const ReferenceCorner& a = in[i];
    const ReferenceCorner& b = in[(i + 1) % 3];
    // Sutherland-Hodgman, edge a -> b: emit a if kept, then the crossing if the edge
    // crosses the plane. At most 4 corners come out of one plane and a triangle.
    // The crossing is emitted only where the edge crosses strictly: a corner exactly on
    // the plane is its own crossing, and cutting there too would duplicate it.
    if (inside(a)) polygon[n++] = a;
    const double za = a.position.z, zb = b.position.z;
    if ((za > kNearZ && zb < kNearZ) || (za < kNearZ && zb > kNearZ))
      polygon[n++] = inside(a) ? cut(a, b) : cut(b, a);
  }
  if (n < 3) return 0;
  out[0] = {polygon[0], polygon[1], polygon[2]};
  if (n == 3) return 1;
  out[1] = {polygon[0], polygon[2], polygon[3]};
  return 2;
}

}  // namespace facet::reference
