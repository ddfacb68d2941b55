#pragma once
/// \file filter.h
/// Filter design on a decomposition (paper §6.1, Eq. 19; docs/method.md §7): s' = sum_i mu(i) f_i + r_k,
/// with one gain per IMF, or per vertex and IMF for local filtering (Fig. 10).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "meshemd/decompose/coordinate_emd.h"
#include "meshemd/decompose/decomposition.h"
#include "meshemd/mesh.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd {

/// Gains of a named preset for `levels` IMFs, each linear (or piecewise linear with one break
/// at the middle IMF) in the IMF index i = 1..K, as in Fig. 9; for K = 3:
///   low-pass           (0, 0.5, 1)    fine scales removed, coarse kept: mu(i) = (i-1)/(K-1)
///   high-enhancement   (2.5, 1.75, 1) fine scales amplified: mu(i) = 1 + 1.5 (K-i)/(K-1)
///   band-stop          (1, 0, 1)      the middle band removed
///   band-enhancement   (1, 2.5, 1)    the middle band amplified (the paper's Fig. 8e)
/// \throw InvalidInput for an unknown name.
std::vector<double> preset_gains(const std::string& name, int levels);
/// The preset names, for help texts.
std::vector<std::string> preset_names();

/// Parses "1,2.5,1". \throw InvalidInput if empty or not numbers.
std::vector<double> parse_gains(const std::string& text);

/// s' = sum_i gains[i] f_i + residue. Missing gains (fewer than IMFs) count as 1; extra gains
/// (the decomposition stopped early) are ignored.
Eigen::VectorXd apply_gains(const Decomposition& d, const std::vector<double>& gains);

/// Local filtering: per-vertex gains, #V by (number of gains); column i multiplies f_{i+1}.
Eigen::VectorXd apply_local_gains(const Decomposition& d, const Eigen::MatrixXd& per_vertex_gains);

/// The coordinate-EMD baseline (decompose/coordinate_emd.h): positions sum_i gains[i] f_i + r
/// per coordinate (Eq. 19 on x, y, z), no reconstruction.
Eigen::MatrixXd apply_gains(const CoordinateDecomposition& d, const std::vector<double>& gains);
/// Per-vertex gains (#V by K), for local filtering.
Eigen::MatrixXd apply_local_gains(const CoordinateDecomposition& d, const Eigen::MatrixXd& per_vertex_gains);

/// Per-vertex gains blending two gain tuples: w_i inside + (1 - w_i) outside.
Eigen::MatrixXd blend_gains(const Eigen::VectorXd& weights, const std::vector<double>& inside,
                            const std::vector<double>& outside);

/// Region weights in [0, 1]: 1 on the listed vertices, falling smoothly (smoothstep of the
/// edge distance / width) to 0 at distance `width` from them.
Eigen::VectorXd region_weights_vertices(const Mesh& mesh, const MeshTopology& topology,
                                        const std::vector<int>& vertices, double width);
/// 1 inside the ball (centre, radius), smoothstep to 0 at radius + width (Euclidean).
Eigen::VectorXd region_weights_sphere(const Mesh& mesh, const Eigen::Vector3d& centre, double radius, double width);

/// Detail of Eq. 20: d = sum_{i<=k} f_i (k clipped to the IMFs present).
Eigen::VectorXd detail_signal(const Decomposition& d, int k);

/// One decomposition and one reconstruction factorisation for any number of filters.
class SurfaceFilter {
 public:
  /// `context`: the decomposition's (emd()/fpmd()), whose analysis the reconstruction copies.
  SurfaceFilter(const Mesh& mesh, const SurfaceOperators& ops, Decomposition decomposition,
                const ReconstructionOptions& options = {}, const DecompositionContext* context = nullptr);
  Eigen::MatrixXd apply(const std::vector<double>& gains, ReconstructionTarget target) const;
  Eigen::MatrixXd apply_local(const Eigen::MatrixXd& per_vertex_gains, ReconstructionTarget target) const;
  const Decomposition& decomposition() const { return decomposition_; }
  const SurfaceReconstructor& reconstructor() const { return reconstructor_; }

 private:
  Decomposition decomposition_;
  SurfaceReconstructor reconstructor_;
};

}  // namespace meshemd
