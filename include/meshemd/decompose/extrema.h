#pragma once
/// \file extrema.h
/// Local extrema of a per-vertex function (paper §4.1.1 and §4.2.1.2).
#include <Eigen/Core>
#include <vector>

#include "meshemd/operators/topology.h"

namespace meshemd {

struct Extrema {
  std::vector<int> maxima;  ///< ascending vertex indices
  std::vector<int> minima;
};

/// The lists of per-vertex flags (bit 0: maximum, bit 1: minimum), ascending; for extremum
/// tests that flag the vertices in parallel.
Extrema extrema_from_flags(const std::vector<char>& flags);

/// 1-ring extrema: v_i is a maximum if g_i >= g_j for every 1-ring neighbour j, a minimum if
/// g_i <= g_j (§4.1.1). Vertices without neighbours are neither. Ties count, so on a plateau
/// every vertex is both. Values closer than `tolerance` count as equal (ties), so that
/// round-off on flat regions (where s is 0 up to 1e-17) cannot decide which vertices are
/// extrema: without it, a rotated copy of a CAD model gets different extrema.
Extrema find_extrema(const MeshTopology& topology, const Eigen::VectorXd& g, double tolerance = 0.0);

/// Extrema that are not plateau vertices: at least one neighbour differs by more than
/// `tolerance`. Counts "real" oscillations where a function is flat (0 on CAD faces).
Extrema find_strict_extrema(const MeshTopology& topology, const Eigen::VectorXd& g, double tolerance);

/// Number of maxima and minima that are not the global ones of their component: 0 means the
/// function is "monotonic" on the surface (only one maximum and one minimum per component).
int count_interior_extrema(const MeshTopology& topology, const Extrema& extrema);

}  // namespace meshemd
