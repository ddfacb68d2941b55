#pragma once
// FPMD's envelope system (paper Eq. 12-15), the piece of fpmd() that tests and benchmarks
// build on its own: the edge-aware Laplacian of a level and the energy's matrix and right side.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "meshemd/decompose/fpmd.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd {

/// Edge-aware Laplacian of level g (Eq. 13-14): rows L_ii = sum_j w_ij, L_ij = -w_ij.
Eigen::SparseMatrix<double> edge_aware_laplacian(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                                 const std::vector<char>& is_feature, const FpmdOptions& options);

/// The envelope energy of the first FPMD level (Eq. 12): A = L^T L + λ² D_G and b = λ² D_G g,
/// with L the edge-aware Laplacian of g and D_G the feature indicator.
struct FpmdEnvelopeSystem {
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
};
FpmdEnvelopeSystem fpmd_envelope_system(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                        const std::vector<char>& is_feature, const FpmdOptions& options);

}  // namespace meshemd
