#pragma once
/// \file fpmd.h
/// Feature-preserving multiscale decomposition, FPMD (paper §4.2, Algorithm 2; docs/fpmd.md):
/// g = sum_k D_k + r_N with D_k = r_{k-1} - m_{k-1}, r_k = m_{k-1}, m the mean of an upper
/// and a lower envelope.
///
/// Level k, with G the feature vertices:
///  - extrema of r_{k-1} over the k-ring N_k(i): a maximum if |{j in N_k(i): r_i >= r_j}| >=
///    t |N_k(i)| (ties within tie_tolerance * max|r|), a minimum likewise; feature vertices are
///    removed from both sets (§4.2.1.2) and, by default, from the rings too;
///  - envelope: minimise ||L Phi||^2 + lambda^2 sum_{i in G} (Phi_i - g_i)^2 subject to
///    Phi_C = r_C (Eq. 12, 15), g_G "the original function vector" (Eq. 15). L is the
///    edge-aware Laplacian of Eq. 9, L_ii = sum_j w_ij, L_ij = -w_ij, with
///    w_ij = max(exp(-(r_i - r_j)^2 / (2 tau sigma_i^2)), weight_floor) (Eq. 13), sigma_i the
///    standard deviation of the original g over v_i and its 1-ring ("the local standard
///    deviation of the original function g in one ring"); w_ij = 0 from a feature vertex to a
///    non-feature one (Eq. 14) and, by default, from a non-feature vertex to a feature one
///    (FeatureCoupling::Separate). Each choice the text leaves open, or where the text did not
///    work, is an option of FpmdOptions; docs/fpmd.md has each one's measured effect on Fig. 4
///    and 5;
///  - a region of the energy's coupling graph (a component, or with the separate coupling a
///    face region or a feature line) with neither an extremum nor a soft constraint gets a
///    constant envelope, its max (min) of r_{k-1};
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

/// Which function a part of Eq. 12-15 is taken from at level k.
enum class FpmdSignal {
  Original,  ///< the input g of the decomposition (the paper's text for Eq. 13-15)
  Level,     ///< the level's r_{k-1}, the function whose envelopes are computed
};
/// "original" / "level"; parse throws InvalidInput for anything else.
FpmdSignal parse_fpmd_signal(const std::string& name);
const char* fpmd_signal_name(FpmdSignal signal);

/// How the rows of non-feature vertices see their feature neighbours (Eq. 13-14).
enum class FeatureCoupling {
  /// Eq. 13 as printed: a non-feature row weighs every 1-ring neighbour, feature or not
  /// (only the feature rows drop their non-feature neighbours, Eq. 14).
  OneSided,
  /// Eq. 14 made symmetric: the weight between a feature and a non-feature vertex is 0 in both
  /// rows, so faces and feature lines are interpolated apart.
  Separate,
};
/// "one-sided" / "separate"; parse throws InvalidInput for anything else.
FeatureCoupling parse_feature_coupling(const std::string& name);
const char* feature_coupling_name(FeatureCoupling coupling);

struct FpmdOptions {
  int levels = 3;       ///< N: number of detail levels (default 3)
  double t = 0.8;       ///< t: extremum fraction of the k-ring (§4.2.1.2)
  double tau = 0.6;     ///< τ: feature enforcement of the edge-aware weights (0.3 for CAD)
  double lambda = 0.1;  ///< λ: weight of the feature soft constraints (Eq. 12)
  /// What the feature soft constraints pull towards: Eq. 15's g_G, "the original function
  /// vector in the feature vertex set G" (Original), or the level's r_{k-1} (Level).
  FpmdSignal feature_target = FpmdSignal::Original;
  /// Where σ_s of Eq. 13-14 comes from: "the local standard deviation of the original function
  /// g in one ring of the vertex" (after Eq. 14: Original), or r_{k-1} (Level).
  FpmdSignal sigma_signal = FpmdSignal::Original;
  /// Where the differences g_i - g_j of Eq. 13-14 come from: the function whose envelopes the
  /// level computes (Level: Eq. 12-14 are written for the interpolated values g(v_i)), or the
  /// original g.
  FpmdSignal difference_signal = FpmdSignal::Level;
  /// Eq. 13 as printed couples non-feature rows to feature neighbours (OneSided); Separate
  /// (the default) sets those weights to 0 too. Measured on the paper's Fig. 4 and 5 settings
  /// (docs/fpmd.md): OneSided lets the faces next to an edge take on its curvature.
  FeatureCoupling coupling = FeatureCoupling::Separate;
  /// σ_s over the whole 1-ring of v_i (false: "in one ring of the vertex", the text) or over
  /// v_i and the neighbours its row weighs (true).
  bool sigma_over_coupled = false;
  /// Whether the feature vertices count in the k-rings N_k(i) that decide whether a
  /// non-feature vertex is an extremum (§4.2.1.2 removes them from the extremum sets only and
  /// is silent on the rings). Default false: next to a convex edge a vertex whose ring holds
  /// the edge's low values is never a minimum at levels 1-2, and the lower envelope sags
  /// towards the edge (docs/fpmd.md).
  bool features_in_rings = false;
  /// Lower bound of the Eq. 13 weights (not in the paper): around a noise spike every weight
  /// of a vertex can underflow, and a free vertex that no row holds then takes up the residual
  /// of its neighbours' rows. 1e-2 is the smallest floor that held on the noisy meshes measured
  /// (docs/fpmd.md, "The weight floor").
  double weight_floor = 1e-2;
  double tie_tolerance = 1e-9;
  ExecutionPolicy execution;  ///< see EmdOptions::execution
  /// Level k works on the k-ring: 10 rings already span a large share of any mesh's vertices.
  static constexpr int kMaxLevels = 10;
  std::string validate() const;
};

/// `options` with every choice of Eq. 12-15 taken from the level r_{k-1} (the feature target, σ_s
/// and the differences), the one-sided coupling of Eq. 13 and the features in the k-rings:
/// the readings the denoising presets `flat` and `scan` were tuned with (docs/fpmd.md).
FpmdOptions level_everywhere(FpmdOptions options);

/// Called after each level: (level from 1, maxima, minima).
using FpmdProgress = std::function<void(int, int, int)>;

/// \param features feature vertices G (may be empty). Returns method "fpmd"; imfs hold D_k.
/// `context`: as for emd().
Decomposition fpmd(const SurfaceOperators& ops, const Eigen::VectorXd& g, const std::vector<int>& features,
                   const FpmdOptions& options = {}, const FpmdProgress& progress = {},
                   DecompositionContext* context = nullptr);

/// k-ring extrema with threshold t (features not removed). Vertices flagged in `uncounted` are
/// left out of every k-ring (they still connect it); a vertex whose k-ring is then empty is no
/// extremum.
Extrema kring_extrema(const MeshTopology& topology, const Eigen::VectorXd& g, int k, double t, double tolerance,
                      const std::vector<char>* uncounted = nullptr);

}  // namespace meshemd
