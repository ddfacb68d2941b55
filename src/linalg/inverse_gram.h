#pragma once
// G = B^T A^{-1} B for a sparse B (a few non-zeros per column) on a CHOLMOD supernodal LL'
// factor of A (P A P^T = L L^T), for SparseCholesky::inverse_gram: G = Y^T Y with
// Y = L^{-1} P B, where column j of Y is non-zero only on its reach, the supernodes on the
// elimination-tree paths from its rows to the root. The columns, sorted by the lowest
// supernode of their rows (CHOLMOD numbers supernodes in postorder, so neighbours in that
// order share most of their paths), are solved in blocks of `block` columns on the union of
// their reaches: per supernode one triangular solve and one product of the BLAS (as in
// CHOLMOD's supernodal solve) instead of one sparse column at a time on a simplicial copy.
// Then G is the sum over supernodes s of Y_s^T Y_s (Y_s: s's rows of the blocks whose reach
// holds s); supernodes held by the same set of blocks (all of them near the root) are stacked
// into one symmetric rank-k update of the BLAS. The blocks are solved on the cores
// (default_threads(), one BLAS thread each), each into its own storage, and summed in a fixed
// order: the result does not depend on timing.
#include <cholmod.h>

#include <Eigen/Core>
#include <Eigen/Sparse>

namespace meshemd::detail {

/// False (G untouched) if the factor is not a real supernodal LL' factor with int indices or B
/// does not have its size.
bool supernodal_inverse_gram(const cholmod_factor* L, const Eigen::SparseMatrix<double>& B, Eigen::MatrixXd& G,
                             int block = 32);

}  // namespace meshemd::detail
