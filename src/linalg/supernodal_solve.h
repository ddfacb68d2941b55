#pragma once
// A X = B on a CHOLMOD supernodal LL' factor (P A P' = L L') on two threads
// (SparseCholesky::solve_parallel). A solve with a few right-hand sides reads the whole factor
// twice and is bound by what one core can read: the supernodal elimination tree is split
// into subtrees for each thread (largest subtree opened until none holds half of the factor,
// then the subtrees dealt out by size) and the supernodes above them. The forward solve runs
// the two threads' subtrees at once, their updates to rows above going to a buffer per thread
// (summed in a fixed order, so the result does not depend on timing), then the supernodes
// above; the backward solve the other way round. Each supernode is one triangular solve and
// one product of the BLAS, as in CHOLMOD's own solve: one BLAS thread each in the two
// threads' subtrees, the caller's BLAS threads for the (large, dense) supernodes above.
#include <cholmod.h>

#include <Eigen/Core>

namespace meshemd::detail {

/// The arrays of a CHOLMOD supernodal factor with int indices (also for inverse_gram.cpp).
struct Supernodes {
  const int* super = nullptr;  // first column of each supernode (count + 1 entries)
  const int* pi = nullptr;     // row-index offsets
  const int* px = nullptr;     // value offsets
  const int* s = nullptr;      // row indices: the supernode's columns first, then the rows below
  const double* x = nullptr;   // values, column-major nrows x ncols per supernode
  explicit Supernodes(const cholmod_factor* L)
      : super(static_cast<const int*>(L->super)),
        pi(static_cast<const int*>(L->pi)),
        px(static_cast<const int*>(L->px)),
        s(static_cast<const int*>(L->s)),
        x(static_cast<const double*>(L->x)) {}
  int ncols(int k) const { return super[k + 1] - super[k]; }
  int nrows(int k) const { return pi[k + 1] - pi[k]; }
};

/// False (X untouched) if the factor is not a real supernodal LL' factor with int indices.
bool supernodal_solve_two_threads(const cholmod_factor* L, const Eigen::MatrixXd& B, Eigen::MatrixXd& X);

}  // namespace meshemd::detail
