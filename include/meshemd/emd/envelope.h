#pragma once
/// \file envelope.h
/// Thin-plate (biharmonic) interpolation through constrained vertices, the envelopes of EMD on
/// surfaces (paper §4.1.2, Eq. 6-8; SPEC §3).
///
/// Energy: Phi^T Q Phi with Q = L^T M^{-1} L (L the cotan Laplacian, M the mixed Voronoi mass
/// matrix): the discrete integral of (Delta_M Phi)^2, the symmetric form of "L^2" in Eq. 8.
/// Constraints Phi_C = values_C are imposed by direct elimination: Q_FF Phi_F = -Q_FC g_C.
/// The eliminated system is kept on the fixed pattern of Q (the constrained rows and columns
/// keep only their diagonal, Q_cc Phi_c = Q_cc g_c; their other entries become explicit
/// zeros), so its symbolic analysis is done once per mesh and each new constraint set costs
/// one numeric factorisation. A component without any constraint gets the constant `fallback`.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "meshemd/operators/surface_operators.h"
#include "meshemd/solver/cholesky.h"

namespace meshemd {

class ThinPlateInterpolator {
 public:
  explicit ThinPlateInterpolator(const SurfaceOperators& ops);

  /// Phi minimising the thin-plate energy with Phi_i = values_i where constrained[i] != 0.
  /// Components with no constrained vertex are set to fallback[component].
  /// \throw SolverError if the factorisation fails.
  Eigen::VectorXd interpolate(const Eigen::VectorXd& values, const std::vector<char>& constrained,
                              const std::vector<double>& fallback);

  /// The energy matrix Q (#V by #V, symmetric positive semidefinite).
  const Eigen::SparseMatrix<double>& energy_matrix() const { return Q_; }
  std::int64_t factorizations() const { return solver_.factorizations(); }
  std::int64_t analyses() const { return solver_.analyses(); }

 private:
  const MeshTopology* topology_;
  Eigen::SparseMatrix<double> Q_;  // full symmetric storage, compressed
  Eigen::SparseMatrix<double> work_;
  Eigen::VectorXd diag_;
  CholeskySolver solver_;
};

}  // namespace meshemd
