#pragma once
/// \file ordering.h
/// Nested-dissection fill-reducing ordering of a symmetric sparsity pattern on more than one
/// core. METIS_NodeND is sequential, and on the 2-ring patterns of the envelope and
/// reconstruction systems it is the largest single cost of the symbolic analysis (~4 s at
/// 416k vertices). Nested dissection splits the graph by a vertex separator and orders the
/// two halves independently, so the halves can be ordered at the same time: one
/// METIS_ComputeVertexSeparator on the whole graph (balanced, ~7 % of the sequential time),
/// then the two halves at the same time, the separator numbered last. METIS draws random
/// numbers from the C library's rand(), whose state is process-wide, so two threads would
/// change each other's orderings from run to run: the halves are ordered in two threads only
/// where the process runtime (meshemd/runtime/process_runtime.h) gives rand() a state per
/// thread inside a ScopedThreadRand, and one after the other otherwise. The permutation is the
/// same either way. ExecutionPolicy::threads = 1 orders on the calling thread alone.
/// Given a SeparatorGraph (the mesh's 1-ring for a 2-ring pattern), the dissection is done by
/// this file's own recursion instead: separators of the sparser graph, thickened, and
/// METIS_NodeND only on the small parts at the bottom (fewer flops and a faster analysis on
/// meshes: docs/performance.md).
#include <Eigen/Sparse>
#include <cstdint>
#include <mutex>
#include <vector>

namespace meshemd {

struct NestedDissectionOptions {
  int threads = 0;  ///< orderings at once: 0 the execution policy's threads; 1 one METIS_NodeND call
  std::int64_t parallel_min_vertices = 20000;  ///< smaller graphs: one METIS_NodeND call
  /// Balance of each parallel split (METIS's ufactor, in 1/1000): 30 keeps the larger half
  /// within 3 % of the smaller, so both orderings finish together (METIS's default, 200, left
  /// armadillo-416k at 244k / 171k).
  int split_imbalance = 30;
  /// Order the halves of each split at the same time in two threads, where the execution
  /// policy allows it (parallel_ordering) and thread_rand_available(); false, or otherwise: one
  /// after the other in this thread. The same permutation either way.
  bool parallel = true;
  /// With a separator graph (below): parts of at most this many vertices are ordered by
  /// METIS_NodeND on their subgraph of A; larger ones are split by a separator of the
  /// separator graph's subgraph with imbalance `leaf_imbalance` (METIS's ufactor; the parallel
  /// splits keep `split_imbalance`) and `refine_iterations` refinement passes (METIS's niter).
  /// Chosen on armadillo-416k (docs/performance.md): leaves of 200, ufactor 200, 3
  /// passes gave the least fill of the settings tried (21.9 GFlop against 23.1 with
  /// METIS_NodeND on the halves); ufactor 400 needs 1.5-7.5 % fewer flops
  /// than 200 on lion-30k, mannequin-52k, bunny-150k and armadillo-416k (means over METIS
  /// seeds; 600 and more are erratic).
  std::int64_t leaf_vertices = 200;
  int leaf_imbalance = 400;
  int refine_iterations = 3;
  /// With a separator graph whose square holds A's graph (checked once; the mesh's 1-ring
  /// for a 2-ring pattern): each split looks for A's edges across it only at the vertices next
  /// to the separator or to the part's edge, where all of them are. The same permutation
  /// either way (false: every vertex is looked at; for tests).
  bool square_shortcut = true;
};

/// Within its scope, where the process runtime is installed, the calling thread's rand() and
/// srand() (those METIS calls) draw from and seed a state of the thread's own, with the C
/// library's generator: a METIS call there draws exactly the numbers it would draw alone in the
/// process (src/runtime/thread_rand.cpp). Outside any such scope, and without the runtime,
/// rand() and srand() are the C library's, with its process-wide state.
class ScopedThreadRand {
 public:
  ScopedThreadRand();
  ~ScopedThreadRand();
  ScopedThreadRand(const ScopedThreadRand&) = delete;
  ScopedThreadRand& operator=(const ScopedThreadRand&) = delete;

 private:
  bool previous_;
};
/// Whether the process's rand() and srand(), those libmetis calls, are the process runtime's
/// (then ScopedThreadRand applies to METIS).
bool thread_rand_available();

/// Held around the library's METIS calls (its nested dissection, CHOLMOD's METIS orderings)
/// where thread_rand_available() is false: one at a time, each reseeding the process-wide
/// rand() state as METIS does, so that orderings stay the same from run to run. Nothing where
/// each thread has its own state.
class MetisLock {
 public:
  MetisLock();
  ~MetisLock();
  MetisLock(const MetisLock&) = delete;
  MetisLock& operator=(const MetisLock&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
};

/// A sparser graph on A's vertices in which to look for separators (compressed adjacency, both
/// directions, no self loops; the arrays stay the caller's): the mesh's 1-ring for the 2-ring
/// systems L^T W L, whose graph is its square. METIS then works on a graph with 2.7x fewer
/// edges, and each separator is thickened by the vertices of one side that still have an edge
/// of A across it, so it separates A's graph. Any graph gives a valid ordering of A; a graph
/// unrelated to A gives a poor one; one with an index out of range or decreasing offsets is not
/// used (self loops are dropped). Its adjacency must be symmetric, as METIS requires.
struct SeparatorGraph {
  const int* offsets = nullptr;    ///< vertices + 1 entries
  const int* adjacency = nullptr;  ///< offsets[vertices] entries
  Eigen::Index vertices = 0;
};

/// Whether this build links METIS itself (else nested_dissection() returns an empty vector
/// and CHOLMOD orders with its own METIS call).
bool nested_dissection_available();

/// Fill-reducing permutation of the graph of A's lower triangle (the pattern CHOLMOD factors):
/// perm[k] is the vertex numbered k (METIS's and CHOLMOD's convention). Deterministic for a
/// given pattern and thread count. Empty when METIS is unavailable or fails. With `separators`
/// (of A's size) the dissection is guided by that graph (SeparatorGraph).
std::vector<int> nested_dissection(const Eigen::SparseMatrix<double>& A, const NestedDissectionOptions& options = {},
                                   const SeparatorGraph* separators = nullptr);

}  // namespace meshemd
