#pragma once
/// \file cholesky_solver.h
/// Sparse Cholesky factorisation of a symmetric positive definite matrix: SuiteSparse CHOLMOD
/// (supernodal or simplicial, CHOLMOD's choice) in builds with MESHEMD_WITH_CHOLMOD, else
/// Eigen's SimplicialLDLT. The symbolic analysis (fill-reducing ordering) and the numeric
/// factorisation are separate steps, so that a matrix whose values change on a fixed pattern is
/// analysed once (the precompute) and only refactorised; a solve takes any number of
/// right-hand sides at once.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cstdint>
#include <memory>
#include <string>

#include "meshemd/execution_policy.h"

namespace meshemd {

class SparseCholesky;  // src/linalg/sparse_cholesky.h

class CholeskySolver {
 public:
  /// `execution`: the threads and settings every call of this solver may use.
  explicit CholeskySolver(Ordering ordering = Ordering::Default, const ExecutionPolicy& execution = {});
  ~CholeskySolver();
  CholeskySolver(CholeskySolver&&) noexcept;
  CholeskySolver& operator=(CholeskySolver&&) noexcept;

  /// Symbolic analysis of the pattern of the symmetric matrix A (its lower triangle is read).
  /// \throw SolverError if A is not square or the analysis fails.
  void analyze(const Eigen::SparseMatrix<double>& A);
  /// Numeric factorisation of A, which must have the analysed pattern.
  /// \throw SolverError without a matching analysis, or if A is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// analyze() and factorize().
  void compute(const Eigen::SparseMatrix<double>& A);
  /// X with A X = B, for every column of B (#rows by any number of columns).
  /// \throw SolverError before a factorisation, for a B of the wrong size, or if X is not finite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  bool factorized() const;
  Eigen::Index rows() const;
  std::int64_t analyses() const;        ///< symbolic analyses so far
  std::int64_t factorizations() const;  ///< numeric factorisations so far
  /// "cholmod" or "eigen-simplicial-ldlt".
  static std::string backend();

 private:
  std::unique_ptr<SparseCholesky> impl_;
  ExecutionPolicy execution_;
};

}  // namespace meshemd
