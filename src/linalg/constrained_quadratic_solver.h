#pragma once
// Quadratic energies minimised with some unknowns fixed: the envelopes of EMD and FPMD.
//
// ConstrainedQuadraticSolver minimises x^T A x - 2 b^T x subject to x_C = g_C by direct
// elimination: A_FF x_F = b_F - A_FC g_C. The eliminated system is kept on the fixed pattern
// of A (the fixed rows and columns keep only their diagonal, A_cc x_c = A_cc g_c; their other
// entries become explicit zeros), so the symbolic analysis is done once per pattern and each
// new constraint set, or new values of A on the same pattern, costs one numeric
// factorisation. With CHOLMOD's supernodal factorisation the eliminated matrix is written
// straight into the permuted lower triangle that the factorisation reads (no transposes per
// solve). A solve that fixes many vertices (FPMD's envelopes: a quarter of the vertices and
// more) instead factorises the free vertices' system A_FF alone, taken in the order of the
// same analysis (set_reduced_min_fixed): a third to a half of the flops, after a symbolic
// pass without ordering. With CHOLMOD and METIS, only the ordering (the nested dissection)
// is computed up front; CHOLMOD's symbolic pass over it runs in a low-priority thread while
// reduced solves, which need the ordering only, go ahead (constrained_quadratic_solver.cpp, analyze_pattern).
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cstdint>
#include <future>
#include <memory>
#include <utility>
#include <vector>

#include "linalg/ordering.h"
#include "linalg/sparse_cholesky.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// Stores every diagonal entry of a square sparse matrix (adding explicit zeros), compressed.
Eigen::SparseMatrix<double> with_full_diagonal(const Eigen::SparseMatrix<double>& A);
/// Whether A is compressed and stores every diagonal entry.
bool has_full_diagonal(const Eigen::SparseMatrix<double>& A);

