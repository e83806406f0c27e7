// Curved frames' set-up a group of triangles at a time: the triangles are staged in
// structure-of-arrays form, their sphere fits and patches computed a vector of double lanes
// at a time (geometry/curved_lanes.hpp), and the records stored one triangle at a time in
// submission order (geometry_stage.cpp). One build per SIMD row of the kernel table
// (kernels/kernels.hpp); the scalar row, and any row without one, runs
// curved_setup_scalar, which computes the same bits a lane at a time.
#pragma once

#include "geometry/curved_fit.hpp"
#include "records/triangle_records.hpp"

namespace facet::pipeline {

struct CurvedGroup {
  static constexpr int kWidestLanes = 8;  // the most double lanes a row has (AVX-512)
  static constexpr int kSize = 32;        // a multiple of every row's double lanes
  // Inputs: p[k][a], n[k][a]: corner k's camera-space position and unit normal,
  // coordinate a; front: 1 where the snapped triangle faces the camera, else 0.
  alignas(64) double p[3][3][kSize], n[3][3][kSize];
  alignas(64) double front[kSize];
  // Results: CurvedFit and PatchSetup as numbers, ShadeStore::curved's fields, and where
  // the outcome is a patch its pixel box (integer-valued) and ShadeStore::patch's block up
  // to the mesh box.
  alignas(64) double fit[kSize], setup[kSize];
  alignas(64) double curved[ShadeStore::kCurvedFields][kSize];
  alignas(64) double box[4][kSize];
  alignas(64) double block[ShadeStore::kPatchMeshBox][kSize];
};

// Computes lanes [0, count) of `group` for a width x height frame; lanes up to the next
// multiple of the row's width must hold finite inputs (their results are not read).
using CurvedSetupFn = void (*)(CurvedGroup& group, int count, int width, int height);

void curved_setup_scalar(CurvedGroup& group, int count, int width, int height);

}  // namespace facet::pipeline
