#pragma once
/// \file ordering.h
/// Nested-dissection fill-reducing ordering of a symmetric sparsity pattern on more than one
/// core. METIS_NodeND is sequential, and on the 2-ring patterns of the envelope and
/// reconstruction systems it is the largest single cost of the symbolic analysis (~4 s at
/// 416k vertices). Nested dissection splits the graph by a vertex separator and orders the
/// two halves independently, so the halves can be ordered at the same time: one
/// METIS_ComputeVertexSeparator on the whole graph (balanced, ~7 % of the sequential time),
/// then METIS_NodeND on each half at the same time, the separator numbered last. Each half is
/// ordered in a child process (fork), not a thread: METIS draws random numbers from the C
/// library's process-wide rand(), so two threads would change each other's orderings from run
/// to run; a child has its own, and the permutation is exactly that of ordering the halves one
/// after the other in this process (the fallback if a child cannot be started or fails).
/// MESHEMD_THREADS=1 (parallel.h) orders with one METIS_NodeND call and starts no process.
#include <cstdint>
#include <vector>

#include <Eigen/Sparse>

namespace meshemd {

struct NestedDissectionOptions {
  int threads = 0;  ///< orderings at once: 0 default_threads(); 1 one METIS_NodeND call
  std::int64_t parallel_min_vertices = 20000;  ///< smaller graphs: one METIS_NodeND call
  /// Balance of each parallel split (METIS's ufactor, in 1/1000): 30 keeps the larger half
  /// within 3 % of the smaller, so both orderings finish together (METIS's default, 200, left
  /// armadillo-416k at 244k / 171k).
  int split_imbalance = 30;
  /// Order the halves of each split in child processes (false: one after the other in this
  /// process; the same permutation, for tests and for hosts that must not fork).
  bool separate_processes = true;
};

/// Whether this build links METIS itself (else nested_dissection() returns an empty vector
/// and CHOLMOD orders with its own METIS call).
bool nested_dissection_available();

/// Fill-reducing permutation of the graph of A's lower triangle (the pattern CHOLMOD factors):
/// perm[k] is the vertex numbered k (METIS's and CHOLMOD's convention). Deterministic for a
/// given pattern and thread count. Empty when METIS is unavailable or fails.
std::vector<int> nested_dissection(const Eigen::SparseMatrix<double>& A, const NestedDissectionOptions& options = {});

}  // namespace meshemd
