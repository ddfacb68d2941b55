#pragma once
/// \file decomposition.h
/// The result of a decomposition (EMD, paper §4.1; FPMD, §4.2): g = sum_k f_k + r_K, and the
/// context that carries what later solves on the same mesh reuse.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace meshemd {

struct ImfStats {
  int sifting_iterations = 0;              ///< envelope pairs computed for this IMF
  double final_sd = 0;                     ///< SD = sum (h_j - h_{j-1})^2 / sum h_{j-1}^2 at the last step
  int maxima = 0, minima = 0;              ///< 1-ring extrema of the IMF itself
  int input_maxima = 0, input_minima = 0;  ///< of the residue it was sifted from
  double energy = 0;                       ///< sum_i f_k(v_i)^2
};

/// One decomposition: detail functions (IMFs for EMD, detail levels D_k for FPMD) + residue.
struct Decomposition {
  std::string method;                 ///< "emd" or "fpmd"
  Eigen::VectorXd input;              ///< g
  std::vector<Eigen::VectorXd> imfs;  ///< f_1 (finest) .. f_K
  Eigen::VectorXd residue;            ///< r_K: what the last level leaves (emd: r_{K-1} - f_K; fpmd: the last mean)
  std::vector<ImfStats> stats;        ///< one per IMF
  std::string stop_reason;            ///< why extraction stopped
};

/// What a decomposition leaves for later solves on the same mesh: the symbolic analysis of
/// the envelopes' 2-ring sparsity pattern, which is also the pattern of the reconstruction's
/// system M = L^T L + D (paper Eq. 16-18), so that a SurfaceReconstructor given this context
/// copies it instead of analysing M again (the precompute of libigl's *_precompute/*_solve).
/// Holds no numbers of the result; empty until a decomposition fills it. Copies share it.
namespace detail {
struct ContextAccess;  ///< the library's access to what a context holds (src/decompose/context.h)
}

class DecompositionContext {
 public:
  DecompositionContext();
  ~DecompositionContext();
  DecompositionContext(const DecompositionContext&);
  DecompositionContext& operator=(const DecompositionContext&);
  /// Whether a decomposition has left an analysis here (CHOLMOD builds).
  bool has_analysis() const;

  struct Impl;

 private:
  friend struct detail::ContextAccess;
  std::shared_ptr<Impl> impl_;
};

}  // namespace meshemd
