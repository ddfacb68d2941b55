#pragma once
// A X = B on a CHOLMOD supernodal LL' factor (P A P' = L L') on two threads
// (CholeskySolver::solve_parallel). A solve with a few right-hand sides reads the whole factor
// twice and is bound by what one core can read: the supernodal elimination tree is split
// into subtrees for each thread (largest subtree opened until none holds half of the factor,
// then the subtrees dealt out by size) and the supernodes above them. The forward solve runs
// the two threads' subtrees at once, their updates to rows above going to a buffer per thread
// (summed in a fixed order, so the result does not depend on timing), then the supernodes
// above; the backward solve the other way round. Each supernode is one triangular solve and
// one product of the BLAS, as in CHOLMOD's own solve: one BLAS thread each in the two
// threads' subtrees, the caller's BLAS threads for the (large, dense) supernodes above.
#include <Eigen/Core>

#include <cholmod.h>

namespace meshemd::detail {

/// False (X untouched) if the factor is not a real supernodal LL' factor with int indices.
bool supernodal_solve_two_threads(const cholmod_factor* L, const Eigen::MatrixXd& B, Eigen::MatrixXd& X);

}  // namespace meshemd::detail