class ConstrainedQuadraticSolver {
 public:
  /// A: symmetric, compressed, with every diagonal entry stored. METIS ordering: envelopes
  /// refactorise many times, and on a 164k-vertex 2-ring system a refactorisation took
  /// 1.36-1.47 s with METIS, 1.38-1.68 s with CHOLMOD's default strategy (which tries AMD and
  /// METIS) and 2.08-2.57 s with AMD (docs/performance.md, BM_FactorizeOrdering).
  /// topology: the mesh whose 2-ring pattern A has; its 1-ring guides the ordering
  /// (SeparatorGraph, ordering.h) of every analysis. Optional (null: METIS on A's graph).
  explicit ConstrainedQuadraticSolver(const Eigen::SparseMatrix<double>& A, const MeshTopology* topology = nullptr);
  /// The same, taking A's storage (Eigen 3.4's SparseMatrix has no move operations: a
  /// std::move'd matrix is copied; this swaps it in, and leaves A empty).
  explicit ConstrainedQuadraticSolver(Eigen::SparseMatrix<double>&& A, const MeshTopology* topology = nullptr);
  /// (Not copied or moved: a background analysis may be working on this object.)
  ConstrainedQuadraticSolver(const ConstrainedQuadraticSolver&) = delete;
  ConstrainedQuadraticSolver& operator=(const ConstrainedQuadraticSolver&) = delete;
  ~ConstrainedQuadraticSolver() = default;  // waits for a background analysis (pending_)
  /// false: every solve analyses its system afresh (the "naive" baseline of the benchmarks;
  /// the result is the same).
  void set_reuse_analysis(bool reuse);
  /// A solve whose fixed vertices are at least this fraction of all factorises the free
  /// vertices' system A_FF alone, in the order of the one analysis (no new ordering: the
  /// fill of a principal submatrix in an inherited order is a subset of the whole's), after a
  /// symbolic pass of its own; others factorise A_elim on the fixed pattern. The two give the
  /// same solution up to round-off. Default kReducedMinFixed; > 1 turns the reduced path off.
  void set_reduced_min_fixed(double fraction) { reduced_min_fixed_ = fraction; }
  /// The reduced path at its default threshold (true) or off (false).
  void set_reduced_systems(bool on) { reduced_min_fixed_ = on ? kReducedMinFixed : 2.0; }
  /// Measured (docs/performance.md): FPMD's envelopes fix 20-29 % of the vertices
  /// (t = 0.6) or 16-94 % (t = 0.8) and their reduced factors need 0.00-0.61 of the flops
  /// (armadillo-416k 0.30-0.35: 1.4-1.75 s per pair -> 0.86-1.08 s); EMD's sifting envelopes
  /// fix 1-9 %, where 0.72-0.95 of the flops plus the symbolic pass gained nothing
  /// (bunny-150k), so they stay on the full pattern.
  static constexpr double kReducedMinFixed = 0.15;
  /// Solves that took the reduced path so far.
  std::int64_t reduced_solves() const { return reduced_solves_; }
  /// New values of A. If the pattern differs from the analysed one, it is analysed again.
  void set_matrix(const Eigen::SparseMatrix<double>& A);
  /// The same, taking A's storage by a swap (A is left with the previous matrix).
  void set_matrix(Eigen::SparseMatrix<double>&& A);
  /// \throw SolverError if the eliminated matrix is not positive definite.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const std::vector<char>& fixed, const Eigen::VectorXd& values);
  /// Two problems with the same A and b and different constraints (the upper and lower
  /// envelopes). With `parallel`, the two factorisations run in two threads, each with one
  /// BLAS thread (ScopedBlasThreads), the second solver holding a copy of the first one's
  /// symbolic analysis (one analysis per pattern either way). The results do not depend on
  /// `parallel` beyond round-off of the BLAS's blocking.
  std::pair<Eigen::VectorXd, Eigen::VectorXd> solve_pair(const Eigen::VectorXd& b, const std::vector<char>& fixed_a,
                                                         const Eigen::VectorXd& values_a,
                                                         const std::vector<char>& fixed_b,
                                                         const Eigen::VectorXd& values_b, bool parallel);
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }
  /// Hands the symbolic analysis of A's pattern over to another solver of that pattern and
  /// frees both numeric factors (no copy of a factor): the last call on this solver, which
  /// cannot solve afterwards. Null without CHOLMOD or when every solve analyses afresh.
  std::shared_ptr<const SharedAnalysis> release_analysis();
  /// Numeric factorisations and symbolic analyses done so far (both solvers).
  /// (Reduced solves count as factorisations; their symbolic passes keep the analysis' order
  /// and are not counted as analyses.)
  std::int64_t factorizations() const {
    join_analysis();
    return solver_.factorizations() + (second_ ? second_->factorizations() : 0) + reduced_solves_;
  }
  std::int64_t analyses() const {
    join_analysis();
    return solver_.analyses() + (second_ ? second_->analyses() : 0);
  }
  /// Whether the symbolic analysis of the current pattern runs (or ran) in the background
  /// (see analyze_pattern in envelope.cpp): CHOLMOD and METIS builds that reuse the analysis.
  bool analysis_in_background() const { return ordered_ != nullptr; }

 private:
  struct Work {
    /// Without the permuted path: A on its own pattern with the constraints eliminated.
    Eigen::SparseMatrix<double> matrix;
    /// With it: the lower triangle of P A_elim P^T (P the analysis' permutation), the matrix
    /// CHOLMOD's supernodal factorisation works on, written directly.
    Eigen::SparseMatrix<double> permuted;
    std::vector<char> fixed_permuted;  ///< the constraints by permuted index
    Eigen::VectorXd rhs;
    /// Reduced path: A_FF alone (the free vertices, numbered in the order of the analysis or
    /// dissection). `reduced_pattern`: its lower triangle in that numbering, each entry's
    /// value at A's source index, analysed in that order (pattern only) by `reduced_solver`;
    /// `reduced`: the matrix the factorisation reads, gathered in the analysis' final order
    /// (its postorder), so CHOLMOD transposes nothing.
    bool use_reduced = false;
    int threads = 0;  ///< for the gathers (1 in each thread of a pair)
    PermutedLower reduced_pattern;
    Eigen::SparseMatrix<double> reduced;
    std::vector<int> reduced_vertex;  ///< reduced index -> vertex
    SparseCholesky reduced_solver{Ordering::Default};
  };
  SeparatorGraph separator_graph() const;  ///< from topology_ (empty without)
  void analyze_pattern();
  /// The ordering now, and the symbolic analysis in a background thread; false where that
  /// path does not apply (the caller then analyses the usual way).
  bool start_background_analysis(const SeparatorGraph* guide);
  /// Waits for a background analysis (rethrows its error).
  void join_analysis() const;
  /// Before a solve with these constraints: the full analysis and its permuted pattern,
  /// unless the solve takes the reduced path on ordered_ (which does not need them).
  void prepare(const std::vector<char>& fixed);
  void build_permuted();  ///< the permuted pattern of the current analysis, if stale
  void eliminate(const Eigen::VectorXd& b, const std::vector<char>& fixed, const Eigen::VectorXd& values, Work& w,
                 int threads) const;
  /// Whether a solve with these constraints takes the reduced path.
  bool reduce(const std::vector<char>& fixed) const;
  /// The pattern the reduced path takes A_FF from: ordered_ when there is one, else permuted_.
  const PermutedLower* reduced_order() const { return ordered_ ? ordered_.get() : permuted_.get(); }
  void build_reduced(const PermutedLower& p, Work& w, int threads) const;
  Eigen::VectorXd factor_and_solve(SparseCholesky& solver, Work& w, const std::vector<char>& fixed,
                                   const Eigen::VectorXd& values) const;
  SparseCholesky& second_solver();

  Eigen::SparseMatrix<double> A_;
  const MeshTopology* topology_ = nullptr;  ///< the separator graph's source, or null
  Eigen::VectorXd diag_;
  Work work_, work2_;
  SparseCholesky solver_;
  std::unique_ptr<SparseCholesky> second_;         ///< parallel solve_pair only; shares solver_'s analysis
  std::shared_ptr<const PermutedLower> permuted_;  ///< of the current analysis (both solvers share it)
  bool permuted_stale_ = true;                     ///< permuted_ not yet built for the current analysis
  bool second_current_ = false;                    ///< second_ holds the analysis of A_'s pattern
  bool reuse_analysis_ = true;
  double reduced_min_fixed_ = kReducedMinFixed;
  std::int64_t reduced_solves_ = 0;
  /// A's pattern in the nested dissection's order (before CHOLMOD's postorder), when the
  /// symbolic analysis runs in the background: the reduced systems are taken from it, so
  /// they need not wait for the analysis.
  std::shared_ptr<const PermutedLower> ordered_;
  /// The background analysis (solver_'s, then permuted_), last so that it is joined first.
  mutable std::future<void> pending_;
};

}  // namespace meshemd
