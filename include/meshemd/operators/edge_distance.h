#pragma once
/// \file edge_distance.h
/// Shortest-path distances along mesh edges (Dijkstra), an upper bound of geodesic distance.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// Distance from the nearest source vertex along edges; +inf where unreachable or beyond
/// `max_distance` (the search stops there).
Eigen::VectorXd edge_distance(const Mesh& mesh, const MeshTopology& topology, const std::vector<int>& sources,
                              double max_distance = std::numeric_limits<double>::infinity());

/// Multi-source Dijkstra from `sources` that also reports, per vertex, which source is nearest.
void edge_voronoi(const Mesh& mesh, const MeshTopology& topology, const std::vector<int>& sources,
                  Eigen::VectorXd& distance, std::vector<int>& nearest_source);

}  // namespace meshemd
