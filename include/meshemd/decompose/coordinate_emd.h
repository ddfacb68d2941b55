#pragma once
/// \file decompose/coordinate_emd.h
/// The baseline the paper compares against (Wang et al. 2012, ref. [34]; docs/method.md §8): EMD of the
/// three coordinate functions x, y, z separately. Filters act on each coordinate and the
/// results are positions directly (no reconstruction). Pose-dependent by construction.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "meshemd/decompose/emd.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd {

struct CoordinateDecomposition {
  std::array<Decomposition, 3> axis;  ///< x, y, z
  /// IMFs present in all three coordinates.
  int levels() const;
};

CoordinateDecomposition emd_coordinates(const SurfaceOperators& ops, const Eigen::MatrixXd& V,
                                        const EmdOptions& options = {}, const EmdProgress& progress = {});

/// The positions of residue r_k (k = 0: the input; clipped to the IMFs present).
Eigen::MatrixXd coordinate_residue(const CoordinateDecomposition& d, int k);

}  // namespace meshemd
