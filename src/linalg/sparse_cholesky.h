#pragma once
/// \file cholesky.h
/// One sparse Cholesky wrapper for the whole library: SuiteSparse CHOLMOD (supernodal or
/// simplicial, chosen by CHOLMOD) when built with MESHEMD_WITH_CHOLMOD, else Eigen's
/// SimplicialLDLT. Symbolic analysis and numeric factorisation are separate, so a system whose
/// pattern is fixed is analysed once and refactorised only when its values change.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "meshemd/execution_policy.h"

namespace meshemd {

struct SeparatorGraph;
struct PermutedLower;

/// Supernodal amalgamation of the symbolic analysis (CHOLMOD's relaxed supernodes; CHOLMOD
/// builds only). Two adjacent supernodes of ns columns in all are merged when ns <= nrelax[0],
/// or the merge adds no zero entry, or z (the merged supernode's fraction of zero entries)
/// < zrelax[0] with ns <= nrelax[1], or z < zrelax[1] with ns <= nrelax[2], or z < zrelax[2].
enum class Amalgamation {
  Auto,     ///< Wide for matrices of at most kWideAmalgamationMaxRows rows (where the execution
            ///< policy allows wide supernodes), else Cholmod
  Cholmod,  ///< CHOLMOD's defaults: nrelax 4 / 16 / 48, zrelax 0.8 / 0.1 / 0.05
  Wide,     ///< nrelax 16 / 64 / 128, zrelax 0.8 / 0.3 / 0.1: fewer, larger supernodes, more
            ///< zeros stored and multiplied
};

class SparseCholesky {
 public:
  /// The size up to which Amalgamation::Auto merges supernodes widely. A factorisation makes
  /// BLAS calls per supernode and per update between supernodes, and each call of OpenBLAS
  /// takes a process-wide lock: with two factorisations at once (the envelope pairs) the lock
  /// is contended and each wait a system call. Fewer, larger supernodes pay where the calls are
  /// small: lion-30k's sifting pairs 61-64 -> 45-46 ms, EMD of mannequin-devil 27 %, bunny-150k
  /// 12 %, FPMD of mannequin-52k 9 % and of armadillo Loop x1 (104k) 5 % faster; at 416k no
  /// faster, the reconstruction's single factorisation 10 % slower, and the factor 20 % larger
  /// (docs/performance.md).
  static constexpr Eigen::Index kWideAmalgamationMaxRows = 200000;
  explicit SparseCholesky(Ordering ordering = Ordering::Default);
  /// `preferred`, unless the calling thread's execution policy sets an ordering for every
  /// analysis (ExecutionPolicy::ordering, for benchmarks that compare orderings).
  static Ordering ordering_for(Ordering preferred);
  /// The amalgamation of the analyses that follow (Auto unless set: then the execution
  /// policy's, whose default is Auto).
  void set_amalgamation(Amalgamation a) { amalgamation_ = a; }
  Amalgamation amalgamation() const { return amalgamation_; }
  /// Whether an analysis of a matrix of this many rows merges supernodes widely.
  bool wide_amalgamation(Eigen::Index rows) const;
  /// Supernodes of the current analysis (CHOLMOD's nsuper; 0 for a simplicial analysis, -1
  /// without CHOLMOD or analysis).
  std::int64_t supernodes() const;
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Symbolic analysis (fill-reducing ordering) of the pattern of the symmetric matrix A
  /// (lower triangle used). `separators`: a sparser graph that guides the Metis ordering
  /// (ordering.h, SeparatorGraph), ignored by the other orderings.
  void analyze(const Eigen::SparseMatrix<double>& A, const SeparatorGraph* separators = nullptr);
  /// Symbolic analysis that keeps A's own order as the fill-reducing ordering (CHOLMOD still
  /// postorders the elimination tree; the fallback orders with AMD). For a principal submatrix
  /// taken in the order of an analysis of the whole matrix: its fill is a subset of the
  /// whole's, and no ordering is computed (ConstrainedQuadraticSolver's reduced systems).
  void analyze_in_order(const Eigen::SparseMatrix<double>& A);
  /// Symbolic analysis of a symmetric matrix A with the fill-reducing permutation order.perm,
  /// read from order's pattern of S = the lower triangle of P A P^T (no copy, no values): the
  /// same analysis as analyze() would give with that ordering (CHOLMOD postorders S's
  /// elimination tree, and permutation() is order.perm followed by that postorder), without
  /// CHOLMOD permuting A itself. CHOLMOD builds; the fallback analyses S with AMD (its
  /// permutation() is then empty).
  void analyze_permuted(const PermutedLower& order);
  /// Takes a copy of `other`'s symbolic analysis instead of analysing again (CHOLMOD builds
  /// only; the fallback analyses each solver itself). The orderings of the two solvers must
  /// agree for the counters to mean anything; the copy itself does not count as an analysis.
  void copy_analysis(const SparseCholesky& other);
  /// Frees the numeric factor and keeps the symbolic analysis (factorize() works again).
  void keep_analysis_only();
  /// Whether copy_analysis() is available (CHOLMOD builds).
  static bool can_copy_analysis();
  /// Numeric factorisation of A, which must have the pattern given to analyze().
  /// \throw SolverError if A is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// analyze() + factorize().
  void compute(const Eigen::SparseMatrix<double>& A);
  /// Whether factorize_permuted_lower() can be used with the current analysis (CHOLMOD builds
  /// whose analysis chose the supernodal factorisation).
  bool accepts_permuted() const;
  /// The analysis' fill-reducing permutation, perm[k] = the row of A numbered k (empty
  /// without CHOLMOD or analysis).
  std::vector<int> permutation() const;
  /// Numeric factorisation from S = the lower triangle of P A P^T (P the analysis'
  /// permutation, compressed columns, every diagonal entry stored, A of the analysed
  /// pattern). This is what CHOLMOD's supernodal factorisation works on; cholmod_factorize
  /// would build it from A with two permuted transposes on every call (docs/performance.md).
  /// Needs accepts_permuted(). \throw SolverError if the matrix is not positive definite.
  void factorize_permuted_lower(const Eigen::SparseMatrix<double>& S);
  /// Solves A X = B for all columns of B at once. \throw SolverError on failure or non-finite X.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  /// The same, with the columns split between two threads (one BLAS thread each, each with its
  /// own CHOLMOD workspace; the factor is only read). For many right-hand sides, where the
  /// supernodal solve is compute-bound; falls back to solve() for fewer than 16 columns or
  /// without CHOLMOD.
  Eigen::MatrixXd solve_two_threads(const Eigen::MatrixXd& B) const;
  /// The same solve on two cores for any number of columns: the supernodal elimination tree's
  /// subtrees are split between two threads, each reading its part of the factor
  /// (src/linalg/supernodal_solve.h); a solve with a few right-hand sides is bound by what
  /// one core can read of the factor. For callers not already running parallel work. Falls
  /// back to solve() for factors below kParallelSolveMinNonzeros (CHOLMOD's lnz), where the
  /// execution policy allows no two BLAS users at once (one thread, or a multi-threaded BLAS
  /// the library may not set), a simplicial factor or a build without CHOLMOD and BLAS.
  /// Agrees with solve() to round-off.
  Eigen::MatrixXd solve_parallel(const Eigen::MatrixXd& B) const;
  static constexpr double kParallelSolveMinNonzeros = 1e6;

