#pragma once
/// \file emd.h
/// Empirical Mode Decomposition of a per-vertex function (paper §4.1, Algorithm 1; docs/method.md §3),
/// after Wang et al. 2012 (the paper's ref. [34]): g = sum_k f_k + r_N.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "meshemd/decompose/decomposition.h"
#include "meshemd/execution_policy.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd {

struct EmdOptions {
  int levels = 3;             ///< N: number of IMFs to extract (default 3, paper §6.4)
  double sd_threshold = 0.1;  ///< SD: sifting stops when SD < threshold (§4.1.3)
  int max_sift = 10;          ///< cap on sifting iterations per IMF
  /// Values closer than tie_tolerance * max|g| count as equal when extrema are located
  /// (find_extrema), which makes the decomposition independent of round-off on flat regions.
  double tie_tolerance = 1e-9;
  /// Threads and process-wide settings the call may use (not the method's parameters).
  ExecutionPolicy execution;
  /// Documented maxima, so that no setting asks for unbounded work: 20 IMFs (each IMF's scale
  /// is about twice its predecessor's; no mesh has 2^20 scales), 1000 sifting iterations.
  static constexpr int kMaxLevels = 20, kMaxSift = 1000;
  /// Empty if valid, else what is wrong.
  std::string validate() const;
};

/// Called after each sifting iteration: (imf index from 1, iteration from 1, SD).
using EmdProgress = std::function<void(int, int, double)>;

/// Algorithm 1. Stops at options.levels IMFs, or earlier when the residue is monotonic on the
/// surface (only its global maximum and minimum per component remain). The residue is
/// computed as g minus the sum of the IMFs, so the sum is exact up to one rounding per term.
/// \throw InvalidInput for bad options or a g of the wrong size / non-finite.
/// `context`: if given, receives what a later SurfaceReconstructor of the same mesh reuses
/// (DecompositionContext).
Decomposition emd(const SurfaceOperators& ops, const Eigen::VectorXd& g, const EmdOptions& options = {},
                  const EmdProgress& progress = {}, DecompositionContext* context = nullptr);

}  // namespace meshemd
