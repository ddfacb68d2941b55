#pragma once
/// \file reconstruct.h
/// Surface reconstruction from an edited signal (paper §5, Eq. 16-18; docs/method.md §5).
///
/// Energy (one coordinate column at a time, boundary rows coupled through P_i):
///   E(V') = sum_i || P_i (L V')_i - P_i d'_i ||^2 + mu^2 sum_{i not in B} ||v'_i - v_i||^2
///                                                 + nu^2 sum_{i in B} ||v'_i - v_i||^2
/// with L the cotan Laplacian, P_i the boundary projector of BoundaryRows (default
/// I - t_i t_i^T, the projected 1-ring of §3, so that the rows reproduce Delta(v_i) of the
/// signal) and P_i = I at interior vertices.
/// Normal equations: (L^T Pi L + D) V' = L^T Pi d' + D V, D = diag(mu^2 | nu^2).
/// M = L^T L + D is factorised once per mesh (CHOLMOD). Without boundary, or with plain rows,
/// Pi = I and a reconstruction is one 3-column solve (a refinement step only when the
/// residual is above `cg_tolerance`). With projected
/// boundary rows the system matrix is A = M - L^T (I - Pi) L = M - U U^T, a low-rank change of
/// M (one column u = l_i e^T per direction e that P_i removes, l_i the i-th row of L). A solve
/// is conjugate gradients on the space of #V by 3 matrices preconditioned with M^{-1}; when the
/// first direct solve and `woodbury_after_cg_iterations` steps after it (default none) have not
/// converged (and there are at most `max_woodbury_directions` directions), the reconstructor
/// forms the capacitance matrix C = I - U^T M^{-1} U once (SparseCholesky::inverse_gram:
/// U^T M^{-1} U = Y^T Y from triangular solves on each column's elimination-tree reach) and from then on
/// preconditions with the Woodbury identity A^{-1} = M^{-1} + M^{-1} U C^{-1} U^T M^{-1}, which
/// is exact (two 3-column solves). Where the projection barely changes the system (a flat
/// disk: the first direct solve has converged) the capacitance is never paid for. Still one
/// factorisation per mesh.
///
/// Targets d' (docs/method.md §5):
///   paper: d'_i = s'_i n_i                       (Eq. 16 as printed)
///   delta: d'_i = Delta(v_i) + (s'_i - s_i) n_i  (changes only what the edited signal changes;
///                                                 s' = s gives back the mesh to round-off)
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "meshemd/decompose/decomposition.h"
#include "meshemd/execution_policy.h"
#include "meshemd/mesh.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd {

enum class ReconstructionTarget { Paper, Delta };

/// "paper" / "delta"; parse throws InvalidInput for anything else.
ReconstructionTarget parse_reconstruction_target(const std::string& name);
const char* target_name(ReconstructionTarget target);

/// Largest μ and ν accepted: the system's diagonal holds their squares, and beyond this the
/// position rows swamp the Laplacian rows in double precision.
inline constexpr double kMaxPositionWeight = 1e12;