  /// B^T A^{-1} B (dense, m x m) for a sparse n x m B. With CHOLMOD: Y^T Y for Y = L^{-1} P B,
  /// each column non-zero only on its elimination-tree reach. A supernodal factor (with the
  /// BLAS): blocks of 32 columns with neighbouring reaches solved on the union of their reaches
  /// by the BLAS, and Y^T Y as one symmetric rank-k update per set of supernodes that the same
  /// blocks reach (src/linalg/inverse_gram.h; lion Loop x3, 476k vertices, 1,640 columns: 0.36 s,
  /// where column by column took 3.5-4.6 s, the first reconstruction's difference). A simplicial factor: one sparse
  /// triangular solve per column that visits only its reach (on a simplicial copy of the factor), and Y^T Y from a
  /// sparse product plus, for Y's rows that are in a quarter of the columns or more (those near
  /// the tree's root), a symmetric rank-k update by the BLAS (dsyrk; Eigen's dense product in
  /// builds without a BLAS found). Otherwise dense solves of B's columns.
  Eigen::MatrixXd inverse_gram(const Eigen::SparseMatrix<double>& B) const;
  bool factorized() const;
  int rows() const;
  /// Nonzeros of the Cholesky factor predicted by the symbolic analysis (CHOLMOD's lnz; before
  /// supernodal amalgamation), the measure of an ordering's fill; -1 without CHOLMOD or analysis.
  double factor_nonzeros() const;
  /// Floating-point operations of one numeric factorisation, predicted by the analysis
  /// (CHOLMOD's fl); -1 without CHOLMOD or analysis. Factorisations and solves of a factor
  /// below 1e10 run on one BLAS thread (more do not pay there, docs/performance.md).
  double factor_flops() const;
  Ordering ordering() const { return ordering_; }
  std::int64_t analyses() const { return analyses_; }
  std::int64_t factorizations() const { return factorizations_; }
  /// The relative regularisation of the numeric factorisation after a matrix that was not
  /// positive definite: δ / (largest diagonal entry) added to the diagonal.
  static constexpr double kRegularization = 1e-10;
  /// δ added to the diagonal of the current factor (0: the matrix as given).
  double regularization() const { return regularization_; }
  std::int64_t solves() const { return solves_; }
  /// Solves solve_parallel() did on two threads (also counted in solves()).
  std::int64_t parallel_solves() const { return parallel_solves_; }
  /// "cholmod" or "eigen-simplicial-ldlt".
  static std::string backend();

