// Clusters skipped whole (SkipSettings::cluster_cull): a run of kClusterTriangles triangles
// of a prepared model is skipped whole, before its corners are transformed, when its
// bounds (facet::TriangleCluster) prove that the cull would drop every one of its
// triangles as facing away, or as outside the view. docs/design.md section 4, "Clusters
// skipped whole", derives the test; in short, for an instance with model-to-camera map
// p -> M p + t:
//
//   - every triangle's unit normal n_i (camera space, the direction of cof(M) times the
//     model normal) lies within s = kappa(M) spread of the axis a = cof(M) axis / |...|,
//     and every corner within R = sigma_max(M) radius of the center C = M center + t, so
//     every triangle's plane passes at a distance m >= a.C - R - s (|C| + R) behind the eye;
//   - the snapped area the cull tests is -h^2 (p0 . cross) / (z0 z1 z2) up to the error
//     of rounding each corner to 1/256 px and of the float transform and projection
//     (delta per coordinate): with the plane at distance m, |ideal area| >= 2 h^2 A m /
//     z_hi^3, and the error is below 4 sqrt(2) delta L + 8 delta^2 for a triangle whose
//     projected edges are at most L; a margin m above the resulting bound (m_need) leaves
//     every snapped area negative: a back face for the exact cull, at any snap.
//
// A cluster whose ball projects, delta inside, beyond one edge of the view (the line
// through the last pixel centers) is skipped too: no triangle's box holds a pixel center.
//
// Only runs entirely in front of the near plane and inside the guard band qualify, so
// that every corner is projected and the cull's snapped test is the one that would run.
#pragma once

#include "facet/prepared_scene.hpp"
#include "geometry/camera_space.hpp"

namespace facet::pipeline {

// The instance's part of the test, once per instance and frame. clusters: its model's (a
// prepared scene's), else nullptr; `skip` false: none is skipped (no clusters, the switch
// off, a curved frame, or a transform whose singular values cannot be bounded away from 0).
struct ClusterCull {
  const TriangleCluster* clusters = nullptr;
  bool skip = false;
  // Which tests can pass for some cluster of the instance (from its bounding ball): the
  // facing test not when even its model's best half height is too small for the margin
  // there (a dense mesh far away), the view test not when the ball is inside the view.
  bool back_possible = false, outside_possible = false;
  double m[3][3], t[3], cof[3][3];
  double sigma_min, sigma_max, kappa;
  double eta;  // bound on a transformed corner's float error, over the whole model
  double h, half_w, half_h, band_limit;
  // The view test's four lines x / z = k (left, right) and y / z = k (top, bottom), each
  // delta_max beyond the outermost pixel centers, and sqrt(1 + k^2).
  double line_k[4], line_norm[4];
};

// The instance's ball: `center` (camera space) and `radius`, its model's extent and best
// half height (PreparedScene::ClusterSummary). width x height: the whole frame's
// (projection and snapping are the frame's).
struct InstanceBall {
  double center[3], radius, model_extent, best_half_height;
};
ClusterCull cluster_cull_for(const InstanceTransform& xf, const TriangleCluster* clusters, const InstanceBall& ball,
                             bool skip, int width, int height);

// What the cull would do with every triangle of cluster k: drop it as facing away (back),
// or as holding no pixel center of the view (outside), or kept: not known for every one.
enum class ClusterFate { kept, back, outside };
ClusterFate cluster_fate(const ClusterCull& cc, const TriangleCluster& k);

}  // namespace facet::pipeline