struct ReconstructionOptions {
  double mu = 0.1;                                         ///< μ: weight of interior vertex positions (Eq. 16)
  double nu = 1.0;                                         ///< ν: weight of boundary vertex positions (Eq. 18)
  BoundaryRows boundary_rows = BoundaryRows::NormalPlane;  ///< boundary rows of L (§3)
  /// Vertices whose positions are held with weight `held_weight` in place of μ (or ν): the
  /// sharp-feature vertices of a feature-preserving filter (filter --method fpmd).
  std::vector<int> held_vertices;
  double held_weight = 10.0;
  /// Relative residual of the normal equations at which a solve stops. A direct solve on a
  /// closed mesh reaches 1e-12 (armadillo Loop x1) and lands 2.6e-11 mean edge lengths from
  /// the exact identity; a refinement step (one more solve) is paid only above this value
  /// (e.g. mannequin-devil, 1e-10, whose degenerate triangles make M ill-conditioned).
  double cg_tolerance = 1e-11;
  int max_woodbury_directions = 4000;  ///< capacitance matrix up to this size (0: never)
  /// CG steps with M^{-1} alone, after a first direct solve that has not converged, before the
  /// capacitance is built (0: at once). A first solve that converges (a flat disk: the
  /// projection barely changes the system) never builds it. CG alone to convergence is several
  /// times slower than the capacitance on meshes with boundaries (docs/performance.md).
  int woodbury_after_cg_iterations = 0;
  int cg_max_iterations = 2000;
  /// Fill-reducing ordering of M. AMD: cheapest analysis, for one or a few solves. METIS:
  /// dearer analysis, faster solves; for interactive sessions with many filters on one mesh
  /// (BM_SecondFilter in bench_core). ExecutionPolicy::ordering overrides it for comparisons.
  Ordering ordering = Ordering::Amd;
  /// Threads and process-wide settings the reconstructor may use, for its precompute and for
  /// every later solve.
  ExecutionPolicy execution;
  /// Empty if valid, else what is wrong.
  std::string validate() const;
};

struct ReconstructionStats {
  int cg_iterations = 0;         ///< preconditioned CG steps after the first direct solve
  double relative_residual = 0;  ///< of the normal equations
};

/// Precompute once per mesh (factorisation of M = L^T L + D), then reconstruct any number of
/// signals with solves only. Not thread-safe: the Woodbury capacitance is built lazily.
class SurfaceReconstructor {
 public:
  /// AMD ordering: most reconstructors serve one or a few solves, and AMD's analysis is cheap;
  /// METIS's solves are faster, which matters for many filters on one large mesh
  /// (ReconstructionOptions::ordering = Metis; bench_core's BM_ReconstructPrecompute and
  /// BM_ReconstructSolve, docs/performance.md). Given a
  /// DecompositionContext the reconstructor copies the decomposition's analysis instead.
  /// \throw InvalidInput for bad options, SolverError if the factorisation fails.
  /// `context`: a decomposition's of the same mesh (emd(), fpmd()), whose symbolic analysis
  /// of M's pattern is copied instead of analysing again; ignored unless its pattern is M's.
  SurfaceReconstructor(const Mesh& mesh, const SurfaceOperators& ops, const ReconstructionOptions& options = {},
                       const DecompositionContext* context = nullptr);
  ~SurfaceReconstructor();
  SurfaceReconstructor(SurfaceReconstructor&&) noexcept;
  SurfaceReconstructor& operator=(SurfaceReconstructor&&) noexcept;

  /// The signal s of the mesh, as the reconstruction sees it (same boundary rows).
  const Eigen::VectorXd& signal() const;

  /// New positions for the edited signal s_new (#V values).
  Eigen::MatrixXd reconstruct(const Eigen::VectorXd& s_new, ReconstructionTarget target) const;

  /// New positions for explicit per-vertex Laplacian targets d' (#V by 3).
  Eigen::MatrixXd solve_targets(const Eigen::MatrixXd& targets) const;

  const ReconstructionOptions& options() const;
  /// Numeric factorisations, symbolic analyses and solves of M done so far (one
  /// factorisation and at most one analysis per reconstructor).
  std::int64_t factorizations() const;
  std::int64_t analyses() const;
  std::int64_t solves() const;
  const ReconstructionStats& last_stats() const;

 private:
  struct Impl;  // the system's factorisation, the boundary projection and its Woodbury update
  std::unique_ptr<Impl> impl_;
};

/// Distances between corresponding vertices, for reports.
struct DisplacementStats {
  double mean = 0, max = 0;                    ///< over all vertices
  double boundary_mean = 0, boundary_max = 0;  ///< over boundary vertices (0 if none)
};
DisplacementStats displacement_stats(const Eigen::MatrixXd& V0, const Eigen::MatrixXd& V1,
                                     const std::vector<int>& boundary_vertices);

}  // namespace meshemd
