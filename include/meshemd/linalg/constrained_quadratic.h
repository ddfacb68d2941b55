#pragma once
/// \file constrained_quadratic.h
/// min_x x^T A x - 2 b^T x subject to x_i = values_i for the fixed unknowns i, by direct
/// elimination: A_FF x_F = b_F - A_FC values_C. A is symmetric positive semidefinite and
/// positive definite on every free block that is solved for. These are the envelope problems
/// of EMD (the thin-plate energy through the extrema, paper Eq. 6-8) and of FPMD (Eq. 12 and
/// 15, soft feature constraints folded into A and b). The precompute is the symbolic analysis
/// of A's pattern, done once; each solve is one numeric factorisation of the eliminated system
/// and one solve, whatever the constraint set, and new values of A on the same pattern cost no
/// new analysis.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cstdint>
#include <memory>
#include <vector>

#include "meshemd/execution_policy.h"

namespace meshemd {

class ConstrainedQuadraticSolver;  // src/linalg/constrained_quadratic_solver.h

class ConstrainedQuadratic {
 public:
  /// A: square, symmetric (both triangles stored). `execution`: the threads and settings every
  /// call may use. \throw InvalidInput if A is not square.
  explicit ConstrainedQuadratic(const Eigen::SparseMatrix<double>& A, const ExecutionPolicy& execution = {});
  ~ConstrainedQuadratic();
  ConstrainedQuadratic(ConstrainedQuadratic&&) noexcept;
  ConstrainedQuadratic& operator=(ConstrainedQuadratic&&) noexcept;

  /// x minimising the energy with x_i = values_i wherever fixed[i] != 0 (b, fixed and values
  /// have one entry per unknown). \throw InvalidInput for sizes that do not match,
  /// SolverError if the free block is not positive definite.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const std::vector<char>& fixed, const Eigen::VectorXd& values);
  /// New values of A (the same pattern: no new analysis; another pattern is analysed again).
  void set_matrix(const Eigen::SparseMatrix<double>& A);

  Eigen::Index size() const;
  std::int64_t analyses() const;        ///< symbolic analyses so far
  std::int64_t factorizations() const;  ///< numeric factorisations so far

 private:
  std::unique_ptr<ConstrainedQuadraticSolver> impl_;
  ExecutionPolicy execution_;
};

}  // namespace meshemd