 private:
  struct Impl;
  /// After a symbolic analysis of a rows x rows matrix: its figures, and a throw if it failed.
  void record_analysis(Eigen::Index rows);
  // \throw ResourceError if the analysed factor would pass ExecutionPolicy::max_factor_bytes.
  void check_factor_size(Eigen::Index rows) const;
  /// After a numeric factorisation: counts it, and throws if it failed.
  // Runs `run` on M (a factorisation of the analysed pattern); if M is not positive definite,
  // once more on M + δI with δ = kRegularization × M's largest diagonal entry, noted in the
  // execution policy's diagnostics. \throw std::bad_alloc if CHOLMOD ran out of memory,
  // SolverError if even the regularised matrix fails.
  template <class Run>
  void factorize_or_regularize(const Eigen::SparseMatrix<double>& M, Run&& run);
  std::unique_ptr<Impl> impl_;
  /// Sets the amalgamation parameters for an analysis of this many rows.
  void prepare_analysis(Eigen::Index rows);
  Ordering ordering_ = Ordering::Default;
  Amalgamation amalgamation_ = Amalgamation::Auto;
  std::int64_t analyses_ = 0, factorizations_ = 0;
  double regularization_ = 0;
  mutable std::int64_t solves_ = 0, parallel_solves_ = 0;
};

/// S = the lower triangle of P A P^T for a symmetric pattern A and the permutation P of an
/// analysis (SparseCholesky::permutation()): S's pattern and, for each of its entries, the
/// position of its value in A's value array. Built once per analysis; then every matrix of
/// A's pattern becomes S by one gather (SparseCholesky::factorize_permuted_lower).
struct PermutedLower {
  std::vector<int> perm;  ///< perm[k] = the row of A numbered k
  std::vector<int> outer, inner, source;
  bool valid() const { return !perm.empty(); }
  /// A: compressed, both triangles of the symmetric pattern stored. Empty if perm does not fit.
  static PermutedLower build(const Eigen::SparseMatrix<double>& A, std::vector<int> perm);
  /// S with its pattern and values[source[k]] as its entries. S is either empty or was
  /// shaped by this PermutedLower before (then only its values are written).
  void gather(const double* values, Eigen::SparseMatrix<double>& S, int threads = 0) const;
  /// S's pattern only (values unset); the same precondition.
  void shape(Eigen::SparseMatrix<double>& S) const;
  /// The PermutedLower of the same A for the permutation `to`, when `to` is this one's
  /// followed by a postorder of the elimination tree of its S (what analyze_permuted() makes
  /// of it): each column is one of this one's with its rows renumbered, which stay in the
  /// lower triangle and in order, so no sort and no pass over A. Empty if `to` is not of that
  /// kind (the caller then builds it from A).
  PermutedLower reordered(const std::vector<int>& to) const;
};

/// The symbolic analysis of one sparsity pattern, kept so that a later solver of the same
/// pattern copies it instead of analysing again (the reconstruction after the envelopes: both
/// are on the 2-ring pattern of L^T L).
struct SharedAnalysis {
  SparseCholesky solver;                          ///< analysed; no numeric factor
  std::vector<int> outer, inner;                  ///< the analysed pattern (compressed columns)
  std::shared_ptr<const PermutedLower> permuted;  ///< of the pattern and the analysis, or null
  /// Whether A (compressed) has exactly the analysed pattern.
  bool matches(const Eigen::SparseMatrix<double>& A) const;
};

}  // namespace meshemd
