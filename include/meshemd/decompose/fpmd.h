#pragma once
/// \file fpmd.h
/// Feature-preserving multiscale decomposition, FPMD (paper §4.2, Algorithm 2; docs/method.md §4):
/// g = sum_k D_k + r_N with D_k = r_{k-1} - m_{k-1}, r_k = m_{k-1}, m the mean of an upper
/// and a lower envelope.
///
/// Level k (our reading, where the paper is silent):
///  - extrema of r_{k-1} over the k-ring N_k(i): a maximum if |{j in N_k(i): g_i >= g_j}| >=
///    t |N_k(i)| (ties within tie_tolerance * max|g|), a minimum likewise; feature vertices are
///    removed from both sets;
///  - envelope: minimise ||L Phi||^2 + lambda^2 sum_{i in G} (Phi_i - g_i)^2 subject to
///    Phi_C = g_C (Eq. 12, 15) with g = r_{k-1}. L is the edge-aware Laplacian of Eq. 9 with
///    weights w_ij = exp(-(g_i - g_j)^2 / (2 tau sigma_i^2)) (Eq. 13), sigma_i the standard
///    deviation of g over the 1-ring of v_i *including v_i* (docs/method.md §4 pitfall), for a feature
///    vertex only towards feature neighbours (Eq. 14); every weight that Eq. 13 gives is
///    floored at weight_floor so that no vertex decouples around a noise spike;
///  - normal equations of the eliminated least-squares problem, (L^T L + lambda^2 D_G) on the
///    fixed pattern of L^T L: analysed once per mesh, one numeric factorisation per envelope
///    (of the free vertices' system alone when many are fixed, in the analysis' order:
///    ConstrainedQuadraticSolver::set_reduced_min_fixed).
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "meshemd/decompose/emd.h"
#include "meshemd/decompose/extrema.h"
#include "meshemd/operators/surface_operators.h"

namespace meshemd {

struct FpmdOptions {
  int levels = 3;       ///< N: number of detail levels (default 3)
  double t = 0.8;       ///< t: extremum fraction of the k-ring (§4.2.1.2)
  double tau = 0.6;     ///< τ: feature enforcement of the edge-aware weights (0.3 for CAD)
  double lambda = 0.1;  ///< λ: weight of the feature soft constraints (Eq. 12)
  /// Lower bound of the Eq. 13 weights. 1e-3 let envelopes explode on noisy fandisk with
  /// τ = 0.3 (residue 34x the clean signal's maximum); 1e-2 does not.
  double weight_floor = 1e-2;
  double tie_tolerance = 1e-9;
  bool parallel_envelopes = true;  ///< see EmdOptions::parallel_envelopes
  bool reuse_analysis = true;      ///< see EmdOptions::reuse_analysis
  bool reduced_systems = true;     ///< see EmdOptions::reduced_systems
  ExecutionPolicy execution;       ///< see EmdOptions::execution
  /// Level k works on the k-ring: 10 rings already span a large share of any mesh's vertices.
  static constexpr int kMaxLevels = 10;
  std::string validate() const;
};

/// Called after each level: (level from 1, maxima, minima).
using FpmdProgress = std::function<void(int, int, int)>;

/// \param features feature vertices G (may be empty). Returns method "fpmd"; imfs hold D_k.
/// `context`: as for emd().
Decomposition fpmd(const SurfaceOperators& ops, const Eigen::VectorXd& g, const std::vector<int>& features,
                   const FpmdOptions& options = {}, const FpmdProgress& progress = {},
                   DecompositionContext* context = nullptr);

/// Edge-aware Laplacian of level g (exposed for tests): rows L_ii = sum_j w_ij, L_ij = -w_ij.
Eigen::SparseMatrix<double> edge_aware_laplacian(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                                 const std::vector<char>& is_feature, const FpmdOptions& options);

/// The envelope energy of one FPMD level (Eq. 12): A = L^T L + λ² D_G and b = λ² D_G g, with L
/// the edge-aware Laplacian of g and D_G the feature indicator.
struct FpmdEnvelopeSystem {
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
};
FpmdEnvelopeSystem fpmd_envelope_system(const SurfaceOperators& ops, const Eigen::VectorXd& g,
                                        const std::vector<char>& is_feature, const FpmdOptions& options);

/// k-ring extrema with threshold t (features not removed).
Extrema kring_extrema(const MeshTopology& topology, const Eigen::VectorXd& g, int k, double t, double tolerance);

}  // namespace meshemd
