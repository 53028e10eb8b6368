#pragma once
// The cluster hierarchy of the solver: a binary tree over the input patches,
// split at the median of the patches' box centres along the widest axis of
// those centres, and what the cluster links need to know of a node (a cluster
// or a patch).

#include <cstdint>

#include "radiosity/solver.h"

namespace radiosity {

/// Builds sol.clusters, sol.cluster_patches and sol.patch_cluster over
/// sol.patches. No cluster for fewer than two
/// patches. Each cluster's radiosity starts as the area average of its
/// patches' emission. `plane_tol` (scene units) decides whether a cluster is
/// planar.
void build_clusters(Solution& sol, double plane_tol);

/// The area, box, radiosity and sample key of a node.
double node_area(const Solution& sol, NodeId n);
lcts::Aabb node_box(const Solution& sol, NodeId n);
const lcts::Vec3& node_radiosity(const Solution& sol, NodeId n);
std::uint64_t node_key(const Solution& sol, NodeId n);

/// Pulls every cluster's radiosity up from its children (area average).
void pull_cluster_radiosity(Solution& sol);

}  // namespace radiosity
