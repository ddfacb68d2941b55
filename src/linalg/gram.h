#pragma once
/// \file gram.h
/// The weighted Gram matrix A = L^T diag(w) L of a sparse L, the product every system of the
/// method is built from (the envelopes' L^T L, the thin-plate L^T M^{-1} L, the
/// reconstruction's L^T L + D). Eigen's sparse product goes through a row-major temporary and
/// a conversion; this one writes the compressed columns directly, on the machine's cores
/// (column j = sum over the rows k of column j of L_kj w_k (row k of L)).
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <vector>

namespace meshemd {

/// L^T diag(w) L (L^T L if `row_weights` is null), n x n for an m x n L. The pattern is the
/// structural one (explicit zeros of L count, nothing is pruned), so it is the pattern of
/// Eigen's `L.transpose() * L`; rows sorted, compressed. `threads` as in parallel_chunks.
Eigen::SparseMatrix<double> gram(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd* row_weights = nullptr,
                                 int threads = 0);
/// The same for an L stored by rows (as the FPMD weights are built), without converting it
/// first: the product needs L both by columns and by rows, and one of the two is the input.
Eigen::SparseMatrix<double> gram(const Eigen::SparseMatrix<double, Eigen::RowMajor>& L,
                                 const Eigen::VectorXd* row_weights = nullptr, int threads = 0);

/// The product of one sparsity pattern, analysed once. FPMD builds a new L^T L on the same
/// pattern at every level (the edge-aware weights change, the 1-ring does not): the pattern of
/// A and L's entries by columns are found once here, and each product is then the numeric pass
/// alone (no markers, no sorting, no storage conversion). Same values as gram(), bit for bit.
/// (gram() keeps its own one-pass product: through a GramProduct analysed and applied once,
/// the cotan Laplacian's product at 416k took 138-155 ms against 110-131 ms.)
class GramProduct {
 public:
  using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  /// \pre L compressed.
  explicit GramProduct(const RowMajorMatrix& L, int threads = 0);
  /// True if L has the pattern this product was analysed for.
  bool matches(const RowMajorMatrix& L) const;
  /// L^T diag(w) L; throws InvalidInput if L does not match.
  Eigen::SparseMatrix<double> operator()(const RowMajorMatrix& L, const Eigen::VectorXd* row_weights = nullptr) const;

 private:
  int rows_ = 0, cols_ = 0, threads_ = 0;
  std::vector<int> l_outer_, l_inner_;        // L's pattern (by rows)
  std::vector<int> c_outer_, c_row_, c_src_;  // L by columns: row and position in L's values
  std::vector<int> a_outer_, a_inner_;        // the product's pattern
};

}  // namespace meshemd
