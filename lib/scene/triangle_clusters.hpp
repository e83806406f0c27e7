// A model's triangle clusters (facet::TriangleCluster), made once per prepared scene.
#pragma once

#include <vector>

#include "facet/prepared_scene.hpp"

namespace facet {

// Appends the clusters of `model`'s triangles, kClusterTriangles at a time, to `out`.
// The model is valid (validate()): every index in range, every coordinate finite.
void append_triangle_clusters(const Model& model, std::vector<TriangleCluster>& out);

}  // namespace facet
