#pragma once
/// \file emd.h
/// Empirical Mode Decomposition of a per-vertex function (paper §4.1, Algorithm 1; SPEC §3),
/// after Wang et al. 2012 (the paper's ref. [34]): g = sum_k f_k + r_N.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "meshemd/operators/surface_operators.h"
#include "meshemd/solver/cholesky.h"

namespace meshemd {

struct EmdOptions {
  int levels = 3;             ///< N: number of IMFs to extract (default 3, paper §6.4)
  double sd_threshold = 0.1;  ///< SD: sifting stops when SD < threshold (§4.1.3)
  int max_sift = 10;          ///< cap on sifting iterations per IMF
  /// Upper and lower envelopes factorised at once in two threads, one BLAS thread each, the
  /// second solver on a copy of the first one's symbolic analysis
  /// (ConstrainedQuadraticSolver::solve_pair). Measured in one session (BENCHMARKS.md): EMD of
  /// bunny00 subdivided to 150,818 vertices 14.7 s serially, 9.6 s in parallel. (Two threads
  /// whose BLAS each used both cores, as first tried, were 2x slower than serial.) The result
  /// does not depend on this beyond round-off.
  bool parallel_envelopes = true;
  /// One symbolic analysis of the envelope pattern for the whole decomposition. false analyses
  /// every envelope system afresh: the naive baseline of the benchmarks (same result).
  bool reuse_analysis = true;
  /// Envelopes whose fixed vertices are many (ConstrainedQuadraticSolver::kReducedMinFixed)
  /// factorise the free vertices' system alone, in the order of the one analysis
  /// (ConstrainedQuadraticSolver::set_reduced_min_fixed). false: every envelope on the full
  /// fixed pattern. The result does not depend on this beyond round-off.
  bool reduced_systems = true;
  /// Values closer than tie_tolerance * max|g| count as equal when extrema are located
  /// (find_extrema), which makes the decomposition independent of round-off on flat regions.
  double tie_tolerance = 1e-9;
  /// Threads and process-wide settings the call may use (not the method's parameters).
  ExecutionPolicy execution;
  /// Empty if valid, else what is wrong.
  std::string validate() const;
};

struct ImfStats {
  int sifting_iterations = 0;  ///< envelope pairs computed for this IMF
  double final_sd = 0;         ///< SD = sum (h_j - h_{j-1})^2 / sum h_{j-1}^2 at the last step
  int maxima = 0, minima = 0;  ///< 1-ring extrema of the IMF itself
  int input_maxima = 0, input_minima = 0;  ///< of the residue it was sifted from
  double energy = 0;           ///< sum_i f_k(v_i)^2
};

/// One decomposition: detail functions (IMFs for EMD, detail levels D_k for FPMD) + residue.
struct Decomposition {
  std::string method;                 ///< "emd" or "fpmd"
  Eigen::VectorXd input;              ///< g
  std::vector<Eigen::VectorXd> imfs;  ///< f_1 (finest) .. f_K
  Eigen::VectorXd residue;            ///< r_K = g - sum f_k
  std::vector<ImfStats> stats;        ///< one per IMF
  std::string stop_reason;            ///< why extraction stopped
  /// The envelopes' symbolic analysis (2-ring pattern), which a SurfaceReconstructor of the
  /// same mesh copies instead of analysing M again; null when not available.
  std::shared_ptr<const SharedAnalysis> analysis;
};

/// Called after each sifting iteration: (imf index from 1, iteration from 1, SD).
using EmdProgress = std::function<void(int, int, double)>;

/// Algorithm 1. Stops at options.levels IMFs, or earlier when the residue is monotonic on the
/// surface (only its global maximum and minimum per component remain). The residue is
/// computed as g minus the sum of the IMFs, so the sum is exact up to one rounding per term.
/// \throw InvalidInput for bad options or a g of the wrong size / non-finite.
Decomposition emd(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                  const EmdOptions& options = {}, const EmdProgress& progress = {});

}  // namespace meshemd
