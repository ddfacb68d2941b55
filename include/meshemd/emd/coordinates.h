#pragma once
/// \file coordinates.h
/// The baseline the paper compares against (Wang et al. 2012, ref. [34]; SPEC §8): EMD of the
/// three coordinate functions x, y, z separately. Filters act on each coordinate and the
/// results are positions directly (no reconstruction). Pose-dependent by construction.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "meshemd/emd/emd.h"

namespace meshemd {

struct CoordinateDecomposition {
  std::array<Decomposition, 3> axis;  ///< x, y, z
  /// IMFs present in all three coordinates.
  int levels() const;
};

CoordinateDecomposition emd_coordinates(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                        const EmdOptions& options = {}, const EmdProgress& progress = {});

/// Positions sum_i gains[i] f_i + r per coordinate (Eq. 19 on x, y, z).
Eigen::MatrixXd apply_gains(const CoordinateDecomposition& d, const std::vector<double>& gains);
/// Per-vertex gains (#V by K), for local filtering.
Eigen::MatrixXd apply_local_gains(const CoordinateDecomposition& d, const Eigen::MatrixXd& per_vertex_gains);

/// The positions of residue r_k (k = 0: the input; clipped to the IMFs present).
Eigen::MatrixXd coordinate_residue(const CoordinateDecomposition& d, int k);

}  // namespace meshemd
